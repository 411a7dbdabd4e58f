#!/usr/bin/env bash
# Every test under AddressSanitizer and UndefinedBehaviorSanitizer: a separate
# build (build-sanitize, -DFITBENCH_SANITIZE=address,undefined), then CTest. Any
# report aborts its test (no recovery), leaks included.
#   tools/sanitize.sh [ctest args]
set -euo pipefail
cd "$(dirname "$0")/.."
export FITBENCH_BUILD_DIR=${FITBENCH_BUILD_DIR:-build-sanitize}
export FITBENCH_CMAKE_ARGS="-DFITBENCH_SANITIZE=address,undefined ${FITBENCH_CMAKE_ARGS:-}"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
exec tools/test.sh "$@"
