#!/usr/bin/env bash
# Regenerates data/baseline-true-depth.csv, the reference of tests/test_simulation.cpp: every law, noise-free,
# true depths, 300 iterations of the paper's scenario, sampled at a few iterations.
#   ./data/make-baseline.sh [BUILD_DIR]      (default build-exp; needs apps/hvs-servo built there)
set -euo pipefail
cd "$(dirname "$0")/.."
servo=${1:-build-exp}/apps/hvs-servo/hvs-servo
out=data/baseline-true-depth.csv
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
{
  echo "# Baseline of tests/test_simulation.cpp, made by ./data/make-baseline.sh with"
  echo "#   hvs-servo --law L --depth true --noise-px 0 --iterations 300 --output L.csv   (paper's scenario)"
  echo "# sampled at iterations 0, 25, 50, 100, 200, 299 (away from the rank changes of C and Ki, iterations 10 and 4).
#   Compared with tolerances, not as text."
  echo "law,iter,t_err_mm,r_err_deg,e_norm,rank"
  for law in D C M G N K Ks Ki DLS LM KDLS KiDLS; do  # hvs::lawNames()
    "$servo" --law "$law" --depth true --noise-px 0 --iterations 300 --output "$tmp/$law.csv" >/dev/null
    awk -F, -v law="$law" 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
      $1 == 0 || $1 == 25 || $1 == 50 || $1 == 100 || $1 == 200 || $1 == 299 {
        print law "," $1 "," $col["t_err_mm"] "," $col["r_err_deg"] "," $col["e_norm"] "," $col["rank"] }' "$tmp/$law.csv"
  done
} > "$tmp/baseline.csv"
mv "$tmp/baseline.csv" "$out"
echo "wrote $out"
