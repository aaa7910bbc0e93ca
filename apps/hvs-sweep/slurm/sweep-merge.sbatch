#!/usr/bin/env bash
#SBATCH --job-name=hvs-sweep-merge
#SBATCH --cpus-per-task=1
# The merge job of an hvs-sweep job array: joins DIR/parts/part-1.csv .. part-N.csv into DIR/sweep.csv (byte for
# byte the file of an unsharded run), then writes DIR/sweep-summary.csv and the plots (DIR/sweep-rate.png,
# DIR/sweep-errors.png). Sent by submit.sh with --dependency=afterok on the array; by hand:
#   sbatch --dependency=afterok:<array job id> sweep-merge.sbatch DIR 16 [--no-plot] [--python PATH]
# Arguments: DIR, N (the size of the array), then options of hvs-sweep merge. Environment: HVS_SWEEP as for
# sweep-array.sbatch. Exit status: that of hvs-sweep merge (2: a part missing, corrupt, of another sweep or of a
# number of parts other than N; nothing is written then).
set -euo pipefail
me=sweep-merge.sbatch
if [[ $# -lt 2 ]]; then
  echo "$me: expected DIR N [hvs-sweep merge options], got $# arguments" >&2
  exit 2
fi
dir=$1 shards=$2
shift 2
if [[ ! $shards =~ ^[1-9][0-9]{0,5}$ ]]; then
  echo "$me: N (the number of parts) must be an integer in [1, 999999], got '$shards'" >&2
  exit 2
fi
parts=()
for ((i = 1; i <= shards; ++i)); do
  parts+=("$dir/parts/part-$i.csv")
done
exec "${HVS_SWEEP:-hvs-sweep}" merge "${parts[@]}" --shards "$shards" --output "$dir/sweep.csv" "$@"
