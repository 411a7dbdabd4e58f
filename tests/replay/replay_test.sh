#!/usr/bin/env bash
# Replays in a real browser (docs/replay.md): one replay per part family, written
# by `fitbench episode --replay`, loaded in Debian's headless Chromium
# (SwiftShader WebGL): no console error, no network request, a canvas that is not
# blank, and two timeline positions that differ where the part moved.
#   tests/replay/replay_test.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
chromium=$(command -v chromium || true)
[ -n "$chromium" ] || { echo "replay_test: chromium is not installed (tools/setup.sh --tests installs it)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export HOME="$work"  # Chromium's profile
status=0
while read -r name args; do
  # shellcheck disable=SC2086
  "$build/fitbench" episode $args --replay "$work/$name.html" > "$work/$name.txt" || { echo "replay_test: $name: episode failed"; status=1; continue; }
  "${FITBENCH_PYTHON3:-/usr/bin/python3}" "$here/check_replay.py" "$chromium" "$work/$name.html" "$work" || status=1
done <<'CASES'
peg --scene peg_in_hole --controller impedance --misalign-rad 0.03,0.01 --time-limit 0.6
connector --scene connector_rj45 --controller impedance --misalign-rad 0.02,0 --time-limit 0.6
screw --scene screw_m6 --controller impedance --misalign-rad 0.02,0 --time-limit 0.4
CASES
exit $status
