#!/usr/bin/python3
"""Noise study of the paper's experiment: joins the seeds-summary.csv of several hvs-fig2 --seeds runs
(one folder per noise level) into noise-summary.csv and plots final pose errors against the noise.

usage: plot_noise.py OUT_DIR RUN_DIR [RUN_DIR ...]
Run with Debian's /usr/bin/python3 (python3-matplotlib)."""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LAWS = ["D", "C", "M", "K", "Ki"]


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    out_dir, run_dirs = argv[1], argv[2:]
    rows = []
    for d in run_dirs:
        path = os.path.join(d, "seeds-summary.csv")
        with open(path, newline="") as f:
            rows.extend(csv.DictReader(f))
    if not rows:
        sys.stderr.write("plot_noise.py: no rows in the seeds summaries\n")
        return 1
    keys = ["law", "depth", "sigma_px", "runs", "t_err_mm_median", "t_err_mm_p10", "t_err_mm_p90",
            "r_err_deg_median", "peak_w_dps_median", "rank6_fraction_median", "converged", "wrong-pose",
            "local-minimum", "diverged", "max-iterations"]
    tmp = os.path.join(out_dir, ".noise-summary.csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(keys)
        for r in sorted(rows, key=lambda r: (r["law"], r["depth"], float(r["sigma_px"]))):
            w.writerow([r[k] for k in keys])
    os.replace(tmp, os.path.join(out_dir, "noise-summary.csv"))

    # The pose-filter column where there is one (points), else the desired-depth one (a circle target).
    depths = [d for d in ("true", "pose", "desired") if any(r["depth"] == d for r in rows)][:2]
    fig, axes = plt.subplots(2, len(depths), figsize=(11, 7), sharex=True)
    colors = dict(zip(LAWS, ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"]))
    for col, depth in enumerate(depths):
        for law in LAWS:
            sel = sorted((r for r in rows if r["law"] == law and r["depth"] == depth),
                         key=lambda r: float(r["sigma_px"]))
            if not sel:
                continue
            s = [float(r["sigma_px"]) for r in sel]
            med = [float(r["t_err_mm_median"]) for r in sel]
            lo = [float(r["t_err_mm_p10"]) for r in sel]
            hi = [float(r["t_err_mm_p90"]) for r in sel]
            ax = axes[0][col]
            ax.plot(s, med, "o-", color=colors[law], label=law)
            ax.fill_between(s, lo, hi, color=colors[law], alpha=0.12)
            axes[1][col].plot(s, [float(r["peak_w_dps_median"]) for r in sel], "o-", color=colors[law], label=law)
        axes[0][col].set_title(f"depth: {depth}")
        axes[0][col].set_ylabel("final translation error (mm)\nmedian, band p10-p90")
        axes[1][col].set_ylabel("peak rotational velocity (deg/s), median")
        axes[1][col].set_xlabel("image noise sigma (px)")
        for ax in (axes[0][col], axes[1][col]):
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
    runs = rows[0]["runs"]
    with open(os.path.join(run_dirs[0], "scenario.json")) as f:
        sc = json.load(f)
    what = ("Centered circle (rank-3 goal)" if "circle" in sc["target"] else "Paper's scenario (singular goal)")
    fig.suptitle(f"{what}, start p_i, SVD threshold {sc['servo']['svd_threshold']:g}, {runs} seeds per point, "
                 f"{sc['servo']['iterations']} iterations")
    fig.tight_layout()
    tmp = os.path.join(out_dir, ".noise.tmp.png")
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, os.path.join(out_dir, "noise.png"))
    print(f"wrote {os.path.join(out_dir, 'noise-summary.csv')} and {os.path.join(out_dir, 'noise.png')}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
