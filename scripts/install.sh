#!/usr/bin/env bash
# Installs everything snaphover needs on Debian 12 (run as root): the system libraries the C++
# core builds against and what the docs need, then the package itself with its test extras
# (which include the docs extras).
# Usage: bash scripts/install.sh [pip-install-target]   (default: ".[test]")
set -euo pipefail
cd "$(dirname "$0")/.."
# OpenGL: both backends (cpp/render/gl_context.hpp). EGL: glvnd's libEGL and headers
# (libegl-dev), Mesa's EGL vendor library (libegl-mesa0) and its llvmpipe driver
# (libgl1-mesa-dri). OSMesa: libosmesa6-dev (Debian 12 still has it; Mesa 25.1 removed it).
# cmake: scripts/check_egl_only.sh builds the render library without OSMesa.
# OpenCV: core and imgproc only; image files are decoded in Python (Pillow), not by OpenCV's
# imgcodecs, which would bring GDAL and its libraries.
# The docs: MathJax for the equations, read from the disk (libjs-mathjax, with its fonts), and
# Chromium for the browser check (scripts/check_docs_browser.py).
packages=(build-essential cmake libeigen3-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libosmesa6-dev
          libopencv-core-dev libopencv-imgproc-dev
          libjs-mathjax fonts-mathjax chromium)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
python3 -m pip install --upgrade --quiet pip
python3 -m pip install --quiet "${1:-.[test]}"
