#!/usr/bin/env bash
# ctest driver: a sweep task killed by SIGTERM (a scheduler's time limit) or SIGINT exits with 128 + signal and
# says so, writes no part file, keeps an earlier file under that name and leaves no temporary file; running that
# part again completes the set, and the merge equals the unsharded run byte for byte.
# Usage: test_sweep_signal.sh <hvs-sweep> <work folder>
set -uo pipefail
sweep=$1 work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }
base=(--laws D,Ki --radii-mm 1,5 --angles-deg 0.5 --poses 2 --seeds 2 --seed 5 --no-plot)
small=("${base[@]}" --max-iterations 260)
"$sweep" "${small[@]}" --threads 2 --quiet --output whole.csv >/dev/null || fail "the unsharded run failed"
for i in 1 3; do
  "$sweep" "${small[@]}" --threads 1 --quiet --shard $i/3 --output part-$i.csv >/dev/null || fail "part $i failed"
done

for sig in TERM INT; do
  [[ $sig == TERM ]] && want=143 || want=130
  mkdir -p $sig
  echo "precious earlier result" >$sig/part-2.csv
  # Part 2 of a sweep whose runs last far longer than the test: only the signal ends it.
  "$sweep" "${base[@]}" --max-iterations 10000000 --threads 2 --shard 2/3 --output $sig/part-2.csv \
    >$sig/out 2>$sig/err &
  pid=$!
  for _ in $(seq 1200); do # at most 120 s for the temporary file: a guard against a hang, not a timing
    compgen -G "$sig/.part-2.csv.tmp-*" >/dev/null && break
    kill -0 $pid 2>/dev/null || fail "SIG$sig: hvs-sweep ended early: $(cat $sig/err)"
    sleep 0.1
  done
  compgen -G "$sig/.part-2.csv.tmp-*" >/dev/null || { kill -KILL $pid; fail "SIG$sig: no temporary file"; }
  kill -$sig $pid
  wait $pid
  rc=$?
  [[ $rc == "$want" ]] || fail "SIG$sig: exit status $rc, expected $want; $(cat $sig/err)"
  [[ $(tail -n 1 $sig/err) == "hvs-sweep: interrupted by SIG$sig; unfinished output files were discarded" ]] ||
    fail "SIG$sig: last line of stderr: $(tail -n 1 $sig/err)"
  [[ $(cat $sig/part-2.csv) == "precious earlier result" ]] || fail "SIG$sig: the earlier part-2.csv was changed"
  left=$(compgen -G "$sig/.*tmp*")
  [[ -z $left ]] || fail "SIG$sig: temporary files left: $left"
  echo "ok: SIG$sig: exit $rc, no part file written, no temporary file"
done

# Only the killed part again, then the merge.
"$sweep" "${small[@]}" --threads 2 --quiet --shard 2/3 --output part-2.csv >/dev/null || fail "part 2 again failed"
"$sweep" merge part-1.csv part-2.csv part-3.csv --shards 3 --output merged.csv --no-plot >/dev/null ||
  fail "merge failed"
cmp merged.csv whole.csv || fail "merged.csv differs from the unsharded run"
echo "ok: part 2 run again alone, merged: equals the unsharded run"
