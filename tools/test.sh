#!/usr/bin/env bash
# Set-up and tests: install what is missing, build in Release, run every test with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh --tests
cd "${FITBENCH_BUILD_DIR:-build}"
ctest --output-on-failure -j"$(nproc)" "$@"
