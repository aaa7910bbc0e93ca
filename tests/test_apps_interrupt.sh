#!/usr/bin/env bash
# ctest driver: an app interrupted by SIGINT or SIGTERM in the middle of a long run exits with 128 + signal,
# says so on the last line of stderr, leaves a pre-existing output file untouched and no temporary file behind.
# Then SIGTERM in the middle of each app's costliest step, where no iteration checks the signal: the watchdog must
# end the app (500 ms after the signal), with the same line, status and files.
#
# Every case waits on the program's state, never on time (docs/verification.md, "Tests that wait"):
# - a run: until its temporary output file exists. The apps create it before the first iteration, and each run is
#   far longer than any test (10^7 iterations, or 10^5 rendered frames at rest): only the signal can end it;
# - a costliest step: the same file; from its creation to the first iteration's row (after the 10^5 frames at rest)
#   no code checks the signal, so only the watchdog can end the app, however early or late the signal comes;
# - the merge: its part is a FIFO that this script holds open and never closes, and the signal is sent once the
#   app has the FIFO open (/proc/PID/fd): it is blocked reading a part that cannot end, on any machine.
# The time from the signal to the exit is printed, and bounded by $STOP_BOUND_MS (default 10000: twenty times the
# watchdog's 500 ms, for a loaded machine; a run left alone lasts minutes to hours, so the bound still tells
# "stopped" from "ran on").
# Usage: test_apps_interrupt.sh <hvs-servo> <hvs-fig2> <work folder> [<hvs-sweep>]
set -uo pipefail
servo=$1 fig2=$2 work=$3 sweep=${4:-}
bound_ms=${STOP_BOUND_MS:-10000}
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

# Waits (at most 120 s, a guard against a hang) until process $2 has the file $1 open: it is reading it.
wait_for_open() {
  local target
  target=$(realpath "$1")
  for _ in $(seq 1200); do
    for fd in /proc/"$2"/fd/*; do
      [[ $(readlink "$fd" 2>/dev/null) == "$target" ]] && return 0
    done
    kill -0 "$2" 2>/dev/null || return 1
    sleep 0.1
  done
  return 1
}

now_ms() { echo $(($(date +%s%N) / 1000000)); }

check() { # <name> <signal> <expected status> <folder> <pid> <stderr file> <kept file>...
  local name=$1 sig=$2 want=$3 dir=$4 pid=$5 err=$6
  shift 6
  pids+=("$pid")
  if [[ -z ${OPENED:-} ]]; then
    wait_for_temp "$dir" "$pid" || fail "$name: no temporary file appeared; stderr: $(cat "$err")"
  else
    wait_for_open "$OPENED" "$pid" || fail "$name: never opened $OPENED; stderr: $(cat "$err")"
  fi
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
check "hvs-servo SIGTERM in the pose filter's start" TERM 143 "$d" $! "$d/stderr" "$d/out.csv"

# hvs-fig2 in its figure runs' rest frames (image rendering and tracking), two threads.
d=$work/fig2_render
mkdir -p "$d"
for f in D.csv Ki.csv summary.csv; do echo "precious earlier result" >"$d/$f"; done
"$fig2" --output-dir "$d" --laws D,Ki --measurement image --rest-frames 100000 --threads 2 --no-plot \
  2>"$d/stderr" >/dev/null &
check "hvs-fig2 SIGTERM in the rendered frames" TERM 143 "$d" $! "$d/stderr" "$d/D.csv" "$d/Ki.csv" \
  "$d/summary.csv"

if [[ -n $sweep ]]; then
  # hvs-sweep in its slowest run: image measurement, 100000 frames at rest.
  d=$work/sweep_run
  mkdir -p "$d"
  echo "precious earlier result" >"$d/out.csv"
  "$sweep" --laws Ki --poses 2 --measurement image --rest-frames 100000 --threads 2 --no-plot --quiet \
    --output "$d/out.csv" 2>"$d/stderr" >/dev/null &
  check "hvs-sweep SIGTERM in a run's rest frames" TERM 143 "$d" $! "$d/stderr" "$d/out.csv"

  # hvs-sweep merge reading its part: a FIFO held open here (read and write ends, so that opening it never blocks
  # this script; the app is started without that descriptor), given a header and a few rows and never closed: the
  # app reads it until SIGTERM.
  d=$work/merge
  mkdir -p "$d"
  echo "precious earlier result" >"$d/merged.csv"
  mkfifo "$d/part-1.csv"
  exec 3<>"$d/part-1.csv"
  {
    echo "# hvs-sweep 1; runs 4; laws D; radii_mm 1; angles_deg 0.5; poses 4; seeds 1; seed 1"
    echo "# shard 1/2"
    echo "run,shell,radius_mm,angle_deg,pose,seed,law,status,iterations,t_err_mm,r_err_deg,e_px,peak_v_mps,peak_w_dps,rank6_s,saturated_iterations"
    echo "0,0,1,0.5,0,0,D,converged,1500,0.5,0.05,0.08,0.01,0.5,60,0"
  } >&3
  "$sweep" merge "$d/part-1.csv" --output "$d/merged.csv" --no-plot 2>"$d/stderr" >/dev/null 3>&- &
  OPENED=$d/part-1.csv check "hvs-sweep merge SIGTERM while reading its parts" TERM 143 "$d" $! "$d/stderr" \
    "$d/merged.csv"
  exec 3>&-
  rm -f "$d/part-1.csv"
fi
