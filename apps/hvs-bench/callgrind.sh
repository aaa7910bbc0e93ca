#!/bin/sh
# Instruction counts of one benchmark under valgrind's callgrind (repeatable on a noisy shared machine).
#   apps/hvs-bench/callgrind.sh BUILD_DIR FILTER [FUNCTION_PATTERN]
#   apps/hvs-bench/callgrind.sh build-bench 'BM_Law/C/initial' '*LawC::compute*'
#   apps/hvs-bench/callgrind.sh build-bench 'BM_LoopIteration/C/true' '*runServo*'
# Writes callgrind.out.hvs-bench in the current folder and prints the inclusive profile (callgrind_annotate).
#
# Debian 12's valgrind 3.19 stops on the RDTSCP instruction of libhwy's static initialiser
# (hwy::platform::TimerResolution, loaded through libjxl by OpenCV/ViSP) with SIGILL before main(). The script
# preloads a one-function stub of it; nothing of ours calls libhwy.
set -eu
if [ $# -lt 2 ]; then
  sed -n '2,5p' "$0" >&2
  exit 2
fi
build=$1
filter=$2
pattern=${3:-}
stub_dir=$(mktemp -d)
trap 'rm -rf "$stub_dir"' EXIT
printf '#include <cstdint>\nnamespace hwy { namespace platform { uint64_t TimerResolution() { return 1; } } }\n' \
  > "$stub_dir/hwy_stub.cpp"
c++ -O2 -shared -fPIC "$stub_dir/hwy_stub.cpp" -o "$stub_dir/libhwy_stub.so"
set -- --tool=callgrind --callgrind-out-file=callgrind.out.hvs-bench
if [ -n "$pattern" ]; then
  set -- "$@" "--toggle-collect=$pattern"
fi
LD_PRELOAD="$stub_dir/libhwy_stub.so" valgrind "$@" "$build/apps/hvs-bench/hvs-bench" \
  "--benchmark_filter=$filter" --benchmark_min_time=0.2
callgrind_annotate --inclusive=yes callgrind.out.hvs-bench | head -60
