#!/usr/bin/env bash
#SBATCH --job-name=hvs-sweep
#SBATCH --cpus-per-task=1
# One task of an hvs-sweep job array: task i of an array 1-N runs part i/N of the sweep into DIR/parts/part-i.csv.
# Usually sent by submit.sh; by hand:
#   sbatch --array=1-16 --cpus-per-task=4 sweep-array.sbatch DIR 16 --poses 64 --depth pose   # the sweep's options
# Arguments: DIR, N (the number of parts: the array must be a subset of 1-N), then the options of hvs-sweep.
# Environment: HVS_SWEEP, the hvs-sweep to run (default: hvs-sweep on PATH). The task runs with
# --threads SLURM_CPUS_PER_TASK (1 if unset). hvs-sweep writes its part under a temporary name and renames it when
# complete: a task killed by the scheduler (time limit, scancel: SIGTERM) leaves no part file, and running that
# task again (submit.sh --rerun i) completes the set.
# Exit status: that of hvs-sweep; 2 for a bad argument (a task outside 1-N, not in an array).
set -euo pipefail
me=sweep-array.sbatch
if [[ $# -lt 2 ]]; then
  echo "$me: expected DIR N [hvs-sweep options], got $# arguments" >&2
  exit 2
fi
dir=$1 shards=$2
shift 2
if [[ ! $shards =~ ^[1-9][0-9]{0,5}$ ]]; then
  echo "$me: N (the number of parts) must be an integer in [1, 999999], got '$shards'" >&2
  exit 2
fi
task=${SLURM_ARRAY_TASK_ID:-}
if [[ -z $task ]]; then
  echo "$me: not a task of a job array (no SLURM_ARRAY_TASK_ID); submit with sbatch --array=1-$shards" >&2
  exit 2
fi
if ((task < 1 || task > shards)); then
  echo "$me: array task $task is not a part of $shards (N): the array must be within 1-$shards" >&2
  exit 2
fi
exec "${HVS_SWEEP:-hvs-sweep}" "$@" --shard "$task/$shards" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --output "$dir/parts/part-$task.csv"
