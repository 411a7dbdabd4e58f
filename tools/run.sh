#!/usr/bin/env bash
# Set-up and main job: install what is missing, build in Release, run the main job.
# For now the main job is a free-space demo of the arm and one peg-in-hole episode
# (20 mm H7/h6, the paper's start pose) per controller of the paper; the default
# suite replaces it when the suite runner lands.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
bin="${FITBENCH_BUILD_DIR:-build}/fitbench"
"$bin" demo
for c in pd_l pd_h cwdob dwdob; do
  "$bin" episode --scene peg_in_hole --controller "$c" --time-limit 5
done
