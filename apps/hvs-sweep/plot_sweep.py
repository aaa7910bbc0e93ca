#!/usr/bin/python3
"""Plots a sweep of hvs-sweep.

    /usr/bin/python3 plot_sweep.py RUNS.csv SUMMARY.csv STEM

writes STEM-rate.png (convergence rate against the initial translation error, one panel per initial
rotation error, one line per law, 95 % Wilson intervals as bars; second row: the rate of runs whose image
error ended at the noise level) and STEM-errors.png (distributions of
the final translation and rotation errors per law, over all runs, with the tolerances of 'converged').
Files are written under a temporary name and renamed when complete.
"""
import csv
import math
import os
import signal
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# SIGINT (the app forwards its SIGINT or SIGTERM here): end quietly, the `finally` clauses removing the temporary file.
signal.signal(signal.SIGINT, lambda *_: sys.exit(130))

STYLE = {"D": ("tab:red", "o"), "C": ("tab:green", "s"), "M": ("tab:blue", "^"), "G": ("tab:gray", "v"),
         "N": ("tab:olive", "D"), "K": ("tab:orange", "P"), "Ks": ("tab:brown", "X"), "Ki": ("tab:purple", "*")}
EXTRA = ["tab:cyan", "tab:pink", "black", "gold"]


def read(path):
    with open(path, newline="") as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    return list(csv.DictReader(lines))


def metadata(path):
    with open(path) as f:
        first = f.readline().strip()
    meta = {}
    for part in first.lstrip("# ").split("; "):
        k, _, v = part.partition(" ")
        meta[k] = v
    return meta


def style(law, laws):
    if law in STYLE:
        return STYLE[law]
    return EXTRA[laws.index(law) % len(EXTRA)], "h"


def save(fig, path):
    root, ext = os.path.splitext(path)
    tmp = "%s.tmp-%d%s" % (root, os.getpid(), ext)
    try:
        fig.savefig(tmp, dpi=110)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    plt.close(fig)


def rate_plot(summary, meta, stem):
    laws = list(dict.fromkeys(r["law"] for r in summary))
    angles = sorted({float(r["angle_deg"]) for r in summary})
    radii = sorted({float(r["radius_mm"]) for r in summary})
    rows_spec = [("convergence_rate", "rate_lo95", "rate_hi95",
                  "converged: within %s mm, %s deg" % (meta.get("t_tol_mm", "?"), meta.get("r_tol_deg", "?"))),
                 ("image_rate", "image_lo95", "image_hi95", "image error at noise level\n(converged or wrong-pose)")]
    fig, axes = plt.subplots(2, len(angles), figsize=(3.6 * len(angles) + 1.4, 7.2), squeeze=False, sharey=True,
                             sharex=True)
    offsets = {law: (i - (len(laws) - 1) / 2) * 0.028 for i, law in enumerate(laws)}
    for i, (key, lo_key, hi_key, ylabel) in enumerate(rows_spec):
        for j, a in enumerate(angles):
            ax = axes[i][j]
            for law in laws:
                rows = sorted((r for r in summary if r["law"] == law and float(r["angle_deg"]) == a),
                              key=lambda r: float(r["radius_mm"]))
                if not rows:
                    continue
                x = [float(r["radius_mm"]) * 10 ** offsets[law] for r in rows]  # small shift: bars apart
                y = [float(r[key]) for r in rows]
                lo = [y[k] - float(r[lo_key]) for k, r in enumerate(rows)]
                hi = [float(r[hi_key]) - y[k] for k, r in enumerate(rows)]
                c, m = style(law, laws)
                ax.plot(x, y, color=c, marker=m, ms=6, lw=1.6, label=law if i == 0 and j == 0 else None, zorder=3)
                ax.errorbar(x, y, yerr=[lo, hi], fmt="none", ecolor=c, alpha=0.45, elinewidth=1.0, capsize=2,
                            zorder=2)
            ax.set_xscale("log" if min(radii) > 0 else "symlog")
            ax.set_xticks(radii)
            ax.set_xticklabels(["%g" % r for r in radii])
            ax.minorticks_off()
            ax.set_ylim(-0.03, 1.03)
            ax.grid(True, alpha=0.3)
            ax.tick_params(labelleft=True)
            if i == 0:
                ax.set_title("initial rotation %g deg" % a)
            else:
                ax.set_xlabel("initial translation error (mm)")
            if j == 0:
                ax.set_ylabel(ylabel)
    fig.legend(loc="lower center", ncol=len(laws), title=None, fontsize=10, frameon=False)
    runs = sum(int(r["runs"]) for r in summary)
    fig.suptitle("Rate per law and shell (bars: 95 %% Wilson intervals): %d runs, %s poses per shell x %s seeds, "
                 "depth %s, noise %s px, at most %s iterations" %
                 (runs, meta.get("poses", "?"), meta.get("seeds", "?"), meta.get("depth", "?"),
                  meta.get("noise_px", "?"), meta.get("iterations", "?")), fontsize=11)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    save(fig, stem + "-rate.png")


def error_plot(runs, meta, stem):
    laws = list(dict.fromkeys(r["law"] for r in runs))
    fig, axes = plt.subplots(2, 1, figsize=(max(7.0, 0.9 * len(laws) + 2.5), 7.6), sharex=True)
    floor = {"t_err_mm": 1e-3, "r_err_deg": 1e-4}
    units = {"t_tol_mm": "mm", "r_tol_deg": "deg"}
    for ax, key, label, tol in ((axes[0], "t_err_mm", "final translation error (mm)", "t_tol_mm"),
                                (axes[1], "r_err_deg", "final rotation error (deg)", "r_tol_deg")):
        # Densities of log10 of the errors (a violin of the values themselves would be distorted on a log axis).
        data = [[math.log10(max(float(r[key]), floor[key])) for r in runs if r["law"] == law] for law in laws]
        parts = ax.violinplot(data, showextrema=False, widths=0.8)
        for body, law in zip(parts["bodies"], laws):
            body.set_facecolor(style(law, laws)[0])
            body.set_alpha(0.35)
        ax.boxplot(data, widths=0.25, showfliers=False, medianprops={"color": "black"})
        lo, hi = ax.get_ylim()
        ticks = list(range(math.floor(lo), math.ceil(hi) + 1))
        ax.set_yticks(ticks)
        ax.set_yticklabels(["%g" % 10.0 ** k for k in ticks])
        ax.set_xticks(range(1, len(laws) + 1))
        ax.set_xticklabels(laws)
        try:
            t = float(meta.get(tol, "nan"))
            ax.axhline(math.log10(t), color="tab:red", ls="--", lw=1, label="tolerance %g %s" % (t, units[tol]))
            ax.legend(loc="upper left", fontsize=9)
        except ValueError:
            pass
        ax.set_ylabel(label + ", log scale")
        ax.grid(True, axis="y", alpha=0.3)
    status = {}
    for r in runs:
        status[r["status"]] = status.get(r["status"], 0) + 1
    fig.suptitle("Final errors per law, all %d runs (box: quartiles, whiskers: 1.5 IQR; violin: density)\n"
                 "depth %s, noise %s px; statuses: %s" %
                 (len(runs), meta.get("depth", "?"), meta.get("noise_px", "?"),
                  ", ".join("%s %d" % kv for kv in sorted(status.items()))), fontsize=10)
    fig.tight_layout()
    save(fig, stem + "-errors.png")


def main():
    if len(sys.argv) != 4:
        sys.exit("usage: plot_sweep.py RUNS.csv SUMMARY.csv STEM")
    runs_path, summary_path, stem = sys.argv[1:]
    meta = metadata(runs_path)
    runs, summary = read(runs_path), read(summary_path)
    if not runs or not summary:
        sys.exit("plot_sweep.py: no rows in %s or %s" % (runs_path, summary_path))
    rate_plot(summary, meta, stem)
    error_plot(runs, meta, stem)


if __name__ == "__main__":
    main()
