#!/usr/bin/env bash
# tests/fuzz/run-fuzz.sh SECONDS BUILD_DIR (called by ./tests/run.sh --fuzz SECONDS): builds the library and the
# fuzz targets with clang (-DHALLEYVS_FUZZ=ON: libFuzzer + ASan + UBSan, static, nothing else) in BUILD_DIR, then
# runs each target SECONDS seconds, nproc targets at a time, from the source tree (the option targets read
# data/ and tests/fuzz/corpus/ by relative paths). Seeds: tests/fuzz/corpus/<target>/ (and data/ for the scenario);
# new inputs go to BUILD_DIR/corpus/<target>/, findings to BUILD_DIR/findings/. A finding is a crash, a leak, UB,
# an uncaught exception (anything but hvs::Exception escapes the targets), a failed check, a timeout (> 1 s for one
# input of a command line, > 10 s for one of the file readers' inputs of up to 1.1 MB) or more than 2 GB of memory. Prints each target's "Done N runs in S second(s)" and final coverage line;
# exits 1 on any finding.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=$1
build=$2
targets=(scenario servo_options fig2_options sweep_options sweep_merge)

./cmake/install-deps.sh
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHALLEYVS_FUZZ=ON \
  -DHALLEYVS_BUILD_TESTS=OFF -DHALLEYVS_BUILD_APPS=OFF -DHALLEYVS_BUILD_BENCHMARKS=OFF -DBUILD_SHARED_LIBS=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target "${targets[@]/#/fuzz_}"

mkdir -p "$build/findings"
declare -A pid_of=() rc_of=() timeout_of=()
stop() { for p in "${pid_of[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap stop EXIT
reap() { # waits for one fuzzer, records its exit status
  local reaped k rc=0
  wait -n -p reaped || rc=$?
  for k in "${!pid_of[@]}"; do
    if [[ ${pid_of[$k]} == "$reaped" ]]; then
      rc_of[$k]=$rc
      unset "pid_of[$k]"
    fi
  done
}
for t in "${targets[@]}"; do
  while ((${#pid_of[@]} >= $(nproc))); do reap; done
  seeds=(tests/fuzz/corpus/$t)
  [[ $t == scenario ]] && seeds+=(data)
  [[ -d $build/tests/fuzz/generated/$t ]] && seeds+=("$build/tests/fuzz/generated/$t")
  # -max_len: 1.1 MB for the two readers of files (their hostile inputs are deep or long: 100000 levels, 1-MB
  # values); libFuzzer's default (the largest seed, at least 4096 bytes) for the command lines, whose arguments
  # Linux limits to 128 KB each and the targets to 64.
  # -timeout: 1 s for a command line; 10 s for the file readers, whose work is linear in inputs of up to 1.1 MB:
  # the generated 15000-row part takes 0.36 s in the Release build and 5 to 8 s instrumented (ASan, UBSan,
  # coverage) on a loaded 2-core machine. An input whose work grows faster than its size still exceeds it.
  max_len=()
  timeout_of[$t]=1
  [[ $t == scenario || $t == sweep_merge ]] && max_len=(-max_len=1100000) && timeout_of[$t]=10
  mkdir -p "$build/corpus/$t"
  env ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/tests/fuzz/fuzz_$t" "${max_len[@]}" -max_total_time="$seconds" -timeout="${timeout_of[$t]}" -rss_limit_mb=2048 -print_final_stats=1 \
    -dict="tests/fuzz/$t.dict" -artifact_prefix="$build/findings/$t-" "$build/corpus/$t" "${seeds[@]}" \
    >"$build/fuzz-$t.log" 2>&1 &
  pid_of[$t]=$!
done
while ((${#pid_of[@]} > 0)); do reap; done
trap - EXIT

failed=0
for t in "${targets[@]}"; do
  rc=${rc_of[$t]}
  done_line=$(grep -E '^Done [0-9]+ runs in [0-9]+ second' "$build/fuzz-$t.log" | tail -1 || true)
  cov_line=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$build/fuzz-$t.log" | tail -1 || true)
  # A timeout that does not come back when its input runs alone (3 times, each under the same limit) was the
  # machine's load (the process descheduled), not the input: reported, kept aside, not a finding.
  timeouts=("$build"/findings/$t-timeout-*)
  if [[ $rc != 0 && -e ${timeouts[0]} && $(ls "$build"/findings/$t-* | wc -l) == 1 ]]; then
    again=0
    for k in 1 2 3; do "$build/tests/fuzz/fuzz_$t" -timeout="${timeout_of[$t]}" "${timeouts[0]}" >/dev/null 2>&1 || again=1; done
    if [[ $again == 0 ]]; then
      mkdir -p "$build/findings/load"
      mv "${timeouts[0]}" "$build/findings/load/"
      echo "fuzz $t: a timeout that did not reproduce alone (machine load), input kept in $build/findings/load/;" \
        "stopped at $(grep -oE '^#[0-9]+' "$build/fuzz-$t.log" | tail -1 | tr -d '#') runs" \
        "($(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$build/fuzz-$t.log" | tail -1))"
      continue
    fi
  fi
  if [[ $rc != 0 || -z $done_line ]]; then
    failed=1
    echo "fuzz $t: FINDING (exit $rc); log $build/fuzz-$t.log:"
    grep -E 'ERROR|SUMMARY|runtime error|terminate|fuzz check failed|Test unit written' "$build/fuzz-$t.log" | head -20
  else
    echo "fuzz $t: $done_line ($cov_line; $(ls "$build/corpus/$t" | wc -l) inputs in $build/corpus/$t)"
  fi
done
exit $failed
