#!/usr/bin/env bash
# Install everything the test suite needs into the running Python (.ci/run
# runs this in a fresh virtual environment): the project with its test and
# bodies extras (anny, for the corpus's generated bodies),
# the Node packages of tests/node (FreeSewing Bella, dxf-parser), headless
# Chromium for the report page test, FreeCAD for the STEP tests and Valentina
# (with xvfb-run, for its window-less test mode) for the measurement files
# (Debian's packages, when they are missing).
set -euo pipefail
cd "$(dirname "$0")/.."
# the corpus's generated bodies (tests/corpus) need anny; torch first, its CPU build
python -m pip install "torch==2.13.0"
python -m pip install -e ".[test,bodies]"
npm ci --prefix tests/node --no-audit --no-fund
missing=()
command -v chromium >/dev/null 2>&1 || missing+=(chromium)
command -v freecadcmd >/dev/null 2>&1 || missing+=(freecad)
command -v valentina-tape >/dev/null 2>&1 || missing+=(valentina)
command -v xvfb-run >/dev/null 2>&1 || missing+=(xvfb)
if [ ${#missing[@]} -gt 0 ]; then
    if [ "$(id -u)" = 0 ]; then
        apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}"
    else
        sudo apt-get update -q && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}"
    fi
fi
