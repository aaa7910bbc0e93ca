#!/usr/bin/env bash
# ctest driver of hvs-campaign: a small campaign (a few runs, a fixed seed) whose summary.json is checked against its
# runs.csv and its bounds against the closed forms; the same campaign in 2 shards merged and with 1 thread: the same
# runs.csv and summary.json byte for byte; GNU parallel's shards (when installed); a failure file replayed by
# hvs-servo to the same CSV byte for byte; the envelope's refusals (exit 2, the message, nothing written).
# Usage: test_campaign_app.sh <hvs-campaign> <hvs-servo> <work folder>
set -uo pipefail
campaign=$1 servo=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }

# A small envelope: near the goal, few imperfections, the short runs of a good lab.
cat >small.json <<'JSON'
{"scene.dots": {"choices": [3, 4]}, "scene.size_m": [0.06, 0.09], "scene.distance_m": [0.4, 0.5],
 "scene.turn_deg": [-180, 180], "start.translation_mm": [5, 8], "start.rotation_deg": [0.5, 1],
 "image.intensity_sigma": [2, 4], "image.blur_sigma_px": [0.5, 1], "robot.latency_frames": [0, 2],
 "reach.focal_sigma": [0.0005, 0.001], "robot.odometry.kinematic_error": [0, 0.002]}
JSON
"$campaign" --envelope small.json --runs 4 --seed 11 --output-dir a --threads 2 --quiet >a.log 2>&1 ||
  fail "the campaign exited with $?: $(cat a.log)"
[ -s a/outcomes.png ] || fail "no figure a/outcomes.png"
/usr/bin/python3 - a/runs.csv a/summary.json <<'PY' || exit 1
import csv, json, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#")))
s = json.load(open(sys.argv[2]))
n = len(rows)
assert n == 4 == s["runs"], (n, s["runs"])
count = lambda o: sum(r["outcome"] == o for r in rows)
for key, outcome in [("reached", "reached"), ("false_reached", "false-reached"), ("arrived", "arrived"),
                     ("unconfirmed", "unconfirmed"), ("dwell_limit", "dwell-limit"), ("lost", "lost"),
                     ("diverged", "diverged"), ("not_finished", "not-finished"), ("errors", "error")]:
    assert s[key] == count(outcome), (key, s[key], count(outcome))
k = s["false_reached"]
if k == 0:
    assert abs(s["false_reached_upper95"] - (1 - 0.05 ** (1 / n))) < 1e-12, s["false_reached_upper95"]
r = s["reached"]
if r == n:
    assert abs(s["reached_lower95"] - 0.05 ** (1 / n)) < 1e-12
elif r == 0:
    assert s["reached_lower95"] == 0
else:  # P(X >= r | n, p) = 0.05 at the bound
    from math import comb
    p = s["reached_lower95"]
    tail = sum(comb(n, i) * p ** i * (1 - p) ** (n - i) for i in range(r, n + 1))
    assert abs(tail - 0.05) < 1e-9, tail
times = sorted(float(x["time_to_goal_s"]) for x in rows if x["outcome"] == "reached" and x["time_to_goal_s"])
if times:
    m = len(times)
    med = times[m // 2] if m % 2 else 0.5 * (times[m // 2 - 1] + times[m // 2])
    assert abs(s["median_time_s"] - med) < 1e-9, (s["median_time_s"], med)
print("summary ok:", s)
PY

# 1 thread, and 2 shards merged: the same files byte for byte.
"$campaign" --envelope small.json --runs 4 --seed 11 --output-dir b --threads 1 --quiet --no-plot >b.log 2>&1 ||
  fail "1 thread: $(cat b.log)"
cmp a/runs.csv b/runs.csv || fail "1 thread and 2 threads differ"
for k in 1 2; do
  "$campaign" --envelope small.json --runs 4 --seed 11 --output-dir c --shard $k/2 --quiet >c$k.log 2>&1 ||
    fail "shard $k/2: $(cat c$k.log)"
done
"$campaign" merge --output-dir c c/runs-2-of-2.csv c/runs-1-of-2.csv --no-plot >m.log 2>&1 || fail "merge: $(cat m.log)"
cmp a/runs.csv c/runs.csv || fail "the merged shards differ from the unsharded campaign"
cmp a/summary.json c/summary.json || fail "the merged summary differs"
if command -v parallel >/dev/null; then
  parallel "$campaign" --envelope small.json --runs 4 --seed 11 --output-dir p --shard {}/4 --threads 1 --quiet \
    ::: 1 2 3 4 </dev/null >p.log 2>&1 || fail "parallel: $(cat p.log)"
  "$campaign" merge --output-dir p p/runs-*-of-4.csv --no-plot >/dev/null 2>&1 || fail "merge of parallel's parts"
  cmp a/runs.csv p/runs.csv || fail "GNU parallel's 4 shards merged differ from the unsharded campaign"
fi

# The Slurm scripts, each array task run here as Slurm runs it (SLURM_ARRAY_TASK_ID), then the merge job's script.
slurm=$(dirname "$0")/../apps/hvs-campaign/slurm
for k in 1 2; do
  SLURM_ARRAY_TASK_ID=$k HVS_CAMPAIGN=$campaign bash "$slurm/campaign-array.sbatch" s 2 --envelope small.json --runs 4 \
    --seed 11 >s$k.log 2>&1 || fail "campaign-array.sbatch task $k: $(cat s$k.log)"
done
HVS_CAMPAIGN=$campaign bash "$slurm/campaign-merge.sbatch" s 2 --no-plot >sm.log 2>&1 || fail "merge job: $(cat sm.log)"
cmp a/runs.csv s/runs.csv || fail "the Slurm scripts' shards merged differ from the unsharded campaign"
SLURM_ARRAY_TASK_ID=3 bash "$slurm/campaign-array.sbatch" s 2 >s3.log 2>&1
[ $? -eq 2 ] && grep -q "array task 3 is not a shard of 2" s3.log || fail "task 3 of 2: $(cat s3.log)"

# SIGINT once the work has begun (its folder made): exit 130, runs.csv not written, no temporary file left.
"$campaign" --envelope small.json --runs 200 --seed 11 --output-dir i --threads 2 --quiet --no-plot >i.log 2>&1 &
pid=$!
while [ ! -d i/failures ] && kill -0 $pid 2>/dev/null; do sleep 0.05; done
kill -INT $pid
wait $pid
rc=$?
[ $rc -eq 130 ] || fail "SIGINT: exit $rc ($(cat i.log))"
grep -q "^hvs-campaign: interrupted by SIGINT; unfinished output files were discarded$" i.log || fail "$(cat i.log)"
[ -z "$(find i -type f)" ] || fail "SIGINT left files: $(find i -type f)"

# A failure: a dot hidden longer than the tracker waits for it (25 frames) is lost; its file replays byte for byte.
cat >lost.json <<'JSON'
{"scene.size_m": [0.06, 0.08], "scene.distance_m": [0.45, 0.5], "start.translation_mm": [5, 6],
 "image.intensity_sigma": [2, 3], "occlusions": {"count": [1, 1], "from": [5, 10], "frames": [400, 500]}}
JSON
"$campaign" --envelope lost.json --runs 1 --seed 3 --output-dir f --quiet --no-plot >f.log 2>&1 || fail "$(cat f.log)"
ls f/failures/run-0.json >/dev/null 2>&1 || fail "no failure file: $(cat f/runs.csv)"
outcome=$(tail -n 1 f/runs.csv | /usr/bin/python3 -c "
import csv, sys; h = open('f/runs.csv').read().splitlines()[1].split(','); print(sys.stdin.read().strip().split(',')[h.index('status')])")
"$servo" --scenario f/failures/run-0.json --law Reach --output replay.csv >replay.log 2>&1 ||
  fail "hvs-servo on the failure file: $(cat replay.log)"
cmp replay.csv f/failures/run-0.csv || fail "the replay differs from the campaign's run"
grep -q "^status $outcome " replay.log || fail "hvs-servo's status is not the campaign's $outcome: $(grep ^status replay.log)"
"$campaign" --envelope lost.json --seed 3 --print-run 0 >print.json || fail "--print-run 0"
cmp print.json <(sed 2d f/failures/run-0.json) || fail "--print-run 0 is not the failure file's scenario"

# Refusals: exit 2, the message, nothing written.
refuse() { # expected message, envelope text
  printf '%s' "$2" >bad.json
  "$campaign" --envelope bad.json --runs 2 --output-dir bad --quiet >bad.out 2>bad.err
  rc=$?
  [ $rc -eq 2 ] || fail "exit $rc for $2"
  [ "$(cat bad.err)" = "$1" ] || fail "expected '$1', got '$(cat bad.err)'"
  [ ! -e bad ] || fail "wrote bad/ for $2"
}
refuse "hvs-campaign: envelope bad.json: robot.latency: not a scenario key of the table (docs/scenario.md) nor a campaign member (docs/campaign.md)" '{"robot.latency": [0, 4]}'
refuse "hvs-campaign: envelope bad.json: robot.latency_frames: the range [0, 2000] is outside the key's own range (robot.latency_frames: must be an integer in [0, 1000], got 2000)" '{"robot.latency_frames": [0, 2000]}'
refuse "hvs-campaign: envelope bad.json: image.card_margin: expected a range [lo, hi] or {\"choices\": [...]}, got \"none\"" '{"image.card_margin": "none"}'
"$campaign" --envelope small.json --runs 0 --output-dir bad >bad.out 2>bad.err
[ $? -eq 2 ] && grep -q "^hvs-campaign: --runs: must be an integer in \[1, 10000000\], got 0$" bad.err || fail "--runs 0: $(cat bad.err)"
"$campaign" --envelope small.json --runs 2 --shard 3/2 --output-dir bad >bad.out 2>bad.err
[ $? -eq 2 ] && grep -q "^hvs-campaign: --shard: expected i/n with 1 <= i <= n, got '3/2'$" bad.err || fail "--shard 3/2: $(cat bad.err)"
"$campaign" merge --output-dir bad c/runs-1-of-2.csv >bad.out 2>bad.err
[ $? -eq 2 ] && grep -q "^hvs-campaign: merge: shard 2/2 is missing$" bad.err || fail "merge of one part: $(cat bad.err)"
[ ! -e bad ] || fail "wrote bad/"
echo "ok: the summary of $(($(wc -l <a/runs.csv) - 2)) runs against runs.csv, threads and shards byte for byte, a failure replayed, the refusals"
