#!/usr/bin/env bash
# Sets up, builds and runs the whole ctest suite.
#   ./tests/run.sh             normal build in build/
#   ./tests/run.sh --sanitize  AddressSanitizer + UndefinedBehaviorSanitizer build in build-sanitize/
set -euo pipefail
cd "$(dirname "$0")/.."

build=build
flags=()
for arg in "$@"; do
  case "$arg" in
    --sanitize) build=build-sanitize; flags+=(-DHALLEYVS_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo) ;;
    -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
    *) echo "tests/run.sh: unknown option '$arg' (expected --sanitize or --help)" >&2; exit 2 ;;
  esac
done

./cmake/install-deps.sh
jobs=$(nproc)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release "${flags[@]}" >/dev/null
cmake --build "$build" -j "$jobs"
if [[ "$build" == build-sanitize ]]; then
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
cd "$build"
ctest --output-on-failure -j "$jobs"
