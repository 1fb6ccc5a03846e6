#!/usr/bin/env bash
# Developer build: an editable install into the active virtual environment, rebuilt
# incrementally in build/dev. Re-run after changing C++; Python edits are live.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install --quiet --no-build-isolation --no-deps -Cbuild-dir=build/dev -e .
