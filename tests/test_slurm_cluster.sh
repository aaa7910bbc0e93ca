#!/usr/bin/env bash
# ctest driver (label cluster): a one-node Slurm cluster on this machine runs the workflow of
# apps/hvs-sweep/slurm/ on a small sweep (4 array tasks), and
#   1. the merged CSV equals, byte for byte, the CSV of an unsharded run of the same sweep;
#   2. a task cancelled while it runs (scancel: SIGTERM, as at a time limit) leaves no part file and no temporary
#      file, the merge job is cancelled with it, and submit.sh --rerun of that task alone completes the merge
#      (the same CSV again);
#   3. submit.sh refuses (exit 2, nothing sent) a --rerun outside the array, options of another sweep, another
#      number of parts and a folder already used; sweep-array.sbatch refuses a task outside 1-N (exit 2).
# It starts munged, slurmctld and slurmd from a configuration written to a fresh temporary folder (its own munge
# key and socket, its own ports, state and spool folders, proctrack/linuxproc, task/none), and a trap stops every
# process it started, by process id, and checks that none is left, also when a step fails.
# Skipped (exit 77, reason on stdout) when not root or when slurm-wlm / munge are not installed
# (cmake/install-deps.sh installs them). Every wait is bounded (a guard against a hang, not a timing assertion).
# Usage: test_slurm_cluster.sh <hvs-sweep> <source folder> <work folder>
set -uo pipefail
sweep=$(realpath "$1") src=$2 work=$3
export HVS_SWEEP=$sweep # what the jobs run (submit.sh passes it on)
submit=$src/apps/hvs-sweep/slurm/submit.sh

source "$(dirname "$0")/slurm_local.sh"
slurm_local_start "$work"

# ---- the sweep: 96 runs of 1500 iterations, pose depth; 4 tasks of 24 runs (about 1.5 s of CPU each, long enough
# to be cancelled while running)
base=(--laws D,C,Ki,K --radii-mm 1,5 --angles-deg 0.5,1 --poses 3 --seeds 2)
small=("${base[@]}" --seed 7)
"$sweep" "${small[@]}" --threads 2 --quiet --no-plot --output "$work/unsharded.csv" >"$work/unsharded.log" ||
  fail "the unsharded run failed: $(cat "$work/unsharded.log")"

send() { # send <out file> <submit.sh arguments>: runs submit.sh, records the job ids
  local out=$1
  shift
  "$submit" "$@" >"$out" 2>&1 || fail "submit.sh $*: exit $?: $(cat "$out")"
  array_id=$(sed -n 's/^array job: //p' "$out")
  merge_id=$(sed -n 's/^merge job: //p' "$out")
  [[ $array_id =~ ^[0-9]+$ && $merge_id =~ ^[0-9]+$ ]] || fail "submit.sh printed no job ids: $(cat "$out")"
  jobs_ids+=("$array_id" "$merge_id")
}

# 1. The whole workflow.
run1=$work/run1
send "$work/submit1.out" --shards 4 --dir "$run1" --no-plot -- "${small[@]}"
log "sent array job $array_id and merge job $merge_id"
wait_for 300 "merge job $merge_id ended" ended "$merge_id"
[[ $(state "$merge_id") == COMPLETED ]] ||
  fail "merge job $merge_id: $(state "$merge_id"); $(cat "$run1"/logs/*.log 2>/dev/null | tail -n 20)"
cmp "$run1/sweep.csv" "$work/unsharded.csv" || fail "$run1/sweep.csv differs from the unsharded run"
[[ -s $run1/sweep-summary.csv ]] || fail "the merge job wrote no summary"
log "ok: the merged CSV of 4 array tasks equals the unsharded run ($(($(wc -l <"$run1/sweep.csv") - 2)) runs)"

# The array script by hand with a task outside 1-N: the task fails with exit 2 and says why, nothing is written.
bad=$(sbatch --parsable --array=5 --output="$work/bad-%a.log" "$src/apps/hvs-sweep/slurm/sweep-array.sbatch" \
  "$work/bad" 4 "${small[@]}") || fail "sbatch of the array script failed"
jobs_ids+=("${bad%%;*}")
wait_for 120 "array job $bad ended" ended "${bad%%;*}_5"
[[ $(state "${bad%%;*}_5") == FAILED ]] && grep -q "array task 5 is not a part of 4 (N)" "$work/bad-5.log" ||
  fail "array task 5 of 4: $(state "${bad%%;*}_5"): $(cat "$work/bad-5.log")"
[[ ! -e $work/bad ]] || fail "array task 5 of 4 wrote $work/bad"
log "ok: sweep-array.sbatch refused array task 5 of 4 parts: $(cat "$work/bad-5.log")"

# 2. A task cancelled while it runs, then rerun alone.
run2=$work/run2
send "$work/submit2.out" --shards 4 --dir "$run2" --no-plot -- "${small[@]}"
# Task 2 is held still, so that it cannot end before scancel on any machine: its hvs-sweep is stopped (SIGSTOP) as
# soon as it exists, then let run in steps of 10 ms (SIGCONT ... SIGSTOP) until its temporary part exists (its
# handler is installed and its runs begun: 24 runs of 1500 iterations, about 150 steps' work here), and left stopped
# there. scancel sends SIGCONT, then SIGTERM (slurmd continues stopped tasks before it signals them).
task2_pid() { # the hvs-sweep of part 2 of run2, from /proc with builtins only (procps may be missing)
  local f p line args
  for f in /proc/[0-9]*/stat; do
    { read -r line <"$f"; } 2>/dev/null || continue
    [[ $line == *"(hvs-sweep)"* ]] || continue
    p=${f#/proc/} p=${p%/stat}
    { mapfile -d '' args <"/proc/$p/cmdline"; } 2>/dev/null || continue
    [[ " ${args[*]} " == *" --shard 2/4 "* && " ${args[*]} " == *" $run2/parts/part-2.csv "* ]] && echo "$p" && return 0
  done
  return 1
}
end=$((SECONDS + 120))
until pid2=$(task2_pid); do
  ((SECONDS < end)) || fail "task 2 of array job $array_id: no hvs-sweep process after 120 s"
  sleep 0.01
done
kill -STOP "$pid2" || fail "task 2 (pid $pid2) ended before it could be stopped"
until compgen -G "$run2/parts/.part-2.csv.tmp-*" >/dev/null; do
  ((SECONDS < end)) || fail "task 2 of array job $array_id: no temporary file after 120 s"
  kill -CONT "$pid2" 2>/dev/null || fail "task 2 (pid $pid2) ended before its temporary file appeared"
  sleep 0.01
  kill -STOP "$pid2" 2>/dev/null
done
log "task 2 (pid $pid2) held stopped with its temporary part open"
scancel "${array_id}_2"
task2_ended() { ended "${array_id}_2"; }
wait_for 60 "task 2 ended after scancel" task2_ended
[[ $(state "${array_id}_2") == CANCELLED ]] ||
  fail "task 2 ended $(state "${array_id}_2") before it could be cancelled (the test's sweep is too short)"
wait_for 120 "merge job $merge_id cancelled with its dependency" ended "$merge_id"
[[ $(state "$merge_id") == CANCELLED ]] || fail "merge job $merge_id: $(state "$merge_id"), expected CANCELLED"
for i in 1 3 4; do
  task_done() { ended "${array_id}_$i"; }
  wait_for 120 "task $i ended" task_done
done
[[ ! -e $run2/parts/part-2.csv ]] || fail "the cancelled task left $run2/parts/part-2.csv"
left=$(compgen -G "$run2/parts/.*tmp*")
[[ -z $left ]] || fail "the cancelled task left temporary files: $left"
grep -q "interrupted by SIGTERM" "$run2/logs/part-2.log" ||
  fail "task 2's log does not say it was interrupted by SIGTERM: $(cat "$run2/logs/part-2.log")"
[[ ! -e $run2/sweep.csv ]] || fail "a merged file appeared without task 2"
log "ok: task 2 cancelled while running: no part-2.csv, no temporary file, merge job cancelled"

# 3. Refusals before the rerun: nothing sent, exit 2, the value named.
refuse() { # refuse <expected message> <submit.sh arguments>
  local expect=$1 out rc
  shift
  out=$("$submit" "$@" 2>&1)
  rc=$?
  [[ $rc == 2 && $out == *"$expect"* && $out != *"array job:"* ]] ||
    fail "submit.sh $*: expected exit 2 and '$expect', got $rc: $out"
  log "ok: refused: $(tail -n 1 <<<"$out")"
}
refuse "--rerun: task 5 is not within 1-4" --shards 4 --dir "$run2" --rerun 5 --no-plot -- "${small[@]}"
refuse "part-1.csv: a part of a different sweep" --shards 4 --dir "$run2" --rerun 2 --no-plot -- "${base[@]}" \
  --seed 8
refuse "part-1.csv: line 2 is '# shard 1/4', expected '# shard 1/3'" --shards 3 --dir "$run2" --rerun 2 \
  --no-plot -- "${small[@]}"
refuse "part-1.csv: exists" --shards 4 --dir "$run2" --no-plot -- "${small[@]}"

send "$work/submit3.out" --shards 4 --dir "$run2" --rerun 2 --no-plot -- "${small[@]}"
wait_for 300 "rerun merge job $merge_id ended" ended "$merge_id"
[[ $(state "$merge_id") == COMPLETED ]] ||
  fail "rerun merge job $merge_id: $(state "$merge_id"); $(tail -n 20 "$run2"/logs/merge-*.log)"
cmp "$run2/sweep.csv" "$work/unsharded.csv" || fail "$run2/sweep.csv (after the rerun) differs from the unsharded run"
log "ok: rerunning task 2 alone completed the merge; the CSV equals the unsharded run"
