#!/usr/bin/python3
"""The outcomes of a campaign against the drawn values that explain them best.

plot_campaign.py RUNS_CSV PNG

Each drawn numeric column is scored by how well it separates the runs reached from the others: |AUC - 0.5|, the
Mann-Whitney AUC of the column's values in the runs not reached against those reached (0.5: no separation). The
figure plots every run at its two best columns (left) and its best and third best (right), coloured by outcome.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

OUTCOME_COLUMNS = {"run", "outcome", "stage", "status", "iterations", "t_err_mm", "r_err_deg", "time_to_goal_s",
                   "bound_t_mm", "bound_r_deg"}
COLOURS = {"reached": "tab:green", "false-reached": "red", "arrived": "tab:blue", "unconfirmed": "tab:orange",
           "dwell-limit": "tab:purple", "lost": "black", "diverged": "tab:brown", "not-finished": "tab:gray",
           "error": "magenta"}


def auc(bad, good):
    """P(a value of `bad` > a value of `good`), ties counted half (Mann-Whitney)."""
    if not bad or not good:
        return 0.5
    ranked = sorted([(v, 0) for v in good] + [(v, 1) for v in bad])
    ranks, i = {}, 0
    while i < len(ranked):
        j = i
        while j < len(ranked) and ranked[j][0] == ranked[i][0]:
            j += 1
        for k in range(i, j):
            ranks[k] = (i + j + 1) / 2.0
        i = j
    r_bad = sum(ranks[k] for k, (_, b) in enumerate(ranked) if b)
    n_bad = len(bad)
    return (r_bad - n_bad * (n_bad + 1) / 2.0) / (n_bad * len(good))


def main(runs_csv, png):
    with open(runs_csv, newline="") as f:
        lines = [line for line in f if not line.startswith("#")]
    rows = list(csv.DictReader(lines))
    numeric = {}
    for name in rows[0].keys() if rows else []:
        if name in OUTCOME_COLUMNS:
            continue
        try:
            numeric[name] = [float(r[name]) for r in rows]
        except ValueError:
            continue
    reached = [r["outcome"] == "reached" for r in rows]
    scores = []
    for name, values in numeric.items():
        if len(set(values)) < 2:
            continue
        a = auc([v for v, ok in zip(values, reached) if not ok], [v for v, ok in zip(values, reached) if ok])
        scores.append((abs(a - 0.5), name, a))
    scores.sort(reverse=True)
    best = scores[:3]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    if len(best) < 2:
        for ax in axes:
            ax.text(0.5, 0.5, "fewer than two drawn columns vary", ha="center", transform=ax.transAxes)
    else:
        pairs = [(best[0], best[1]), (best[0], best[2] if len(best) > 2 else best[1])]
        for ax, (x, y) in zip(axes, pairs):
            for outcome, colour in COLOURS.items():
                idx = [i for i, r in enumerate(rows) if r["outcome"] == outcome]
                if not idx:
                    continue
                ax.scatter([numeric[x[1]][i] for i in idx], [numeric[y[1]][i] for i in idx], s=14, c=colour,
                           label="%s (%d)" % (outcome, len(idx)), alpha=0.8, edgecolors="none")
            ax.set_xlabel("%s (AUC %.2f)" % (x[1], x[2]))
            ax.set_ylabel("%s (AUC %.2f)" % (y[1], y[2]))
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=8, loc="best")
    fig.suptitle("%d runs: outcomes against the drawn values that best separate reached from not reached" % len(rows),
                 fontsize=10)
    fig.tight_layout()
    tmp = png + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    import os
    os.replace(tmp, png)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_campaign.py RUNS_CSV PNG")
    main(sys.argv[1], sys.argv[2])
