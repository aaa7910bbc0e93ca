#!/usr/bin/env bash
# ctest driver: progress of hvs-sweep and hvs-fig2 on stderr. On a terminal (run under script(1)): a line redrawn
# with carriage returns, "done/total runs, R runs/s, M:SS left"; redirected: plain lines ending with
# "<app>: N / N runs, R runs/s, 0:00 left"; --quiet: nothing on stderr. The output files are the same byte for
# byte in the three cases.
# Usage: test_progress.sh <hvs-sweep> <hvs-fig2> <work folder>
set -uo pipefail
sweep=$1 fig2=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v script >/dev/null || fail "script(1) not found (util-linux)"

# 2>file inside script(1) is not a terminal: take the pseudo-terminal's own stream instead.
tty_run() { # tty_run <err file> <command...>: stderr and stdout on the terminal, stdout dropped by the app's caller
  script -qec "$2" /dev/null >"$1" </dev/null
}

# hvs-sweep
small="--laws D,Ki --radii-mm 1,5 --angles-deg 0.5 --poses 4 --seeds 2 --max-iterations 260 --seed 5 --no-plot --threads 2"
mkdir -p sweep-tty
tty_run sweep-tty.term "$sweep $small --output sweep-tty/s.csv" || fail "hvs-sweep (tty) failed: $(cat sweep-tty.term)"
$sweep $small --output sweep-plain.csv >/dev/null 2>sweep-plain.err || fail "hvs-sweep failed: $(cat sweep-plain.err)"
$sweep $small --quiet --output sweep-quiet.csv >/dev/null 2>sweep-quiet.err || fail "hvs-sweep --quiet failed"
grep -q $'\r''hvs-sweep \[#*\.*\] [0-9]*/32 runs, [0-9.]* runs/s, [0-9:?]* left' sweep-tty.term ||
  fail "hvs-sweep on a terminal: no redrawn progress line: $(cat -A sweep-tty.term | head -c 600)"
grep -q $'\r''hvs-sweep \[#\{30\}\] 32/32 runs, [0-9.]* runs/s, 0:00 left' sweep-tty.term ||
  fail "hvs-sweep on a terminal: no final progress line: $(cat -A sweep-tty.term | head -c 600)"
[[ $(tail -n 1 sweep-plain.err) =~ ^hvs-sweep:\ 32\ /\ 32\ runs,\ [0-9.]+\ runs/s,\ 0:00\ left$ ]] ||
  fail "hvs-sweep redirected: last line of stderr: $(tail -n 1 sweep-plain.err)"
grep -q $'\r' sweep-plain.err && fail "hvs-sweep redirected: carriage returns on stderr"
[[ ! -s sweep-quiet.err ]] || fail "hvs-sweep --quiet wrote to stderr: $(cat sweep-quiet.err)"
cmp sweep-tty/s.csv sweep-plain.csv && cmp sweep-plain.csv sweep-quiet.csv || fail "hvs-sweep: the CSVs differ"
echo "ok: hvs-sweep progress: terminal, redirected, quiet; the same CSV"

# hvs-fig2: the figure runs (12 laws) and one seed (36 runs), short runs
f="--iterations 40 --seeds 1 --no-plot --threads 2"
tty_run fig2-tty.term "$fig2 $f --output-dir fig2-tty" || fail "hvs-fig2 (tty) failed: $(cat fig2-tty.term)"
$fig2 $f --output-dir fig2-plain >/dev/null 2>fig2-plain.err || fail "hvs-fig2 failed: $(cat fig2-plain.err)"
$fig2 $f --quiet --output-dir fig2-quiet >/dev/null 2>fig2-quiet.err || fail "hvs-fig2 --quiet failed"
for what in figure:12 seeds:36; do
  n=${what#*:} w=${what%:*}
  grep -q $'\r'"hvs-fig2: $w \[#\{30\}\] $n/$n runs, [0-9.]* runs/s, 0:00 left" fig2-tty.term ||
    fail "hvs-fig2 on a terminal: no final $w progress line: $(cat -A fig2-tty.term | grep -a 'runs/s' | head -c 600)"
  grep -qE "^hvs-fig2: $w: $n / $n runs, [0-9.]+ runs/s, 0:00 left$" fig2-plain.err ||
    fail "hvs-fig2 redirected: no final $w line: $(cat fig2-plain.err)"
done
[[ ! -s fig2-quiet.err ]] || fail "hvs-fig2 --quiet wrote to stderr: $(cat fig2-quiet.err)"
for f in fig2-plain/*.csv fig2-plain/scenario.json; do
  b=${f#fig2-plain/}
  cmp "$f" "fig2-tty/$b" && cmp "$f" "fig2-quiet/$b" || fail "hvs-fig2: $b differs"
done
echo "ok: hvs-fig2 progress: terminal, redirected, quiet; the same $(ls fig2-plain/*.csv | wc -l) CSVs"
