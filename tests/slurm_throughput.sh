#!/usr/bin/env bash
# Throughput of hvs-sweep through Slurm (not a ctest test: it measures). Starts the one-node cluster of
# tests/slurm_local.sh, sends the sweep with apps/hvs-sweep/slurm/submit.sh (--no-plot), waits for the merge job and
# prints: runs, wall time from submission to the end of the merge job, the CPU time of the tasks (their own
# "CPU x s" lines: std::clock() of each hvs-sweep), runs per CPU-second, CPU per run and per iteration, and the
# load average before and after (the machine may be shared). Then stops the cluster (nothing left running).
# Usage: tests/slurm_throughput.sh <hvs-sweep> <work folder> <parts> <cpus per task> -- <sweep options>
#   e.g. tests/slurm_throughput.sh build/apps/hvs-sweep/hvs-sweep /tmp/tp 16 1 -- --poses 128 --depth true \
#          --laws D,C,M,G,N,K,Ks,Ki --radii-mm 1,2,5,10,20 --angles-deg 0.5,1,2,5
set -uo pipefail
[[ $# -ge 5 && $5 == -- ]] || { echo "usage: $0 <hvs-sweep> <work folder> <parts> <cpus per task> -- <sweep options>" >&2; exit 2; }
sweep=$(realpath "$1") work=$2 parts=$3 task_cpus=$4
shift 5
export HVS_SWEEP=$sweep
here=$(cd "$(dirname "$0")" && pwd)
source "$here/slurm_local.sh"
slurm_local_start "$work"

load0=$(cut -d' ' -f1-3 /proc/loadavg)
t0=$(date +%s.%N)
out=$("$here/../apps/hvs-sweep/slurm/submit.sh" --shards "$parts" --cpus-per-task "$task_cpus" --dir "$work/run" --no-plot \
  -- "$@" 2>&1) || fail "submit.sh: $out"
echo "$out"
array_id=$(sed -n 's/^array job: //p' <<<"$out")
merge_id=$(sed -n 's/^merge job: //p' <<<"$out")
jobs_ids+=("$array_id" "$merge_id")
until ended "$merge_id"; do # polled every 2 s: the poll costs CPU too
  sleep 2
done
t1=$(date +%s.%N)
load1=$(cut -d' ' -f1-3 /proc/loadavg)
[[ $(state "$merge_id") == COMPLETED ]] || fail "merge job $merge_id: $(state "$merge_id")"
awk -v t0="$t0" -v t1="$t1" -v load0="$load0" -v load1="$load1" -v parts="$parts" -v cpus="$task_cpus" '
  /^[0-9]+ runs, [0-9]+ iterations in / {
    runs += $1; iters += $3; task_wall += $6
    for (i = 1; i <= NF; ++i) if ($i == "CPU") { cpu += $(i + 1); break } # "CPU x s", not "per CPU second"
  }
  END {
    wall = t1 - t0
    printf "throughput: %d runs, %d iterations, %d parts x %d CPU; wall %.1f s (submission to the end of the merge job)\n", runs, iters, parts, cpus, wall
    printf "throughput: tasks: %.1f s of CPU, %.1f s of wall in all; %.2f runs per CPU-second, %.2f ms of CPU per run, %.1f us per iteration\n", cpu, task_wall, runs / cpu, 1000 * cpu / runs, 1e6 * cpu / iters
    printf "throughput: load average before %s, after %s\n", load0, load1
  }' "$work"/run/logs/part-*.log
wc -l <"$work/run/sweep.csv" | awk '{ printf "throughput: %s: %d rows\n", "'"$work/run/sweep.csv"'", $1 - 2 }'
