#!/usr/bin/env bash
# ctest driver: an app interrupted by SIGINT or SIGTERM in the middle of a long run exits with 128 + signal,
# says so on the last line of stderr, leaves a pre-existing output file untouched and no temporary file behind.
# Then (issue 24) SIGTERM in the middle of each app's costliest step, where no iteration checks the signal: the
# app must stop within a second (the watchdog's 500 ms; the test allows $STOP_BOUND_MS, default 5000, for a loaded
# machine, and prints the time measured), with the same line, status and files.
# Usage: test_apps_interrupt.sh <hvs-servo> <hvs-fig2> <work folder> [<hvs-sweep>]
set -uo pipefail
servo=$1 fig2=$2 work=$3 sweep=${4:-}
bound_ms=${STOP_BOUND_MS:-5000}
pids=()
cleanup() { for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done; }
trap cleanup EXIT
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

# Waits (at most 120 s, a guard against a hang, not a timing assertion) until a temporary file appears in $1,
# i.e. the app has validated its input, opened its output and is running.
wait_for_temp() {
  for _ in $(seq 1200); do
    compgen -G "$1/.*.tmp-*" >/dev/null && return 0
    kill -0 "$2" 2>/dev/null || return 1
    sleep 0.1
  done
  return 1
}

# Waits (at most 120 s) until process $1 has used $2 clock ticks of CPU time (user + system): it is well into
# its work, whatever the machine's load.
wait_for_cpu() {
  for _ in $(seq 1200); do
    local stat
    stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
    stat=${stat##*) }
    read -r -a f <<<"$stat"
    ((f[11] + f[12] >= $2)) && return 0
    sleep 0.1
  done
  return 1
}

now_ms() { echo $(($(date +%s%N) / 1000000)); }

check() { # <name> <signal> <expected status> <folder> <pid> <stderr file> <kept file>...
  local name=$1 sig=$2 want=$3 dir=$4 pid=$5 err=$6
  shift 6
  pids+=("$pid")
  if [[ ${SYNC:-temp} == temp ]]; then
    wait_for_temp "$dir" "$pid" || fail "$name: no temporary file appeared; stderr: $(cat "$err")"
  else
    wait_for_cpu "$pid" "$SYNC" || fail "$name: did not run; stderr: $(cat "$err")"
  fi
  sleep "${SETTLE:-0}"
  local t0 t1
  t0=$(now_ms)
  kill "-$sig" "$pid"
  wait "$pid"
  local rc=$?
  t1=$(now_ms)
  ((t1 - t0 <= bound_ms)) || fail "$name: stopped $((t1 - t0)) ms after SIG$sig, more than $bound_ms ms"
  [[ $rc == "$want" ]] || fail "$name: expected exit status $want, got $rc; stderr: $(cat "$err")"
  # Progress lines may come first; the last line is the reason of the exit.
  local last
  last=$(tail -n 1 "$err")
  [[ $last == *": interrupted by SIG$sig; unfinished output files were discarded" ]] ||
    fail "$name: last line of stderr: $last"
  for f in "$@"; do
    [[ $(cat "$f") == "precious earlier result" ]] || fail "$name: $f was changed"
  done
  local left
  left=$(compgen -G "$dir/.*.tmp-*")
  [[ -z $left ]] || fail "$name: temporary files left behind: $left"
  echo "ok: $name: exit $rc $((t1 - t0)) ms after SIG$sig, '$last'"
}

for sig in INT TERM; do
  [[ $sig == INT ]] && want=130 || want=143
  d=$work/servo_$sig
  mkdir -p "$d"
  echo "precious earlier result" >"$d/out.csv"
  # A run far longer than the test: only the signal can end it.
  "$servo" --law Ki --depth true --iterations 10000000 --output "$d/out.csv" 2>"$d/stderr" >/dev/null &
  check "hvs-servo SIG$sig" "$sig" "$want" "$d" $! "$d/stderr" "$d/out.csv"
done

d=$work/fig2
mkdir -p "$d"
for f in D.csv Ki.csv summary.csv; do echo "precious earlier result" >"$d/$f"; done
"$fig2" --output-dir "$d" --iterations 10000000 --threads 2 --no-plot 2>"$d/stderr" >/dev/null &
check "hvs-fig2 SIGINT" INT 130 "$d" $! "$d/stderr" "$d/D.csv" "$d/Ki.csv" "$d/summary.csv"

# ---- The costliest steps, where no iteration checks the signal (the watchdog ends the app) ----
# hvs-servo in the pose filter's start: 100000 rendered, tracked frames at rest before iteration 0.
d=$work/servo_filter_start
mkdir -p "$d"
echo "precious earlier result" >"$d/out.csv"
"$servo" --law Ki --depth pose --measurement image --rest-frames 100000 --output "$d/out.csv" 2>"$d/stderr" >/dev/null &
SETTLE=1 check "hvs-servo SIGTERM in the pose filter's start" TERM 143 "$d" $! "$d/stderr" "$d/out.csv"

# hvs-fig2 in its figure runs' rest frames (image rendering and tracking), two threads.
d=$work/fig2_render
mkdir -p "$d"
for f in D.csv Ki.csv summary.csv; do echo "precious earlier result" >"$d/$f"; done
"$fig2" --output-dir "$d" --laws D,Ki --measurement image --rest-frames 100000 --threads 2 --no-plot \
  2>"$d/stderr" >/dev/null &
SETTLE=1 check "hvs-fig2 SIGTERM in the rendered frames" TERM 143 "$d" $! "$d/stderr" "$d/D.csv" "$d/Ki.csv" \
  "$d/summary.csv"

if [[ -n $sweep ]]; then
  # hvs-sweep in its slowest run: image measurement, 100000 frames at rest.
  d=$work/sweep_run
  mkdir -p "$d"
  echo "precious earlier result" >"$d/out.csv"
  "$sweep" --laws Ki --poses 2 --measurement image --rest-frames 100000 --threads 2 --no-plot --quiet \
    --output "$d/out.csv" 2>"$d/stderr" >/dev/null &
  SETTLE=1 check "hvs-sweep SIGTERM in a run's rest frames" TERM 143 "$d" $! "$d/stderr" "$d/out.csv"

  # hvs-sweep merge of a large part (1000000 rows, 55 MB, made here): SIGTERM while it reads and checks the rows.
  d=$work/merge
  mkdir -p "$d"
  echo "precious earlier result" >"$d/merged.csv"
  awk 'BEGIN {
    n = 2000000
    print "# hvs-sweep 1; runs " n "; laws D; radii_mm 1; angles_deg 0.5; poses " n "; seeds 1; seed 1"
    print "# shard 1/2"
    print "run,shell,radius_mm,angle_deg,pose,seed,law,status,iterations,t_err_mm,r_err_deg,e_px,peak_v_mps,peak_w_dps,rank6_s,saturated_iterations"
    for (i = 0; i < n; i += 2) print i ",0,1,0.5," i ",0,D,converged,1500,0.5,0.05,0.08,0.01,0.5,60,0"
  }' >"$d/part-1.csv"
  "$sweep" merge "$d/part-1.csv" "$d/part-1.csv" --output "$d/merged.csv" --no-plot 2>"$d/stderr" >/dev/null &
  # 150 ticks (1.5 s of CPU): past the start-up, which takes 0.3 to 0.4 s of CPU on its own (the shared libraries;
  # `/usr/bin/time hvs-sweep --help`), and before the reading and checking of the rows end (about 7 s).
  SYNC=150 check "hvs-sweep merge SIGTERM while reading its parts" TERM 143 "$d" $! "$d/stderr" "$d/merged.csv"
  rm -f "$d/part-1.csv"
fi
