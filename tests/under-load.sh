#!/usr/bin/env bash
# Runs a command while busy loops keep the machine's cores at 100 %, to prove that a test does not depend on the
# machine's speed or load (docs/verification.md, "Tests that wait"). Not a ctest test: a tool for that proof.
#   tests/under-load.sh [--loops N] -- <command...>
# N busy loops (default: nproc) run beside the command; they are stopped by their process ids when the command ends,
# also when it fails or this script is interrupted. Prints the command's wall time and the load average before and
# after, and exits with the command's status.
set -uo pipefail
loops=$(nproc)
if [[ ${1:-} == --loops ]]; then
  loops=${2:-}
  [[ $loops =~ ^[1-9][0-9]*$ ]] || { echo "tests/under-load.sh: --loops needs a count >= 1, got '$loops'" >&2; exit 2; }
  shift 2
fi
[[ ${1:-} == -- && $# -ge 2 ]] || { echo "usage: tests/under-load.sh [--loops N] -- <command...>" >&2; exit 2; }
shift
pids=()
stop() {
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
}
trap stop EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
for ((i = 0; i < loops; ++i)); do
  (while :; do :; done) &
  pids+=($!)
done
load0=$(cut -d' ' -f1-3 /proc/loadavg)
t0=$SECONDS
"$@"
rc=$?
echo "under-load: '$*' exit $rc in $((SECONDS - t0)) s beside $loops busy loops (pids ${pids[*]}); load average" \
  "$load0 before, $(cut -d' ' -f1-3 /proc/loadavg) after" >&2
exit "$rc"
