#!/usr/bin/env bash
# Builds without OSMesa (Mesa 25.1 and later no longer ship it) and without any OpenGL: configures
# the C++ libraries in their own build directories, builds the render library and its smoke test
# (tests/cpp/render_smoke.cpp), and runs it. Without OSMesa the build has the cpu and egl
# backends, both draw the ground where the geometry says, osmesa is refused naming
# libosmesa6-dev. With neither GL backend the build has cpu alone, which draws, auto picks it,
# and egl and osmesa are refused naming their packages. About two minutes; run by .ci/run.
# Usage: bash scripts/check_egl_only.sh [build-dir]   (default build/egl-only)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/egl-only}"
cmake=/usr/bin/cmake; [ -x "$cmake" ] || cmake=cmake
mkdir -p "$(dirname "$build")"  # a clean clone has no build/ yet

"$cmake" -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DSNAPHOVER_OSMESA=OFF -DSNAPHOVER_PYTHON=OFF > "$build.configure.log"
grep -q "snaphover render backends: cpu egl$" "$build.configure.log" || { cat "$build.configure.log"; echo "EGL-only configure did not select egl alone"; exit 1; }
"$cmake" --build "$build" --target render_smoke -j "$(nproc)" > "$build.build.log" || { tail -50 "$build.build.log"; exit 1; }
"$build/render_smoke" cpu,egl

# Neither GL backend: the configure succeeds, and the cpu backend renders.
none="$build-none"
"$cmake" -S . -B "$none" -DCMAKE_BUILD_TYPE=Release -DSNAPHOVER_OSMESA=OFF -DSNAPHOVER_EGL=OFF -DSNAPHOVER_PYTHON=OFF > "$none.configure.log"
grep -q "snaphover render backends: cpu$" "$none.configure.log" || { cat "$none.configure.log"; echo "the GL-less configure did not select cpu alone"; exit 1; }
"$cmake" --build "$none" --target render_smoke -j "$(nproc)" > "$none.build.log" || { tail -50 "$none.build.log"; exit 1; }
"$none/render_smoke" cpu
echo "EGL-only and GL-less builds: ok"
