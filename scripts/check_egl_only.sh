#!/usr/bin/env bash
# A build without OSMesa (Mesa 25.1 and later no longer ship it): configures the C++ libraries
# with -DSNAPHOVER_OSMESA=OFF in their own build directory, builds the render library and its
# smoke test (tests/cpp/render_smoke.cpp: the build has only the egl backend, an EGL renderer
# draws the ground where the geometry says, osmesa is refused naming libosmesa6-dev), and checks
# that a configure with neither backend fails naming both Debian packages. About a minute;
# run by .ci/run. Usage: bash scripts/check_egl_only.sh [build-dir]   (default build/egl-only)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/egl-only}"
cmake=/usr/bin/cmake; [ -x "$cmake" ] || cmake=cmake
mkdir -p "$(dirname "$build")"  # a clean clone has no build/ yet

"$cmake" -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DSNAPHOVER_OSMESA=OFF -DSNAPHOVER_PYTHON=OFF > "$build.configure.log"
grep -q "snaphover OpenGL backends: egl$" "$build.configure.log" || { cat "$build.configure.log"; echo "EGL-only configure did not select egl alone"; exit 1; }
"$cmake" --build "$build" --target render_smoke -j "$(nproc)" > "$build.build.log" || { tail -50 "$build.build.log"; exit 1; }
"$build/render_smoke" egl

# Neither backend: configure must fail and name both packages.
none="$build-none"
if "$cmake" -S . -B "$none" -DSNAPHOVER_OSMESA=OFF -DSNAPHOVER_EGL=OFF -DSNAPHOVER_PYTHON=OFF > "$none.log" 2>&1; then
  echo "a configure with neither backend succeeded"; exit 1
fi
for package in libegl-dev libosmesa6-dev; do
  grep -q "$package" "$none.log" || { cat "$none.log"; echo "the configure error does not name $package"; exit 1; }
done
rm -rf "$none" "$none.log"
echo "EGL-only build: ok"
