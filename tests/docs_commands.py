#!/usr/bin/python3
"""The documented commands that run in seconds, rerun: the numbers their pages quote must be what they print today,
so that a change which moves a result fails here until its page follows (ctest docs.commands).

    docs_commands.py SOURCE_DIR BUILD_DIR WORK_DIR

- docs/python.md: `PYTHONPATH=build/python /usr/bin/python3 apps/python/reach_loop.py --seed 1`, its output verbatim;
- docs/reach-figure.md: `hvs-fig2 --scenario data/paper-fig2.json --laws C,Ki,Reach --depth pose --noise-px 0.1
  --odometry-error 0.005`, each law's status, final t_err and r_err, peak |v| and |w| in the table (the figure
  itself is not compared), and the iteration where Reach's task reports the goal reached.
"""
import csv
import os
import subprocess
import sys


def fail(message):
    print(message)
    sys.exit(1)


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def reach_loop(src, build):
    env = dict(os.environ, PYTHONPATH=os.path.join(build, "python"))
    out = subprocess.run(["/usr/bin/python3", os.path.join(src, "apps/python/reach_loop.py"), "--seed", "1"],
                         check=True, capture_output=True, text=True, env=env).stdout
    page = read(os.path.join(src, "docs/python.md"))
    block = "".join("  " + line + "\n" for line in out.strip().splitlines())
    if block not in page:
        fail("docs/python.md does not quote what reach_loop.py --seed 1 prints today:\n" + out)
    print("docs/python.md: reach_loop.py --seed 1 as quoted (%d lines)" % len(out.strip().splitlines()))


def four(value):
    """A number as the page's table gives it: 4 significant digits, trailing zeros kept."""
    return "%#.4g" % float(value)


def fig2_reach(src, build, work):
    out = os.path.join(work, "fig2-reach")
    subprocess.run([os.path.join(build, "apps/hvs-fig2/hvs-fig2"), "--scenario", os.path.join(src, "data/paper-fig2.json"),
                    "--laws", "C,Ki,Reach", "--depth", "pose", "--noise-px", "0.1", "--odometry-error", "0.005",
                    "--output-dir", out, "--no-plot", "--quiet"], check=True, capture_output=True)
    page = read(os.path.join(src, "docs/reach-figure.md"))
    with open(os.path.join(out, "summary.csv"), encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    if [r["law"] for r in rows] != ["C", "Ki", "Reach"]:
        fail("summary.csv: laws %s" % [r["law"] for r in rows])
    for r in rows:
        status = r["status"]
        if r["law"] == "Reach":
            status += " (%s iterations)" % r["iterations"]
        row = "| %s | %s | %s mm | %s deg | " % (r["law"], status, four(r["t_err_mm"]), four(r["r_err_deg"]))
        peaks = "| %s deg/s |" % four(r["peak_w_dps"])
        line = next((l for l in page.splitlines() if l.startswith("| %s |" % r["law"])), "")
        if not line.startswith(row) or peaks not in line:
            fail("docs/reach-figure.md: the row of %s is not what hvs-fig2 prints today: expected '%s...%s', "
                 "found '%s'" % (r["law"], row, peaks, line))
        if r["law"] == "Reach":
            reached = "here at iteration %d" % (int(r["iterations"]) - 1)
            if reached not in page:
                fail("docs/reach-figure.md does not say '%s'" % reached)
    print("docs/reach-figure.md: C, Ki and Reach as hvs-fig2 prints them")


def main():
    src, build, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    reach_loop(src, build)
    fig2_reach(src, build, work)


if __name__ == "__main__":
    main()
