#!/usr/bin/python3
"""hvs-servo with occlusions (scenario key occlusions, option --hide; issue 37), checked from its CSV and its output.

    servo_occlusions_check.py HVS_SERVO WORK_DIR [hvs-servo options...]

Runs Reach with dot 2 hidden for 15 frames from iteration 60 and every dot for 8 frames from 150 (--hide 2:60:15
--hide 0:150:8), seed 9002, and checks: the CSV's columns visible1..visible3 are 0 exactly at those iterations (written
out here from the option's meaning); the printed counts are those (8, 23, 8 frames per dot; 23 with a dot hidden);
the run is reported reached and ends within 1 mm and 0.1 deg; the same occlusions given as the scenario key make the
same CSV, byte for byte; the run without them has no visibility columns and the same rows until iteration 60. The
options after WORK_DIR are passed to every run (--measurement image: the tracker reports what is hidden; at seed 9002
exactly the occluded frames, test_occlusions: one dot one frame late after the blind gap in 3 of seeds 9001-9020).
"""
import csv
import json
import os
import subprocess
import sys


def hidden(dot, it):
    """Whether dot (1-based) is hidden at iteration it by --hide 2:60:15 --hide 0:150:8."""
    return (dot == 2 and 60 <= it <= 74) or 150 <= it <= 157


def run(servo, out, args):
    p = subprocess.run([servo, "--law", "Reach", "--seed", "9002", "--output", out] + args, capture_output=True,
                       text=True, check=False)
    assert p.returncode == 0, (p.returncode, p.stdout, p.stderr)
    return p.stdout


def main():
    servo, work, extra = sys.argv[1], sys.argv[2], sys.argv[3:]
    os.makedirs(work, exist_ok=True)
    hides = ["--hide", "2:60:15", "--hide", "0:150:8"]
    with_option = os.path.join(work, "hide.csv")
    stdout = run(servo, with_option, hides + extra)
    with open(with_option, encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0].keys())[-3:] == ["visible1", "visible2", "visible3"], list(rows[0].keys())[-5:]
    assert len(rows) > 158, len(rows)
    for r in rows:
        it = int(r["iter"])
        for dot in (1, 2, 3):
            assert r["visible%d" % dot] == ("0" if hidden(dot, it) else "1"), (it, dot, r["visible%d" % dot])
    assert "occlusions: frames hidden per dot (as the sensor reported them): 8 23 8; frames with a dot hidden 23\n" \
        in stdout, stdout
    assert "partial frames 23 (blind 8)" in stdout, stdout
    assert "status converged (the task reported the goal reached" in stdout, stdout
    last = rows[-1]
    assert float(last["t_err_mm"]) <= 1.0 and float(last["r_err_deg"]) <= 0.1, (last["t_err_mm"], last["r_err_deg"])

    # The scenario key: the same run, byte for byte.
    scenario = os.path.join(work, "occlusions.json")
    with open(scenario, "w", encoding="utf-8") as f:
        json.dump({"occlusions": [[2, 60, 15], [0, 150, 8]]}, f)
    with_key = os.path.join(work, "key.csv")
    assert run(servo, with_key, ["--scenario", scenario] + extra) == stdout.replace(with_option, with_key)
    with open(with_option, "rb") as a, open(with_key, "rb") as b:
        assert a.read() == b.read(), "the key and the option gave different CSVs"

    # Without: no visibility columns, and the same rows until the first occlusion.
    plain = os.path.join(work, "plain.csv")
    run(servo, plain, extra)
    with open(plain, encoding="utf-8") as f:
        plain_rows = list(csv.reader(f))
    with open(with_option, encoding="utf-8") as f:
        hide_rows = list(csv.reader(f))
    assert not any(c.startswith("visible") for c in plain_rows[0]), plain_rows[0]
    assert hide_rows[0][:-3] == plain_rows[0]
    for k in range(1, 61):  # iterations 0..59
        assert hide_rows[k][:-3] == plain_rows[k], k
    print("%d rows, dots hidden exactly at 60-74 (dot 2) and 150-157 (every dot); final %s mm, %s deg" %
          (len(rows), last["t_err_mm"], last["r_err_deg"]))


if __name__ == "__main__":
    main()
