#!/usr/bin/python3
"""The paper's Fig. 2 from Python: run_servo for D, C, M, K and Ki on the paper's scenario, plotted with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 apps/python/fig2.py OUTPUT_DIR [--seed S] [--iterations N]

writes OUTPUT_DIR/fig2.png (one column per law; rows: translational and rotational velocity, feature error in px,
rank, translation and rotation error) and prints each law's final errors.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import halleyvs  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("output_dir")
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--iterations", type=int, default=1500)
args = parser.parse_args()

laws, sc = ["D", "C", "M", "K", "Ki"], halleyvs.paper_scenario()
rows = [("v (cm/s)", ["vx", "vy", "vz"], 100.0), ("w (deg/s)", ["wx", "wy", "wz"], 57.29577951308232),
        ("e (px)", [f"e{k}" for k in range(1, 7)], sc.camera.px), ("rank", ["rank"], 1.0),
        ("t err (mm)", ["t_err_mm"], 1.0), ("r err (deg)", ["r_err_deg"], 1.0)]
fig, axes = plt.subplots(len(rows), len(laws), figsize=(3 * len(laws), 2 * len(rows)), sharex=True, squeeze=False)
for j, law in enumerate(laws):
    r = halleyvs.run_servo(sc, law, seed=args.seed, iterations=args.iterations)
    t = r.rows["iter"] * sc.servo.sampling_time
    for i, (label, columns, scale) in enumerate(rows):
        for c in columns:
            axes[i][j].plot(t, scale * r.rows[c], lw=0.8, label=c)
        axes[i][0].set_ylabel(label)
    axes[0][j].set_title(law)
    axes[-1][j].set_xlabel("time (s)")
    print(f"{law}: {r.status}, t_err {r.summary.t_err_mm:.3f} mm, r_err {r.summary.r_err_deg:.3f} deg, "
          f"image {r.summary.e_px:.3f} px RMS")
axes[0][0].legend(fontsize=6)
os.makedirs(args.output_dir, exist_ok=True)
fig.tight_layout()
fig.savefig(os.path.join(args.output_dir, "fig2.png"), dpi=80)
print("wrote", os.path.join(args.output_dir, "fig2.png"))
