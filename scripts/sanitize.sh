#!/usr/bin/env bash
# The sanitizer job: builds the extension with AddressSanitizer and
# UndefinedBehaviorSanitizer (float-cast-overflow included) into its own venv and build folder
# (build/sanitize-venv, build/sanitize: the normal install is not touched), then runs the
# C++-heavy tests and the concurrency tests under it. Fails on any sanitizer report, on a test
# failure, and on a crash.
#
# Usage: bash scripts/sanitize.sh [--tsan] [pytest args...]   (default: the test files below)
#        PYTHON=python3.11 bash scripts/sanitize.sh   (the interpreter the venv is made from)
#
# Tests run (chosen so that .ci/run stays inside 30 minutes on the 2-core machine; measured:
# the first sanitized build 19 CPU-minutes, ~10 min wall when idle; these tests 4.3 min, 308
# of them; see README "Reliability"): the concurrency tests (ClosedLoop, Helicopter, Renderer, I2A,
# Snapshot, Dryden: tests/test_sim_threads.py, tests/test_threads_objects.py), the property
# tests over the public API (tests/test_properties.py: every bad input goes through the C++
# checks), and the tests that exercise each C++ concern: model (test_model.py), render
# (test_render.py, test_render_cpu.py: every backend, the cpu one's vector and scalar paths),
# vision (test_vision.py, test_vision_lock.py), wind (test_wind.py), the
# closed loop and its stages (test_sim_stages.py, test_sim_overlap.py, test_sim_ranges.py,
# test_sim_stepping.py, test_sim_external.py). Left out: the long closed-loop acceptance and
# scenario files (minutes each, ~2-3x slower under ASan; the same C++ paths as test_sim_*),
# the notebooks, the CLI and tuning (Python).
#
# --tsan: ThreadSanitizer instead, in build/tsan-venv and build/tsan (logs: build/tsan-logs),
# on the tests that run C++ on several threads: tests/test_sim_threads.py,
# tests/test_threads_objects.py (ClosedLoop, Renderer, I2A, Snapshot, Dryden, Helicopter from
# many threads), tests/test_sim_overlap.py and tests/test_sim_stages.py (the loop's render and
# vision overlapped on its own threads), once per render backend of the build (SNAPHOVER_GL=cpu,
# osmesa, egl; TSAN_BACKENDS=... to choose). Reports from code that is not ours (Mesa's
# llvmpipe) are suppressed by scripts/tsan.supp, each entry saying what it is and why it is not
# ours; any other report fails. Measured on the 2-core machine, shared: the first build ~5 min
# (~8 CPU-minutes), the tests ~3 min (26 tests x 3 backends).
#
# Sanitizer output goes to stderr, which pytest would capture and lose when the process aborts
# (and GCC's runtime ignores log_path here): pytest runs with -s (no capture) and
# -p no:faulthandler, its stderr redirected to build/sanitize-logs/stderr.txt (--tsan:
# build/tsan-logs/stderr.txt), which is then searched for reports.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
PYTHON=${PYTHON:-python3}
VARIANT=asan
if [ "${1:-}" = "--tsan" ]; then
  VARIANT=tsan
  shift
fi
if [ "$VARIANT" = tsan ]; then
  VENV=$ROOT/build/tsan-venv
  BUILD_DIR=$ROOT/build/tsan
  LOGS=$ROOT/build/tsan-logs
  SAN_FLAGS="-fsanitize=thread -fno-omit-frame-pointer"
  DEFAULT_TESTS=(
    tests/test_sim_threads.py
    tests/test_threads_objects.py
    tests/test_sim_overlap.py
    tests/test_sim_stages.py
  )
else
  VENV=$ROOT/build/sanitize-venv
  BUILD_DIR=$ROOT/build/sanitize
  LOGS=$ROOT/build/sanitize-logs
  SAN_FLAGS="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"
  DEFAULT_TESTS=(
    tests/test_sim_threads.py
    tests/test_threads_objects.py
    tests/test_properties.py
    tests/test_model.py
    tests/test_render.py
    tests/test_render_cpu.py
    tests/test_vision.py
    tests/test_vision_lock.py
    tests/test_wind.py
    tests/test_sim_stages.py
    tests/test_sim_overlap.py
    tests/test_sim_ranges.py
    tests/test_sim_stepping.py
    tests/test_sim_external.py
  )
fi

start=$(date +%s)
mkdir -p "$LOGS"
if [ ! -x "$VENV/bin/python" ]; then
  "$PYTHON" -m venv "$VENV"
fi
# Build tools and the run-time and test dependencies (pyproject.toml's, without the extras the
# chosen tests do not import).
"$VENV/bin/python" -m pip install --quiet --upgrade pip
"$VENV/bin/python" -m pip install --quiet "scikit-build-core>=0.8" "pybind11>=2.11" cmake ninja \
  "numpy>=1.22" "scipy>=1.8" "matplotlib>=3.5" "tqdm>=4.60" "pillow>=6.2" "pytest>=7" hypothesis
# RelWithDebInfo: -O2 -g (line numbers in the reports), NDEBUG as in the release build.
"$VENV/bin/python" -m pip install --quiet --no-build-isolation --no-deps --force-reinstall \
  -Cbuild-dir="$BUILD_DIR" -Ccmake.build-type=RelWithDebInfo \
  -Ccmake.define.CMAKE_CXX_FLAGS="$SAN_FLAGS" \
  -Ccmake.define.CMAKE_MODULE_LINKER_FLAGS="$SAN_FLAGS" \
  -Ccmake.define.CMAKE_SHARED_LINKER_FLAGS="$SAN_FLAGS" \
  "$ROOT"
built=$(date +%s)
echo "sanitize: build $((built - start)) s"

if [ "$VARIANT" = tsan ]; then
  # The TSan runtime first as well (Python is not instrumented). Python's threads, the GIL and
  # llvmpipe's threads synchronise through pthread calls, which TSan intercepts, so only the
  # uninstrumented code's own atomics are invisible to it: scripts/tsan.supp.
  # halt_on_error=0: every report of a run is collected, then judged below.
  export LD_PRELOAD
  LD_PRELOAD="$(gcc -print-file-name=libtsan.so)"
  export TSAN_OPTIONS="suppressions=$ROOT/scripts/tsan.supp halt_on_error=0 second_deadlock_stack=1 history_size=4 print_suppressions=0"
else
  # The ASan runtime must be loaded before anything else: Python itself is not instrumented.
  # libstdc++ with it, so that ASan's __cxa_throw interceptor finds the real one at start-up
  # (else the first C++ exception of any extension, e.g. matplotlib's, aborts in a CHECK).
  export LD_PRELOAD
  LD_PRELOAD="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libstdc++.so)"
  # detect_leaks=0: CPython keeps its interned objects, arenas and module state alive at exit
  # and never frees them, and llvmpipe keeps its JIT memory; LeakSanitizer reports thousands of
  # such "leaks" that are not ours. Leaks of snaphover objects are checked by RSS over repeated
  # runs (a separate probe), not here.
  export ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:abort_on_error=1:strict_string_checks=1:check_initialization_order=1
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
fi

# The extension must be the sanitized one in this venv, never another install.
core=$("$VENV/bin/python" -c "import snaphover._core as c; print(c.__file__)")
case "$core" in
  "$VENV"/*) ;;
  *) echo "sanitize: snaphover._core comes from $core, not from $VENV" >&2; exit 1 ;;
esac
export PYTHONMALLOC=malloc
export MPLBACKEND=Agg

if [ $# -gt 0 ]; then tests=("$@"); else tests=("${DEFAULT_TESTS[@]}"); fi
: >"$LOGS/stderr.txt"
status=0
run_tests() {
  # From the repository root (the package lives in python/, so the root on sys.path shadows nothing).
  "$VENV/bin/python" -m pytest -q -s -p no:cacheprovider -p no:faulthandler "${tests[@]}" \
    2>>"$LOGS/stderr.txt" || status=$?
}
if [ "$VARIANT" = tsan ]; then
  # The closed loop renders with SNAPHOVER_GL's backend: the tests run once per backend of the
  # build (cpu, osmesa, egl here; TSAN_BACKENDS chooses), so that llvmpipe's threads are in them
  # too and a machine with a GPU ("auto" = egl-gpu, a driver not in tsan.supp) runs the same.
  backends=${TSAN_BACKENDS:-$("$VENV/bin/python" -c "import snaphover._core as c; print(' '.join(c.gl_backends_built()))")}
  for backend in $backends; do
    echo "sanitize: SNAPHOVER_GL=$backend"
    echo "==== SNAPHOVER_GL=$backend" >>"$LOGS/stderr.txt"
    SNAPHOVER_GL=$backend run_tests
  done
else
  run_tests
fi
finished=$(date +%s)
echo "sanitize: tests $((finished - built)) s (pytest exit status $status)"

if [ "$VARIANT" = tsan ]; then
  report_pattern="WARNING: ThreadSanitizer|ERROR: ThreadSanitizer|FATAL: ThreadSanitizer|SUMMARY: ThreadSanitizer"
  context_pattern="WARNING: ThreadSanitizer|FATAL: ThreadSanitizer"
  name="ThreadSanitizer"
else
  report_pattern="ERROR: AddressSanitizer|ERROR: LeakSanitizer|runtime error:|SUMMARY: UndefinedBehaviorSanitizer|SUMMARY: AddressSanitizer"
  context_pattern="ERROR: AddressSanitizer|runtime error:"
  name="AddressSanitizer or UndefinedBehaviorSanitizer"
fi
if grep -n -E "$report_pattern" "$LOGS/stderr.txt" >"$LOGS/reports.txt"; then
  echo "sanitize: FAILED: sanitizer reports ($LOGS/stderr.txt):" >&2
  cat "$LOGS/reports.txt" >&2
  grep -n -A40 -E "$context_pattern" "$LOGS/stderr.txt" | head -120 >&2
  exit 1
fi
if [ "$status" -ne 0 ]; then
  echo "sanitize: FAILED: pytest exit status $status; the end of its stderr:" >&2
  tail -40 "$LOGS/stderr.txt" >&2
  exit 1
fi
echo "sanitize: clean (no $name report)"
