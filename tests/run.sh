#!/usr/bin/env bash
# Sets up, builds and runs the whole ctest suite.
#   ./tests/run.sh             normal build in build/
#   ./tests/run.sh --sanitize  AddressSanitizer + UndefinedBehaviorSanitizer build in build-sanitize/
# HVS_BUILD_DIR=<folder> overrides the build folder. The sanitized run sets HVS_PROPERTY_COUNT=200 (the
# seeded property tests draw 200 states each instead of their default) unless HVS_PROPERTY_COUNT is set, and
# skips install.consumer: that outside project is built without sanitizers and cannot load the instrumented
# library (it segfaults before main); the normal run covers it. It also skips cluster.slurm (a Slurm cluster
# running the sweep workflow: minutes under ASan on 2 cores; the normal run covers it, apps.sweep_signal covers
# the sanitized hvs-sweep's SIGTERM path).
set -euo pipefail
cd "$(dirname "$0")/.."

build=build
sanitize=0
flags=()
for arg in "$@"; do
  case "$arg" in
    --sanitize) sanitize=1; build=build-sanitize; flags+=(-DHALLEYVS_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo) ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "tests/run.sh: unknown option '$arg' (expected --sanitize or --help)" >&2; exit 2 ;;
  esac
done
build=${HVS_BUILD_DIR:-$build}

./cmake/install-deps.sh
jobs=$(nproc)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release "${flags[@]}" >/dev/null
cmake --build "$build" -j "$jobs"
if [[ $sanitize == 1 ]]; then
  # ViSP and OpenCV are not instrumented; ASan still checks every access our code makes.
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export HVS_PROPERTY_COUNT=${HVS_PROPERTY_COUNT:-200}
fi
exclude=()
[[ $sanitize == 1 ]] && exclude=(-E '^(install\.consumer|cluster\.slurm)$')
cd "$build"
ctest --output-on-failure -j "$jobs" "${exclude[@]}"
