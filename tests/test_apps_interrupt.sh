#!/usr/bin/env bash
# ctest driver: an app interrupted by SIGINT or SIGTERM in the middle of a long run exits with 128 + signal,
# says so on the last line of stderr, leaves a pre-existing output file untouched and no temporary file behind.
# Usage: test_apps_interrupt.sh <hvs-servo> <hvs-fig2> <work folder>
set -uo pipefail
servo=$1 fig2=$2 work=$3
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

check() { # <name> <signal> <expected status> <folder> <pid> <stderr file> <kept file>...
  local name=$1 sig=$2 want=$3 dir=$4 pid=$5 err=$6
  shift 6
  wait_for_temp "$dir" "$pid" || { kill -KILL "$pid" 2>/dev/null; fail "$name: no temporary file appeared"; }
  kill "-$sig" "$pid"
  wait "$pid"
  local rc=$?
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
  echo "ok: $name: exit $rc, '$last'"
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
