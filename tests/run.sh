#!/usr/bin/env bash
# Sets up, builds and runs the whole ctest suite.
#   ./tests/run.sh             normal build in build/
#   ./tests/run.sh --sanitize  AddressSanitizer + UndefinedBehaviorSanitizer build in build-sanitize/
#   ./tests/run.sh --fuzz S    builds the library and the fuzz targets of tests/fuzz with clang (libFuzzer, ASan,
#                              UBSan) in build-fuzz/ and runs each target S seconds (nproc at a time); prints
#                              each target's libFuzzer "Done N runs" line and coverage; fails on any finding
#                              (kept in build-fuzz/findings/; new inputs go to build-fuzz/corpus/, never tests/)
# HVS_BUILD_DIR=<folder> overrides the build folder. The sanitized run sets HVS_PROPERTY_COUNT=200 (the
# seeded property tests draw 200 states each instead of their default) unless HVS_PROPERTY_COUNT is set, and
# skips install.consumer and install.consumer_core: those outside projects are built without sanitizers and cannot
# load the instrumented library (they segfault before main); the normal run covers them. It also skips cluster.slurm (a Slurm cluster
# running the sweep workflow: minutes under ASan on 2 cores; the normal run covers it, apps.sweep_signal covers
# the sanitized hvs-sweep's SIGTERM path).
set -euo pipefail
cd "$(dirname "$0")/.."

build=build
sanitize=0
fuzz=
flags=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --sanitize) sanitize=1; build=build-sanitize; flags+=(-DHALLEYVS_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo) ;;
    --fuzz)
      fuzz=${2:-}
      if ! [[ $fuzz =~ ^[1-9][0-9]*$ ]]; then
        echo "tests/run.sh: --fuzz needs a number of seconds >= 1, got '${2:-}'" >&2; exit 2
      fi
      shift ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "tests/run.sh: unknown option '$1' (expected --sanitize, --fuzz SECONDS or --help)" >&2; exit 2 ;;
  esac
  shift
done
build=${HVS_BUILD_DIR:-$build}

if [[ -n $fuzz ]]; then
  exec ./tests/fuzz/run-fuzz.sh "$fuzz" "${HVS_BUILD_DIR:-build-fuzz}"
fi

./cmake/install-deps.sh
jobs=$(nproc)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release "${flags[@]}" >/dev/null
cmake --build "$build" -j "$jobs"
if [[ $sanitize == 1 ]]; then
  # ViSP and OpenCV are not instrumented; ASan still checks every access our code makes.
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export HVS_PROPERTY_COUNT=${HVS_PROPERTY_COUNT:-200}
fi
# Label robot (ViSP's Viper850 arm, its joints integrated by a real-time thread) is not in the default suite: on a
# loaded 2-core machine its timing decides whether it converges; `ctest -L robot` runs it.
exclude=(-LE robot)
[[ $sanitize == 1 ]] && exclude+=(-E '^(install\.consumer|install\.consumer_core|cluster\.slurm)$')
cd "$build"
# --timeout: a guard against a hang for the tests that set no TIMEOUT of their own (the slowest takes about a minute
# on a loaded machine), not a timing.
ctest --output-on-failure -j "$jobs" --timeout 1800 "${exclude[@]}"
