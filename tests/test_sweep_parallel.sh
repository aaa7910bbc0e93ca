#!/usr/bin/env bash
# ctest driver: the README's GNU parallel line on a small sweep (4 parts at once, one thread each), then merge:
# the merged CSV equals, byte for byte, the CSV of an unsharded run. Skipped (exit 77) without GNU parallel
# (cmake/install-deps.sh installs it).
# Usage: test_sweep_parallel.sh <hvs-sweep> <work folder>
set -uo pipefail
sweep=$1 work=$2
command -v parallel >/dev/null || { echo "SKIPPED: GNU parallel not found (cmake/install-deps.sh installs it)"; exit 77; }
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }
small=(--laws D,Ki --radii-mm 1,5 --angles-deg 0.5 --poses 2 --seeds 2 --max-iterations 260 --seed 5 --no-plot)
"$sweep" "${small[@]}" --threads 2 --quiet --output whole.csv >/dev/null || fail "the unsharded run failed"
# The README's line, with this sweep's options: parallel hvs-sweep ... --shard {}/16 --threads 1 --output part-{}.csv
parallel "$sweep" "${small[@]}" --shard {}/4 --threads 1 --output part-{}.csv ::: $(seq 1 4) </dev/null >parallel.log 2>&1 ||
  fail "parallel exited with $?: $(cat parallel.log)"
"$sweep" merge part-*.csv --shards 4 --output merged.csv --no-plot >/dev/null || fail "merge failed"
cmp merged.csv whole.csv || fail "merged.csv differs from the unsharded run"
echo "ok: GNU parallel, 4 parts, merged: the same $(($(wc -l <merged.csv) - 2)) runs as the unsharded run"
