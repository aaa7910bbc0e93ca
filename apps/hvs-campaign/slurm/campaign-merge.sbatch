#!/usr/bin/env bash
#SBATCH --job-name=hvs-campaign-merge
#SBATCH --cpus-per-task=1
# The merge job of an hvs-campaign job array: joins DIR/runs-1-of-N.csv .. runs-N-of-N.csv into DIR/runs.csv (byte for
# byte the file of an unsharded campaign), then writes DIR/summary.json and DIR/outcomes.png. By hand:
#   sbatch --dependency=afterok:<array job id> campaign-merge.sbatch DIR 16 [--no-plot] [--python PATH]
# Arguments: DIR, N (the size of the array), then options of hvs-campaign merge. Environment: HVS_CAMPAIGN as for
# campaign-array.sbatch. Exit status: that of hvs-campaign merge (2: a part missing, corrupt or of another campaign;
# nothing is written then).
set -euo pipefail
me=campaign-merge.sbatch
if [[ $# -lt 2 ]]; then
  echo "$me: expected DIR N [hvs-campaign merge options], got $# arguments" >&2
  exit 2
fi
dir=$1 shards=$2
shift 2
if [[ ! $shards =~ ^[1-9][0-9]{0,5}$ ]] || ((shards < 2)); then
  echo "$me: N (the number of shards) must be an integer in [2, 999999], got '$shards'" >&2
  exit 2
fi
parts=()
for ((i = 1; i <= shards; ++i)); do
  parts+=("$dir/runs-$i-of-$shards.csv")
done
exec "${HVS_CAMPAIGN:-hvs-campaign}" merge --output-dir "$dir" "${parts[@]}" "$@"
