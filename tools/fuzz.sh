#!/usr/bin/env bash
# The libFuzzer targets of tests/fuzz: a clang build with ASan and UBSan
# (build-fuzz, -DFITBENCH_FUZZ=ON), then each target for SECONDS (default 60)
# from its seed corpus (tests/fuzz/corpus/TARGET; new inputs collect in
# build-fuzz/corpus/TARGET). A crash, a leak, a hang (over 10 s on one input) or
# a sanitizer report stops the target, leaves the input in
# build-fuzz/artifacts/ and fails the script. Long runs: tools/fuzz.sh 3600.
#   tools/fuzz.sh [SECONDS] [TARGET...]     (targets: fit override scene suite urdf)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fit override scene suite urdf)
build=${FITBENCH_FUZZ_BUILD_DIR:-build-fuzz}
tools/setup.sh --fuzz  # the packages: clang and its libFuzzer
if [ ! -f "$build/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFITBENCH_FUZZ=ON \
    -DFITBENCH_WERROR=OFF > /dev/null
fi
cmake --build "$build" --target "${targets[@]/#/fuzz_}" >&2
mkdir -p "$build/artifacts"
# Known third-party leaks (tests/fuzz/lsan.supp says which and why).
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
status=0
for t in "${targets[@]}"; do
  mkdir -p "$build/corpus/$t"
  set +e
  "$build/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$t-" "$build/corpus/$t" "tests/fuzz/corpus/$t" > "$build/fuzz_$t.log" 2>&1
  rc=$?
  set -e
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$build/fuzz_$t.log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$build/fuzz_$t.log" | tail -1)
  if [ "$rc" -eq 0 ]; then
    echo "fuzz: $t: ${seconds} s, ${runs:-?} inputs, ${cov:-cov: ?}, no finding"
  else
    echo "fuzz: $t: FINDING (exit $rc) after ${runs:-?} inputs; see $build/fuzz_$t.log and $build/artifacts/"
    status=1
  fi
done
exit $status
