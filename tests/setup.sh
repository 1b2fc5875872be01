#!/usr/bin/env bash
# Install everything the test suite needs into the running Python (.ci/run
# runs this in a fresh virtual environment): the project with its test and
# bodies extras (anny, for the corpus's generated bodies),
# the Node packages of tests/node (FreeSewing Bella, dxf-parser), and headless
# Chromium for the report page test (Debian's package, when it is missing).
set -euo pipefail
cd "$(dirname "$0")/.."
# the corpus's generated bodies (tests/corpus) need anny; torch first, its CPU build
python -m pip install "torch==2.13.0"
python -m pip install -e ".[test,bodies]"
npm ci --prefix tests/node --no-audit --no-fund
if ! command -v chromium >/dev/null 2>&1; then
    if [ "$(id -u)" = 0 ]; then
        apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium
    else
        sudo apt-get update -q && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium
    fi
fi
