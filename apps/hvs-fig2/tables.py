#!/usr/bin/python3
"""Markdown tables of a reproduction, as in the README.

usage: tables.py seeds   results/fig2/seeds-summary.csv
       tables.py noise   results/noise/noise-summary.csv"""
import csv
import sys


def seeds(path):
    rows = list(csv.DictReader(open(path, newline="")))
    lost = bool(rows) and "lost-tracking" in rows[0]  # image measurement: one more status
    dwell = bool(rows) and "dwell-limit" in rows[0]  # Reach among the laws: one more status
    print("| law | depth | t_err (mm) | r_err (deg) | rank-6 fraction | peak rot. speed (deg/s) "
          "| conv / loc-min / wrong-pose / div / max-it%s%s |" % (" / lost" if lost else "",
                                                                   " / dwell-limit" if dwell else ""))
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        def f(k):
            return float(r[k])
        print("| %s | %s | %.2f [%.2f, %.2f] | %.3f [%.3f, %.3f] | %.2f | %.1f [%.1f, %.1f] | %s / %s / %s / %s / %s%s%s |" % (
            r["law"], r["depth"], f("t_err_mm_median"), f("t_err_mm_p10"), f("t_err_mm_p90"),
            f("r_err_deg_median"), f("r_err_deg_p10"), f("r_err_deg_p90"), f("rank6_fraction_median"),
            f("peak_w_dps_median"), f("peak_w_dps_p10"), f("peak_w_dps_p90"), r["converged"], r["local-minimum"],
            r["wrong-pose"], r["diverged"], r["max-iterations"], (" / " + r["lost-tracking"]) if lost else "",
            (" / " + r["dwell-limit"]) if dwell else ""))


def noise(path):
    rows = list(csv.DictReader(open(path, newline="")))
    sigmas = sorted({float(r["sigma_px"]) for r in rows})
    order = ["D", "C", "M", "K", "Ki", "G", "N", "Ks"]  # Fig. 2's laws first, then the others
    present = list(dict.fromkeys(r["law"] for r in rows))
    laws = [law for law in order if law in present] + [law for law in present if law not in order]
    depths = list(dict.fromkeys(r["depth"] for r in rows))
    for depth in [d for d in ("true", "pose") if d in depths] + [d for d in depths if d not in ("true", "pose", "desired")]:
        print("\n| law (%s depth) | " % depth + " | ".join("sigma = %g px" % s for s in sigmas) + " |")
        print("|---|" + "---|" * len(sigmas))
        for law in laws:
            cells = []
            for s in sigmas:
                sel = [r for r in rows if r["law"] == law and r["depth"] == depth and float(r["sigma_px"]) == s]
                if sel:
                    r = sel[0]
                    cells.append("%.2f [%.2f, %.2f] (%s)" % (float(r["t_err_mm_median"]), float(r["t_err_mm_p10"]),
                                                             float(r["t_err_mm_p90"]), r["converged"]))
                else:
                    cells.append("-")
            print("| %s | " % law + " | ".join(cells) + " |")


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in ("seeds", "noise"):
        sys.stderr.write(__doc__)
        sys.exit(2)
    (seeds if sys.argv[1] == "seeds" else noise)(sys.argv[2])
