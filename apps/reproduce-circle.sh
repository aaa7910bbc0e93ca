#!/usr/bin/env bash
# The paper's second open question, in simulation: the centered circle (data/centered-circle.json), every law,
# 20 seeds per law and depth mode (true, desired), at the paper's SVD threshold 1e-4, at 1e-6, with the damping
# scaled to the circle's weak singular values (mu = 1e-5), and a noise study at 1e-6. Called by
# ./apps/reproduce-paper.sh after the three-point experiment (which builds build/); about 4.5 minutes on 2 cores.
#   ./apps/reproduce-circle.sh [--refresh-docs]   (also copies the figures into docs/circle/)
set -euo pipefail
cd "$(dirname "$0")/.."

fig2=./build/apps/hvs-fig2/hvs-fig2
scenario=data/centered-circle.json
mkdir -p results
table() { # title, folder
  echo "== $1 ($2/seeds-summary.csv: median [p10, p90] of 20 seeds)"
  /usr/bin/python3 apps/hvs-fig2/tables.py seeds "$2/seeds-summary.csv"
  echo
}
echo "== centered circle: threshold 1e-4 (the paper's), 1e-6, damping 1e-5 (results/circle*)" >&2
"$fig2" --scenario "$scenario" --output-dir results/circle --seeds 20 >/dev/null
table "centered circle, SVD threshold 1e-4" results/circle
"$fig2" --scenario "$scenario" --output-dir results/circle-threshold-1e-6 --threshold 1e-6 --seeds 20 >/dev/null
table "centered circle, SVD threshold 1e-6" results/circle-threshold-1e-6
"$fig2" --scenario "$scenario" --output-dir results/circle-damping-1e-5 --damping 1e-5 --seeds 20 >/dev/null
table "centered circle, damping mu = 1e-5 (DLS, LM, KDLS, KiDLS; the others as at 1e-4)" results/circle-damping-1e-5

echo "== centered circle, threshold 1e-6: noise study at sigma = 0, 0.05, 0.1, 0.25 px (results/circle-noise/)" >&2
dirs=(results/circle-threshold-1e-6)
mkdir -p results/circle-noise
for sigma in 0 0.05 0.25; do
  "$fig2" --scenario "$scenario" --threshold 1e-6 --output-dir "results/circle-noise/sigma-$sigma" \
    --noise-px "$sigma" --seeds 20 --no-plot >/dev/null
  dirs+=("results/circle-noise/sigma-$sigma")
done
/usr/bin/python3 apps/hvs-fig2/plot_noise.py results/circle-noise "${dirs[@]}"
echo "== centered circle, threshold 1e-6: final translation error (mm), median [p10, p90] (converged of 20)"
/usr/bin/python3 apps/hvs-fig2/tables.py noise results/circle-noise/noise-summary.csv

if [[ ${HVS_REFRESH_DOCS:-0} == 1 || ${1:-} == --refresh-docs ]]; then
mkdir -p docs/circle
cp results/circle/fig2.png docs/circle/fig2-threshold-1e-4.png
cp results/circle/fig2-damped.png docs/circle/fig2-damped-threshold-1e-4.png
cp results/circle-threshold-1e-6/fig2.png docs/circle/fig2-threshold-1e-6.png
cp results/circle-threshold-1e-6/fig2-extra.png docs/circle/fig2-extra-threshold-1e-6.png
cp results/circle-damping-1e-5/fig2-damped.png docs/circle/fig2-damped-1e-5.png
cp results/circle/initial.png docs/circle/initial.png
cp results/circle-noise/noise.png docs/circle/noise.png
fi
echo
echo "figures: results/circle*/ (copied to docs/circle/ with --refresh-docs)"
