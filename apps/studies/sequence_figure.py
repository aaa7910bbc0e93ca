"""The picture of docs/image-measurement.md's "Never worse than vpDot2": mire-2's hard frames with each tracker's
centroids, and every dot's distance to plain vpDot2 over the whole sequence. Run by sequence_study:

    /usr/bin/python3 apps/studies/sequence_figure.py CSV FRAMES_DIR OUT.png FROM TO

CSV: sequence_study's mire-2-step1.csv (frame, tracker, dot, u, v, ref_u, ref_v); FRAMES_DIR: the mire-2 folder.
Six frames from FROM to TO (the one where DotTracker's defaults are farthest from vpDot2 among them), cropped about
the card: plain vpDot2 (red +), DotTracker's defaults (cyan x), gray_level_centroid = false (yellow circle), and the
reference places of vpDot2's dots (green dot). Writes only OUT.png.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402


def main():
    if len(sys.argv) != 6:
        sys.exit("usage: sequence_figure.py CSV FRAMES_DIR OUT.png FROM TO")
    csv_file, frames_dir, out, first, last = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])
    rows = {}  # (tracker, frame) -> [(dot, u, v, ref_u, ref_v)]
    with open(csv_file) as f:
        for r in csv.DictReader(f):
            rows.setdefault((r["tracker"], int(r["frame"])), []).append(
                (int(r["dot"]), float(r["u"]), float(r["v"]), float(r["ref_u"]), float(r["ref_v"])))
    frames = sorted({k for (t, k) in rows if t == "vpDot2"})

    def dist(tracker, k):
        if (tracker, k) not in rows:
            return [np.nan] * 4
        return [np.hypot(a[1] - b[1], a[2] - b[2]) for a, b in zip(rows[(tracker, k)], rows[("vpDot2", k)])]

    hard = [k for k in frames if first <= k <= last]
    worst = max(hard, key=lambda k: np.nanmax(dist("defaults", k)))
    shown = sorted(set(list(np.array(hard)[np.linspace(0, len(hard) - 1, 5).astype(int)]) + [worst]))
    while len(shown) < 6:
        shown = sorted(set(shown + [hard[len(hard) // 2 + len(shown)]]))
    fig = plt.figure(figsize=(13, 8.2))
    for p, k in enumerate(shown[:6]):
        ax = fig.add_subplot(3, 3, p + 1)
        im = np.array(Image.open("%s/image.%04d.pgm" % (frames_dir, k)))
        pts = np.array([[d[1], d[2]] for t in ("vpDot2", "defaults", "binarised") if (t, k) in rows
                        for d in rows[(t, k)]])
        u0, u1 = max(0, pts[:, 0].min() - 45), min(im.shape[1], pts[:, 0].max() + 45)
        v0, v1 = max(0, pts[:, 1].min() - 35), min(im.shape[0], pts[:, 1].max() + 35)
        ax.imshow(im, cmap="gray", vmin=0, vmax=255)
        for tracker, style in (("vpDot2", dict(marker="+", color="red", ms=14, mew=1.5, ls="none")),
                               ("defaults", dict(marker="x", color="cyan", ms=10, mew=1.5, ls="none")),
                               ("binarised", dict(marker="o", mfc="none", color="yellow", ms=12, mew=1.2, ls="none"))):
            if (tracker, k) in rows:
                d = np.array(rows[(tracker, k)])
                ax.plot(d[:, 1], d[:, 2], label=tracker if p == 0 else None, **style)
        d = np.array(rows[("vpDot2", k)])
        ax.plot(d[:, 3], d[:, 4], ".", color="lime", ms=5, label="reference (vpDot2's)" if p == 0 else None)
        ax.set_xlim(u0, u1)
        ax.set_ylim(v1, v0)
        ax.set_title("frame %d: defaults %.1f px from vpDot2 (worst dot)" % (k, np.nanmax(dist("defaults", k))),
                     fontsize=9)
        ax.tick_params(labelsize=7)
    fig.legend(loc="upper right", fontsize=8, ncol=4)
    ax = fig.add_subplot(3, 1, 3)
    for tracker, style in (("defaults", dict(lw=1.0)), ("binarised", dict(lw=0.6, ls=":"))):
        d = np.array([dist(tracker, k) for k in frames])
        for i in range(4):
            ax.semilogy(frames, np.maximum(d[:, i], 1e-3), color="C%d" % i, label="%s, dot %d" % (tracker, i + 1),
                        **style)
    ax.axhline(1.0, color="k", lw=0.6, ls="--")
    ax.axvspan(first, last, color="0.9")
    ax.set_xlabel("frame (mire-2, step 1)")
    ax.set_ylabel("distance to plain vpDot2 (px)")
    ax.set_ylim(1e-2, 200)
    ax.legend(fontsize=7, ncol=4)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    fig.savefig(out, dpi=80)


if __name__ == "__main__":
    main()
