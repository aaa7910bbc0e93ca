#!/usr/bin/python3
"""Plots the paper's Fig. 2 layout from the CSVs of hvs-fig2.

    /usr/bin/python3 plot_fig2.py DIR

reads DIR/scenario.json, DIR/features.csv, DIR/summary.csv and DIR/<law>.csv. When the run had the default laws
(summary.csv's law column is DEFAULT_LAWS), writes DIR/fig2.png (D, C, M, K, Ki), DIR/fig2-damped.png (C, Ki, DLS,
LM, KDLS, KiDLS) and DIR/fig2-extra.png (G, N, Ks); otherwise (hvs-fig2 --laws) one figure, DIR/fig2.png, of the
laws of summary.csv in their order. One column per law; rows: initial and desired image points (with the image
trajectory), translational velocity (cm/s), rotational velocity (deg/s), feature errors (px), rank of the control
matrix, translation error (mm), rotation error (deg). For a circle target the image row shows the
trajectory of the ellipse's centre (zoomed; the initial and desired ellipses where they fall in view) and the
feature errors are in pixels of contour motion (features.csv, row pixel_scale). Files are written under a
temporary name and renamed when complete.
"""
import csv
import json
import math
import os
import signal
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# SIGINT (the app forwards its SIGINT or SIGTERM here): end quietly, the `finally` clauses removing the temporary file.
signal.signal(signal.SIGINT, lambda *_: sys.exit(130))

ROWS = ["image", "v (cm/s)", "w (deg/s)", "e (px)", "rank", "t err (mm)", "r err (deg)"]
# hvs-fig2's laws without --laws (hvs_apps::defaultFig2Laws()).
DEFAULT_LAWS = ["D", "C", "M", "K", "Ki", "G", "N", "Ks", "DLS", "LM", "KDLS", "KiDLS"]
COLORS = ["tab:red", "tab:green", "tab:blue", "tab:orange", "tab:purple", "tab:brown"]


def pixels(cam, s):
    """Pixel coordinates (u, v) of the image points whose normalized coordinates are s = (x1, y1, x2, y2, ...)."""
    return [(cam["u0"] + cam["px"] * s[2 * i], cam["v0"] + cam["py"] * s[2 * i + 1]) for i in range(len(s) // 2)]


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}
    return cols


def read_features(out_dir):
    """features.csv of hvs-fig2: the exact features at the initial and desired poses, and the pixel scale of
    each feature error (row pixel_scale, hvs::featurePixelScales())."""
    with open(os.path.join(out_dir, "features.csv"), newline="") as f:
        return {r["pose"]: [float(r[k]) for k in r if k != "pose"] for r in csv.DictReader(f)}


def ellipse_outline(cam, s, n=200):
    """Pixel outline of the ellipse (xc, yc, n20, n11, n02): c + chol(4 [n20 n11; n11 n02]) (cos t, sin t)."""
    a, b, c = 4 * s[2], 4 * s[3], 4 * s[4]
    l11 = math.sqrt(a)
    l21 = b / l11
    l22 = math.sqrt(max(c - l21 * l21, 0.0))
    ts = [2 * math.pi * k / n for k in range(n + 1)]
    us = [cam["u0"] + cam["px"] * (s[0] + l11 * math.cos(t)) for t in ts]
    vs = [cam["v0"] + cam["py"] * (s[1] + l21 * math.cos(t) + l22 * math.sin(t)) for t in ts]
    return us, vs


def image_panel_circle(ax, cam, d, it, feats):
    """The ellipse centre's trajectory, zoomed, with the initial and desired ellipses."""
    sd, si = feats["desired"], feats["initial"]
    cu = lambda x: cam["u0"] + cam["px"] * x  # noqa: E731
    cv = lambda y: cam["v0"] + cam["py"] * y  # noqa: E731
    us, vs = [cu(sd[0]), cu(si[0])], [cv(sd[1]), cv(si[1])]
    if it:
        tu = [cu(sd[0] + e) for e in d["e1"]]
        tv = [cv(sd[1] + e) for e in d["e2"]]
        ax.plot(tu, tv, color="0.6", lw=0.6)
        us += tu
        vs += tv
    for s, style in ((si, dict(color="tab:blue", lw=1.2)), (sd, dict(color="tab:red", lw=1.2, ls="--"))):
        ax.plot(*ellipse_outline(cam, s), **style)
    ax.plot(cu(si[0]), cv(si[1]), "o", mfc="none", mec="tab:blue", mew=1.5, ms=9, label="initial centre")
    ax.plot(cu(sd[0]), cv(sd[1]), "+", color="tab:red", ms=12, mew=2, label="desired centre")
    m = max(0.5, 0.25 * max(max(us) - min(us), max(vs) - min(vs)))
    ax.set_xlim(min(us) - m, max(us) + m)
    ax.set_ylim(max(vs) + m, min(vs) - m)  # image rows grow downwards
    ax.set_aspect("equal")


def read_summary(out_dir):
    """summary.csv of hvs-fig2: one row per law of the run, in order."""
    with open(os.path.join(out_dir, "summary.csv"), newline="") as f:
        return list(csv.DictReader(f))


def plot(out_dir, sc, laws, name, summary=None):
    """One column per law. With `summary` (rows of summary.csv by law), each column's title also gives the run's
    status, and the speed and error panels their peak and final values above them (the --laws figure, whose
    columns may differ by a factor 10 in scale). An image panel holds the initial and desired points with a margin
    of a quarter of their extent; where the trajectory leaves that box, the box of all of them with a margin of a
    tenth."""
    circle = "circle" in sc["target"]
    feats = read_features(out_dir)
    scales = feats["pixel_scale"]
    cam = sc["camera"]
    if not circle:
        desired = pixels(cam, feats["desired"])
        initial = pixels(cam, feats["initial"])
    npts = 0 if circle else len(desired)
    fig, axes = plt.subplots(len(ROWS), len(laws), figsize=(3.4 * len(laws), 15), squeeze=False)
    for j, law in enumerate(laws):
        d = read(os.path.join(out_dir, law + ".csv"))
        it = d.get("iter", [])
        ax = axes[0][j]
        ax.set_title(law + (": " + summary[law]["status"] if summary else ""), fontsize=14, fontweight="bold")
        if circle:
            image_panel_circle(ax, cam, d, it, feats)
        track_u, track_v = [], []
        for i in range(npts):
            if it:
                u = [desired[i][0] + cam["px"] * e for e in d["e%d" % (2 * i + 1)]]
                v = [desired[i][1] + cam["py"] * e for e in d["e%d" % (2 * i + 2)]]
                ax.plot(u, v, color="0.6", lw=0.6)
                track_u += u
                track_v += v
            ax.plot(*initial[i], "o", mfc="none", mec="tab:blue", mew=1.5, ms=9, label="initial" if i == 0 else None)
            ax.plot(*desired[i], "+", color="tab:red", ms=12, mew=2, label="desired" if i == 0 else None)
        if not circle:
            us = [p[0] for p in desired + initial]
            vs = [p[1] for p in desired + initial]
            m = 0.25 * max(max(us) - min(us), max(vs) - min(vs))
            lo_u, hi_u, lo_v, hi_v = min(us) - m, max(us) + m, min(vs) - m, max(vs) + m
            # A trajectory that leaves the box: the box grows to hold it, with a margin.
            if track_u and (min(track_u) < lo_u or max(track_u) > hi_u or min(track_v) < lo_v or
                            max(track_v) > hi_v):
                us += track_u
                vs += track_v
                m = 0.1 * max(max(us) - min(us), max(vs) - min(vs))
                lo_u, hi_u, lo_v, hi_v = min(us) - m, max(us) + m, min(vs) - m, max(vs) + m
            ax.set_xlim(lo_u, hi_u)
            ax.set_ylim(hi_v, lo_v)  # image rows grow downwards
            ax.set_aspect("equal")
        ax.set_xlabel("u (px)", fontsize=8)
        if j == 0:
            ax.legend(fontsize=7, loc="lower right")
        if not it:
            continue
        series = [
            [("vx", 100.0), ("vy", 100.0), ("vz", 100.0)],
            [("wx", 180.0 / math.pi), ("wy", 180.0 / math.pi), ("wz", 180.0 / math.pi)],
            [("e%d" % (k + 1), scales[k]) for k in range(len(scales))],
            [("rank", 1.0)],
            [("t_err_mm", 1.0)],
            [("r_err_deg", 1.0)],
        ]
        for r, cols in enumerate(series, start=1):
            ax = axes[r][j]
            for k, (c, scale) in enumerate(cols):
                y = [scale * x for x in d[c]]
                if c == "rank":
                    ax.step(it, y, where="post", color="k", lw=1)
                    ax.set_ylim(-0.3, 6.5)
                    ax.set_yticks(range(0, 7))
                else:
                    ax.plot(it, y, color=COLORS[k % len(COLORS)], lw=0.8, label=c)
            ax.grid(True, lw=0.3)
            ax.tick_params(labelsize=8)
            if r == len(ROWS) - 1:
                ax.set_xlabel("iteration", fontsize=9)
            if j == 0 and r in (1, 2):
                ax.legend(fontsize=7, loc="upper right", ncol=3)
        for r, c in ((5, "t_err_mm"), (6, "r_err_deg")):  # from 0, the top above a constant error
            axes[r][j].set_ylim(0, 1.08 * max(d[c]) + 1e-12)
        if summary:
            row = summary[law]
            for r, text in ((1, "peak |v| %.3g cm/s" % (100.0 * float(row["peak_v_mps"]))),
                            (2, "peak |w| %.3g deg/s" % float(row["peak_w_dps"])),
                            (5, "final %.3g mm" % float(row["t_err_mm"])),
                            (6, "final %.3g deg" % float(row["r_err_deg"]))):
                axes[r][j].set_title(text, fontsize=9, loc="right", pad=3)
    for r, label in enumerate(ROWS):
        axes[r][0].set_ylabel(label, fontsize=11)
    target = "circle r = %g m" % sc["target"]["circle"]["radius"] if circle else "%d points" % npts
    if sc.get("measurement") == "image":  # rendered frames tracked by vpDot2
        noise = "image measurement (vpDot2, gray-level noise %g)" % sc["image"]["intensity_sigma"]
    else:
        noise = "noise %g px" % sc["noise"]["sigma_px"]
    fig.suptitle("%s, depth: %s, %s (seed %d), lambda %g, lambda1 %g, SVD threshold %g" % (
        target, sc["depth"], noise, sc["noise"]["seed"], sc["servo"]["lambda"], sc["servo"]["lambda1"],
        sc["servo"]["svd_threshold"]), fontsize=12)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    final = os.path.join(out_dir, name)
    tmp = os.path.join(out_dir, ".%s.tmp-%d.png" % (name, os.getpid()))
    try:
        fig.savefig(tmp, dpi=100)
        os.replace(tmp, final)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_fig2.py DIR")
    out_dir = sys.argv[1]
    with open(os.path.join(out_dir, "scenario.json")) as f:
        sc = json.load(f)
    summary = read_summary(out_dir)
    laws = [r["law"] for r in summary]
    if laws != DEFAULT_LAWS:  # hvs-fig2 --laws: the laws chosen, in one figure
        plot(out_dir, sc, laws, "fig2.png", {r["law"]: r for r in summary})
        return
    plot(out_dir, sc, ["D", "C", "M", "K", "Ki"], "fig2.png")
    plot(out_dir, sc, ["G", "N", "Ks"], "fig2-extra.png")
    # Beyond the paper: the damped laws next to C and Ki.
    plot(out_dir, sc, ["C", "Ki", "DLS", "LM", "KDLS", "KiDLS"], "fig2-damped.png")


if __name__ == "__main__":
    main()
