#!/usr/bin/env bash
# Sends an hvs-sweep to Slurm: a job array of N parts (sweep-array.sbatch) and a merge job (sweep-merge.sbatch)
# that starts when every task has succeeded (--dependency=afterok), and prints both job ids.
#
#   apps/hvs-sweep/slurm/submit.sh --shards 16 --dir results/sweep -- --poses 64 --depth pose
#   apps/hvs-sweep/slurm/submit.sh --shards 16 --dir results/sweep --rerun 3,7 -- --poses 64 --depth pose
#
# Options (before --; after it come the options of the sweep, as for hvs-sweep, without --shard, --output and
# --threads, which the workflow sets):
#   --shards N           number of parts = array tasks 1-N (required)
#   --dir DIR            results folder (required): DIR/parts/part-i.csv, DIR/logs/, DIR/sweep.csv and its
#                        summary and plots
#   --cpus-per-task C    CPUs (and hvs-sweep --threads) per task (default 1)
#   --rerun LIST         send only these tasks again (e.g. 3 or 2,5-7), and a new merge job: after a task was
#                        killed (time limit) or failed; the parts already in DIR/parts must be of the same sweep
#   --no-plot            the merge job writes the CSVs only
#   --python PATH        interpreter with matplotlib for the merge job's plots (default /usr/bin/python3)
# The jobs start in the current folder (sbatch's default), so relative paths among the options (--scenario) hold.
# Environment: HVS_SWEEP, the hvs-sweep to run (default: hvs-sweep on PATH; it must be reachable from the compute
# nodes, and so must DIR); sbatch's own input variables (SBATCH_PARTITION, SBATCH_TIMELIMIT, SBATCH_ACCOUNT, ...)
# apply to both jobs.
# Output: "array job: ID" and "merge job: ID" on stdout. A task killed by the scheduler leaves no part file and
# the merge job is cancelled (--kill-on-invalid-dep=yes); --rerun that task.
# Exit status: 0 sent; 2 bad option, sweep option (checked by hvs-sweep --check), or a DIR that holds another
# sweep (nothing is sent then); 1 sbatch failed.
set -euo pipefail
me=submit.sh
here=$(cd "$(dirname "$0")" && pwd)
die() { echo "$me: $*" >&2; exit 2; }

shards="" dir="" cpus=1 rerun="" merge_opts=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --shards) [[ $# -ge 2 ]] || die "--shards: needs a value"; shards=$2; shift 2 ;;
    --dir) [[ $# -ge 2 ]] || die "--dir: needs a value"; dir=$2; shift 2 ;;
    --cpus-per-task) [[ $# -ge 2 ]] || die "--cpus-per-task: needs a value"; cpus=$2; shift 2 ;;
    --rerun) [[ $# -ge 2 ]] || die "--rerun: needs a value"; rerun=$2; shift 2 ;;
    --no-plot) merge_opts+=(--no-plot); shift ;;
    --python) [[ $# -ge 2 ]] || die "--python: needs a value"; merge_opts+=(--python "$2"); shift 2 ;;
    -h | --help) sed -n '2,25p' "$0"; exit 0 ;;
    --) shift; break ;;
    *) die "unknown option '$1' (the sweep's options come after --)" ;;
  esac
done
sweep_opts=("$@")

[[ $shards =~ ^[1-9][0-9]{0,5}$ ]] || die "--shards: must be an integer in [1, 999999], got '$shards'"
[[ -n $dir ]] || die "--dir: required (the results folder)"
[[ $cpus =~ ^[1-9][0-9]{0,3}$ ]] || die "--cpus-per-task: must be an integer in [1, 9999], got '$cpus'"
for o in "${sweep_opts[@]}"; do
  case "$o" in
    --shard | --shard=* | --output | --output=* | --threads | --threads=*)
      die "$o: set by the workflow (--shard i/N, --output DIR/parts/part-i.csv, --threads C), not a sweep option" ;;
    merge) die "merge: the merge job runs it; give the sweep's options after --" ;;
  esac
done

# The tasks to send: 1-N, or the --rerun list, each within 1..N.
array="1-$shards"
if [[ -n $rerun ]]; then
  IFS=, read -r -a items <<<"$rerun"
  for item in "${items[@]}"; do
    [[ $item =~ ^([0-9]+)(-([0-9]+))?$ ]] || die "--rerun: expected task numbers and ranges (3 or 2,5-7), got '$rerun'"
    lo=${BASH_REMATCH[1]} hi=${BASH_REMATCH[3]:-${BASH_REMATCH[1]}}
    ((10#$lo >= 1 && 10#$hi <= shards && 10#$lo <= 10#$hi)) ||
      die "--rerun: task $item is not within 1-$shards (--shards $shards, the array's size)"
  done
  array=$rerun
fi

sweep=${HVS_SWEEP:-$(command -v hvs-sweep || true)}
[[ -n $sweep && -x $sweep ]] || die "hvs-sweep: not found (put it on PATH or set HVS_SWEEP), got '${sweep}'"
sweep=$(cd "$(dirname "$sweep")" && pwd)/$(basename "$sweep")
export HVS_SWEEP=$sweep # for the jobs: sbatch passes the environment on (--export=ALL, its default)

# The sweep's options, checked now rather than in N tasks; its metadata line identifies the sweep.
if ! check=$("$sweep" "${sweep_opts[@]}" --check 2>&1); then
  echo "$me: the sweep's options: $check" >&2
  exit 2
fi
metadata=$(sed -n 's/^metadata: //p' <<<"$check")
echo "$me: $(head -n 1 <<<"$check" | sed "s/; [0-9]* threads$//")"

mkdir -p "$dir/parts" "$dir/logs"
dir=$(cd "$dir" && pwd)
if [[ -e $dir/sweep.csv ]]; then
  die "$dir/sweep.csv: exists (a merged sweep); give another --dir"
fi
shopt -s nullglob
existing=("$dir"/parts/part-*.csv)
if [[ -z $rerun && ${#existing[@]} -gt 0 ]]; then
  die "${existing[0]}: exists (a part of an earlier submission); give another --dir, or --rerun the missing tasks"
fi
for f in "${existing[@]}"; do
  i=${f##*/part-}
  i=${i%.csv}
  [[ $(head -n 1 "$f") == "$metadata" ]] || die "$f: a part of a different sweep (line 1 differs from these options)"
  [[ $(sed -n 2p "$f") == "# shard $i/$shards" ]] ||
    die "$f: line 2 is '$(sed -n 2p "$f")', expected '# shard $i/$shards' (--shards $shards)"
done

sbatch=${SBATCH:-sbatch}
array_id=$("$sbatch" --parsable --array="$array" --cpus-per-task="$cpus" \
  --output="$dir/logs/part-%a.log" \
  "$here/sweep-array.sbatch" "$dir" "$shards" "${sweep_opts[@]}") || { echo "$me: sbatch failed" >&2; exit 1; }
array_id=${array_id%%;*}
merge_id=$("$sbatch" --parsable --dependency="afterok:$array_id" --kill-on-invalid-dep=yes \
  --output="$dir/logs/merge-%j.log" \
  "$here/sweep-merge.sbatch" "$dir" "$shards" "${merge_opts[@]}") || {
  echo "$me: sbatch of the merge job failed (the array job $array_id was sent)" >&2
  exit 1
}
merge_id=${merge_id%%;*}
echo "array job: $array_id"
echo "merge job: $merge_id"
