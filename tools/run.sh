#!/usr/bin/env bash
# Set-up and main job: install what is missing, build in Release, run the default job.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
exec "${FITBENCH_BUILD_DIR:-build}/fitbench" demo "$@"
