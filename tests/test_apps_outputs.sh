#!/usr/bin/env bash
# ctest driver (issue 30): the apps' outputs that are not plain files. A symbolic link (a chain, a dangling one) stays
# a link and its final target gets the output; a FIFO stays a FIFO and its reader gets the output; /dev/stdout is
# written where the shell put it; a device node stays a device (made here with mknod when running as root, else the
# machine's /dev/null, which a non-root user cannot replace); a full device (/dev/full) is a write error: exit 1, one
# line naming the path and the reason. Every output is compared byte for byte with the same run written to a plain
# file. Nothing is left in the work folder but what the test made.
# Usage: test_apps_outputs.sh <hvs-servo> <hvs-fig2> <work folder> [<hvs-sweep>]
set -uo pipefail
servo=$1 fig2=$2 work=$3 sweep=${4:-}
pids=()
cleanup() { for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done; }
trap cleanup EXIT
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
ok() { echo "ok: $*"; }
same() { cmp -s "$1" "$2" || fail "$3: $1 differs from $2"; }
no_temp() { # <folder>: no temporary file left
  local left
  left=$(find "$1" -name '.*.tmp-*')
  [[ -z $left ]] || fail "temporary files left behind: $left"
}
# A device node in $work: a copy of /dev/<name> (major 1, minor $2) when root, else the machine's own.
device() {
  if [[ $(id -u) == 0 ]]; then
    mknod "$work/$1" c 1 "$2" && chmod 666 "$work/$1" && echo "$work/$1"
  else
    echo "/dev/$1"
  fi
}

args=(--law Ki --depth true --iterations 40)

# ---- hvs-servo ----
d=$work/servo && mkdir -p "$d/real"
"$servo" "${args[@]}" --output "$d/reference.csv" >/dev/null || fail "hvs-servo reference run"

ln -s real/data.csv "$d/link.csv" && echo "earlier" >"$d/real/data.csv"
ln -s link.csv "$d/chain.csv"
"$servo" "${args[@]}" --output "$d/chain.csv" >/dev/null || fail "hvs-servo --output a chain of links"
[[ -L $d/chain.csv && -L $d/link.csv ]] || fail "hvs-servo: a link was replaced"
same "$d/real/data.csv" "$d/reference.csv" "hvs-servo through a chain of links"
ln -s real/new.csv "$d/dangling.csv"
"$servo" "${args[@]}" --output "$d/dangling.csv" >/dev/null || fail "hvs-servo --output a dangling link"
[[ -L $d/dangling.csv ]] || fail "hvs-servo: the dangling link was replaced"
same "$d/real/new.csv" "$d/reference.csv" "hvs-servo through a dangling link"
ok "hvs-servo: links stay links, their targets get the CSV"

mkfifo "$d/out.fifo"
cat "$d/out.fifo" >"$d/from-fifo.csv" &
reader=$!
pids+=("$reader")
"$servo" "${args[@]}" --output "$d/out.fifo" >/dev/null || fail "hvs-servo --output a FIFO"
wait "$reader"
[[ -p $d/out.fifo ]] || fail "hvs-servo: the FIFO was replaced"
same "$d/from-fifo.csv" "$d/reference.csv" "hvs-servo into a FIFO"
ok "hvs-servo: a FIFO stays a FIFO, its reader gets the CSV"

"$servo" "${args[@]}" --output /dev/stdout >"$d/stdout.txt" || fail "hvs-servo --output /dev/stdout"
head -n "$(wc -l <"$d/reference.csv")" "$d/stdout.txt" >"$d/stdout.csv"
same "$d/stdout.csv" "$d/reference.csv" "hvs-servo --output /dev/stdout"
grep -q "^wrote /dev/stdout$" "$d/stdout.txt" || fail "hvs-servo --output /dev/stdout: no summary after the CSV"
[[ -c /dev/stdout || -L /dev/stdout ]] || fail "/dev/stdout was replaced"
ok "hvs-servo: --output /dev/stdout writes the CSV where the shell put it"

null=$(device null 3) || fail "mknod null"
"$servo" "${args[@]}" --output "$null" >/dev/null || fail "hvs-servo --output $null"
[[ -c $null ]] || fail "hvs-servo: $null is no longer a device"
ok "hvs-servo: $null stays a device"

full=$(device full 7) || fail "mknod full"
echo "precious earlier result" >"$d/kept.csv"
"$servo" "${args[@]}" --output "$full" >/dev/null 2>"$d/full.err"
rc=$?
((rc == 1)) || fail "hvs-servo --output $full: exit $rc, expected 1"
[[ $(wc -l <"$d/full.err") == 1 ]] || fail "hvs-servo --output $full: expected one line, got: $(cat "$d/full.err")"
grep -q "^hvs-servo: $full: write failed (No space left on device)$" "$d/full.err" ||
  fail "hvs-servo --output $full: $(cat "$d/full.err")"
[[ -c $full ]] || fail "hvs-servo: $full is no longer a device"
ok "hvs-servo: $full: exit 1, '$(cat "$d/full.err")'"
no_temp "$work"

# ---- hvs-fig2: files of its folder that are links or FIFOs ----
d=$work/fig2 && mkdir -p "$d/reference" "$d/out" "$d/elsewhere"
fig2_args=(--laws C,Ki --iterations 40 --no-plot --quiet)
"$fig2" "${fig2_args[@]}" --output-dir "$d/reference" >/dev/null || fail "hvs-fig2 reference run"
ln -s ../elsewhere/summary.csv "$d/out/summary.csv"
ln -s ../elsewhere/initial.png "$d/out/initial.png"
mkfifo "$d/out/Ki.csv"
cat "$d/out/Ki.csv" >"$d/from-fifo.csv" &
reader=$!
pids+=("$reader")
"$fig2" "${fig2_args[@]}" --output-dir "$d/out" >/dev/null || fail "hvs-fig2 with links and a FIFO in its folder"
wait "$reader"
[[ -L $d/out/summary.csv && -L $d/out/initial.png && -p $d/out/Ki.csv ]] || fail "hvs-fig2 replaced a link or a FIFO"
same "$d/elsewhere/summary.csv" "$d/reference/summary.csv" "hvs-fig2 summary.csv through a link"
same "$d/elsewhere/initial.png" "$d/reference/initial.png" "hvs-fig2 initial.png through a link"
same "$d/from-fifo.csv" "$d/reference/Ki.csv" "hvs-fig2 Ki.csv into a FIFO"
same "$d/out/C.csv" "$d/reference/C.csv" "hvs-fig2 C.csv"
ok "hvs-fig2: links and a FIFO in its folder kept, their targets and reader get the files"
no_temp "$work"

# ---- hvs-sweep: a device, a FIFO and a link as the output, of a run and of a merge ----
if [[ -n $sweep ]]; then
  d=$work/sweep && mkdir -p "$d/real"
  small=(--laws Ki --radii-mm 1 --angles-deg 0.5 --poses 2 --seeds 1 --max-iterations 60 --seed 5 --no-plot --quiet)
  "$sweep" "${small[@]}" --output "$d/reference.csv" >/dev/null || fail "hvs-sweep reference run"
  ln -s real/sweep.csv "$d/link.csv"
  "$sweep" "${small[@]}" --output "$d/link.csv" >/dev/null || fail "hvs-sweep --output a link"
  [[ -L $d/link.csv ]] || fail "hvs-sweep: the link was replaced"
  same "$d/real/sweep.csv" "$d/reference.csv" "hvs-sweep through a link"
  same "$d/link-summary.csv" "$d/reference-summary.csv" "hvs-sweep's summary beside the link"
  "$sweep" "${small[@]}" --output "$null" >"$d/null.out" || fail "hvs-sweep --output $null"
  [[ -c $null ]] || fail "hvs-sweep: $null is no longer a device"
  grep -q "not a file: no summary, no plots" "$d/null.out" || fail "hvs-sweep --output $null: $(cat "$d/null.out")"
  [[ ! -e $null-summary.csv ]] || fail "hvs-sweep wrote $null-summary.csv"
  for i in 1 2; do
    "$sweep" "${small[@]}" --shard "$i/2" --output "$d/part$i.csv" >/dev/null || fail "hvs-sweep --shard $i/2"
  done
  mkfifo "$d/merged.fifo"
  cat "$d/merged.fifo" >"$d/from-fifo.csv" &
  reader=$!
  pids+=("$reader")
  "$sweep" merge "$d/part1.csv" "$d/part2.csv" --output "$d/merged.fifo" --no-plot >/dev/null ||
    fail "hvs-sweep merge --output a FIFO"
  wait "$reader"
  [[ -p $d/merged.fifo ]] || fail "hvs-sweep merge: the FIFO was replaced"
  same "$d/from-fifo.csv" "$d/reference.csv" "hvs-sweep merge into a FIFO"
  [[ ! -e $d/merged.fifo-summary.csv && ! -e $d/merged-summary.csv ]] || fail "hvs-sweep merge: a summary beside a FIFO"
  "$sweep" merge "$d/part1.csv" "$d/part2.csv" --output "$full" --no-plot >/dev/null 2>"$d/full.err"
  rc=$?
  ((rc == 1)) || fail "hvs-sweep merge --output $full: exit $rc, expected 1"
  grep -q "^hvs-sweep: merge: $full: write failed (No space left on device)$" "$d/full.err" ||
    fail "hvs-sweep merge --output $full: $(cat "$d/full.err")"
  ok "hvs-sweep: a link, $null, a FIFO and $full as its output"
  no_temp "$work"
fi
rm -rf "$work"
echo "ok: every output that is not a plain file"
