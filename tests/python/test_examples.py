"""The examples of apps/python run as a user runs them (Debian's python3, PYTHONPATH at the package), writing into a
temporary folder; what they print is what the library computes."""
import os
import subprocess
import sys

import halleyvs
from conftest import env_path


def run_example(name, *args):
    script = os.path.join(env_path("HVS_SOURCE_DIR"), "apps", "python", name)
    return subprocess.run([sys.executable, script, *args], check=True, capture_output=True, text=True,
                          env=dict(os.environ)).stdout


def test_fig2_writes_its_png(tmp_path):
    out = run_example("fig2.py", str(tmp_path / "fig"), "--iterations", "200", "--seed", "2")
    png = tmp_path / "fig" / "fig2.png"
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    assert os.path.getsize(png) > 10000
    lines = out.splitlines()
    for law, line in zip(["D", "C", "M", "K", "Ki"], lines):
        r = halleyvs.run_servo(halleyvs.paper_scenario(), law, seed=2, iterations=200)
        assert line == (f"{law}: {r.status}, t_err {r.summary.t_err_mm:.3f} mm, r_err {r.summary.r_err_deg:.3f} deg, "
                        f"image {r.summary.e_px:.3f} px RMS"), line
    assert lines[-1] == f"wrote {png}"


def test_reach_loop_reaches_the_singular_goal():
    """The paper's singular goal within the README's tolerances (1 mm, 0.1 deg), from a loop in Python with its own
    0.1 px noise on the centroids."""
    out = run_example("reach_loop.py", "--seed", "1")
    lines = out.splitlines()
    stages = ["rest", "to-waypoint", "dwell", "to-goal", "reached"]
    assert [line.split(": ")[1] for line in lines[:-1]] == stages, lines
    last = lines[-1].split()
    assert last[0] == "after" and last[2] == "frames:", lines[-1]
    assert int(lines[-2].split()[1].rstrip(":")) + 1 == int(last[1]), lines  # it stopped where the task reported it
    t_mm, r_deg = float(last[3]), float(last[6])
    assert t_mm < 1.0 and r_deg < 0.1, lines[-1]
