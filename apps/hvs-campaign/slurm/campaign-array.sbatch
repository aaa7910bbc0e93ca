#!/usr/bin/env bash
#SBATCH --job-name=hvs-campaign
#SBATCH --cpus-per-task=1
# One task of an hvs-campaign job array: task i of an array 1-N runs shard i/N of the campaign into
# DIR/runs-i-of-N.csv (and its failure files into DIR/failures/). By hand:
#   sbatch --array=1-16 campaign-array.sbatch DIR 16 --envelope lab-envelope.json --runs 1000 --seed 1
#   sbatch --dependency=afterok:<array job id> campaign-merge.sbatch DIR 16
# Arguments: DIR, N (the number of shards: the array must be a subset of 1-N), then the options of hvs-campaign
# (without --shard, --output-dir and --threads, which this sets). Environment: HVS_CAMPAIGN, the hvs-campaign to run
# (default: hvs-campaign on PATH). The task runs with --threads SLURM_CPUS_PER_TASK (1 if unset). A task killed by
# the scheduler leaves no part file (hvs-campaign writes it under a temporary name); run that task again.
# Exit status: that of hvs-campaign; 2 for a bad argument (a task outside 1-N, not in an array).
set -euo pipefail
me=campaign-array.sbatch
if [[ $# -lt 2 ]]; then
  echo "$me: expected DIR N [hvs-campaign options], got $# arguments" >&2
  exit 2
fi
dir=$1 shards=$2
shift 2
if [[ ! $shards =~ ^[1-9][0-9]{0,5}$ ]] || ((shards < 2)); then
  echo "$me: N (the number of shards) must be an integer in [2, 999999], got '$shards'" >&2
  exit 2
fi
task=${SLURM_ARRAY_TASK_ID:-}
if [[ -z $task ]]; then
  echo "$me: not a task of a job array (no SLURM_ARRAY_TASK_ID); submit with sbatch --array=1-$shards" >&2
  exit 2
fi
if ((task < 1 || task > shards)); then
  echo "$me: array task $task is not a shard of $shards (N): the array must be within 1-$shards" >&2
  exit 2
fi
exec "${HVS_CAMPAIGN:-hvs-campaign}" "$@" --shard "$task/$shards" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --output-dir "$dir" --quiet
