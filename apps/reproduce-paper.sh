#!/usr/bin/env bash
# Reproduces the paper's Fig. 2 in simulation: installs the Debian dependencies, builds (Release, in build/),
# runs hvs-fig2 on data/paper-fig2.json with 20 seeds per law and depth mode into results/fig2/, and prints
# the summary tables, the noise study (results/noise/), then the centered circle (./apps/reproduce-circle.sh,
# results/circle*/), then the paper's measurement chain (rendered frames tracked by vpDot2, results/fig2-image/),
# then Reach beside C and Ki in the Fig. 2 layout (issue 13, results/fig2-reach/; docs/reach-figure.md).
# About 6 minutes on 2 cores once built (367 s measured on 2026-12-17, idle machine; README). It writes only under
# results/; --refresh-docs also copies the figures into docs/ (the tracked figures the README and docs/ pages show).
#   ./apps/reproduce-paper.sh [--refresh-docs] [extra hvs-fig2 options, e.g. --noise-px 0.5]
set -euo pipefail
cd "$(dirname "$0")/.."
refresh_docs=0
if [[ ${1:-} == --refresh-docs ]]; then
  refresh_docs=1
  shift
fi
export HVS_REFRESH_DOCS=$refresh_docs

./cmake/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target hvs-fig2 hvs-servo
mkdir -p results
./build/apps/hvs-fig2/hvs-fig2 --scenario data/paper-fig2.json --output-dir results/fig2 --seeds 20 "$@" >/dev/null

echo "== results/fig2/summary.csv (one run per law, the scenario's depth mode and seed)"
column -s, -t < results/fig2/summary.csv | cut -c1-200
echo
echo "== results/fig2/seeds-summary.csv (20 seeds per law and depth mode: median [p10, p90])"
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i;
                   printf "%-4s %-8s %-24s %-24s %-22s %-10s %s\n", "law", "depth", "t_err mm", "r_err deg",
                          "e px", "rank6", "conv/locmin/wrong/div/max"; next }
  { printf "%-4s %-8s %-24s %-24s %-22s %-10s %s/%s/%s/%s/%s\n", $c["law"], $c["depth"],
      sprintf("%.3g [%.3g, %.3g]", $c["t_err_mm_median"], $c["t_err_mm_p10"], $c["t_err_mm_p90"]),
      sprintf("%.3g [%.3g, %.3g]", $c["r_err_deg_median"], $c["r_err_deg_p10"], $c["r_err_deg_p90"]),
      sprintf("%.3g [%.3g, %.3g]", $c["e_px_median"], $c["e_px_p10"], $c["e_px_p90"]),
      sprintf("%.2f", $c["rank6_fraction_median"]),
      $c["converged"], $c["local-minimum"], $c["wrong-pose"], $c["diverged"], $c["max-iterations"] }' \
  results/fig2/seeds-summary.csv
# The paper gives no noise level: the same 20 seeds at other levels (0.1 px is the default above).
echo "== noise study: 20 seeds per law and depth mode at sigma = 0, 0.05, 0.25, 0.5 px (results/noise/)" >&2
noise_dirs=(results/fig2)
mkdir -p results/noise
for sigma in 0 0.05 0.25 0.5; do
  ./build/apps/hvs-fig2/hvs-fig2 --scenario data/paper-fig2.json --output-dir "results/noise/sigma-$sigma" \
    --noise-px "$sigma" --seeds 20 --no-plot >/dev/null
  noise_dirs+=("results/noise/sigma-$sigma")
done
/usr/bin/python3 apps/hvs-fig2/plot_noise.py results/noise "${noise_dirs[@]}"
echo "== final translation error (mm), median [p10, p90] (converged runs of 20), against the noise"
/usr/bin/python3 apps/hvs-fig2/tables.py noise results/noise/noise-summary.csv

# The README shows the figures from docs/: refreshed only on request, so that a run leaves the clone unchanged.
if [[ $refresh_docs == 1 ]]; then
  mkdir -p docs
  cp results/fig2/fig2.png results/fig2/fig2-extra.png results/fig2/fig2-damped.png results/fig2/initial.png \
     results/fig2/desired.png results/noise/noise.png docs/
fi
echo
echo "figures: results/fig2/fig2.png, fig2-extra.png, fig2-damped.png; per-law CSVs and seeds.csv in results/fig2/"
echo
# The paper's second open question: the centered circle.
./apps/reproduce-circle.sh

# The paper's own measurement chain: the same 20 seeds with rendered frames tracked by vpDot2 (4 min 47 s wall on 2
# threads of a shared machine since issue 22; docs/image-measurement.md).
echo "== measurement image: 20 seeds per law and depth mode, frames rendered and tracked by vpDot2 (results/fig2-image/)"
./build/apps/hvs-fig2/hvs-fig2 --scenario data/paper-fig2.json --measurement image --output-dir results/fig2-image \
  --seeds 20 "$@" >/dev/null
/usr/bin/python3 apps/hvs-fig2/tables.py seeds results/fig2-image/seeds-summary.csv
if [[ $refresh_docs == 1 ]]; then
  mkdir -p docs/image
  cp results/fig2-image/fig2.png results/fig2-image/fig2-damped.png results/fig2-image/initial.png \
     results/fig2-image/desired.png docs/image/
fi

# Beyond the paper (issue 13): the Reach controller beside C and Ki, pose depth, 0.1 px, 0.5 % odometry error.
# Its options are fixed (the extra options above are not passed on): it is the figure of docs/reach-figure.md.
echo "== Reach beside C and Ki (results/fig2-reach/)"
./build/apps/hvs-fig2/hvs-fig2 --scenario data/paper-fig2.json --laws C,Ki,Reach --depth pose --noise-px 0.1 \
  --odometry-error 0.005 --output-dir results/fig2-reach >/dev/null
column -s, -t < results/fig2-reach/summary.csv | cut -c1-200
if [[ $refresh_docs == 1 ]]; then
  mkdir -p docs/reach
  cp results/fig2-reach/fig2.png docs/reach/fig2-reach.png
fi
