"""The simulation from Python: run_servo against hvs-servo's CSV for the same run (every column of every row, as the
app formats it: 10 significant digits), run_sweep against hvs-sweep's CSV byte for byte, the scenario's attributes
against the JSON file, and the rows coming back as views of one buffer (one copy)."""
import csv
import functools
import json
import subprocess

import numpy as np
import pytest

import halleyvs
from conftest import env_path


def csv_text(value):
    """A number as hvs-servo writes it (hvs::formatNumber): printf's %.10g, and "0" for -0. Written here from the
    documented format, not taken from the library."""
    return "0" if value == 0 else "%.10g" % value


@pytest.mark.parametrize("law", ["D", "C", "Ki", "Reach"])
def test_run_servo_rows_are_hvs_servos_csv(tmp_path, law):
    out = tmp_path / f"{law}.csv"
    app = subprocess.run([env_path("HVS_SERVO"), "--law", law, "--seed", "3", "--iterations", "200", "--output",
                          str(out)], check=True, capture_output=True, text=True)
    with open(out, newline="") as f:
        table = list(csv.reader(f))
    header, lines = table[0], table[1:]
    r = halleyvs.run_servo(halleyvs.paper_scenario(), law, seed=3, iterations=200)
    assert list(r.rows) == header
    assert len(lines) == 200 and all(len(c) == 200 for c in r.rows.values())
    for j, name in enumerate(header):
        column = r.rows[name]
        assert column.dtype == np.float64
        texts = [csv_text(x) for x in column]
        mismatched = [i for i in range(200) if texts[i] != lines[i][j]]
        assert not mismatched, (name, mismatched[:3], [(texts[i], lines[i][j]) for i in mismatched[:3]])
    assert f"status {r.status} " in app.stdout or f"status {r.status}\n" in app.stdout
    assert r.summary.iterations == 200 and r.summary.status == r.status
    assert r.summary.t_err_mm == r.rows["t_err_mm"][-1] and r.summary.e_px == r.rows["e_px"][-1]


def test_run_servo_columns_are_views_of_one_buffer():
    r = halleyvs.run_servo(halleyvs.paper_scenario(), "C", depth="true", iterations=50)
    bases = {id(c.base) for c in r.rows.values()}
    assert len(bases) == 1, "every column is a view of the one array the run filled"
    assert all(c.flags.c_contiguous and c.shape == (50,) for c in r.rows.values())
    np.testing.assert_array_equal(r.rows["iter"], np.arange(50))
    # e_norm is |e| of the row's e1..e6 (IterationRow::e_norm), recomputed here from the columns.
    e = np.column_stack([r.rows[f"e{k}"] for k in range(1, 7)])
    np.testing.assert_allclose(r.rows["e_norm"], np.linalg.norm(e, axis=1), rtol=1e-14)


def test_scenario_attributes(tmp_path):
    sc = halleyvs.paper_scenario()
    assert sc.to_json() == halleyvs.load_scenario(env_path("HVS_DATA_DIR") + "/paper-fig2.json").to_json()
    assert sc.target == "points" and sc.depth == "pose" and sc.measurement == "gaussian"
    np.testing.assert_array_equal(sc.target_points, [[0, 0, 0], [0.06, 0, 0], [0, 0.06, 0]])
    assert sc.desired_pose.t == [0.0, 0.0, 0.5] and sc.servo.lambda_ == 0.5 and sc.noise.sigma_px == 0.1
    np.testing.assert_array_equal(sc.desired_pose.matrix(), [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.5], [0, 0, 0, 1]])
    sc.servo.iterations = 7  # nested attributes write through
    sc.noise.sigma_px = 0.0
    sc.depth = "true"
    sc.initial_pose.t = [0.002, 0.001, 0.501]
    sc.target_points = np.array([[0, 0, 0], [0.06, 0, 0], [0, 0.06, 0], [0.06, 0.06, 0]])
    assert sc.servo.iterations == 7 and sc.noise.sigma_px == 0.0 and sc.initial_pose.t == [0.002, 0.001, 0.501]
    sc.validate()
    r = halleyvs.run_servo(sc, "C")
    assert len(r.rows["iter"]) == 7 and "Z4" in r.rows and list(r.rows) == sc.csv_header()
    (tmp_path / "sc.json").write_text(sc.to_json())
    assert halleyvs.load_scenario(str(tmp_path / "sc.json")).to_json() == sc.to_json()
    # The overrides of run_servo() are the app's options: the same run as setting the fields.
    a = halleyvs.run_servo(halleyvs.paper_scenario(), "Ki", depth="true", noise_px=0.0, seed=5, iterations=7)
    s2 = halleyvs.paper_scenario()
    s2.depth, s2.noise.sigma_px, s2.noise.seed, s2.servo.iterations = "true", 0.0, 5, 7
    b = halleyvs.run_servo(s2, "Ki")
    for k in a.rows:
        np.testing.assert_array_equal(a.rows[k], b.rows[k])


def attribute_of(path):
    """The attribute of a Scenario that holds the scenario key `path` (the Python names: target_points, circle,
    lambda_), written here from the bindings' conventions, not taken from the library."""
    names = {"target.points": "target_points", "target.circle": "circle", "servo.lambda": "servo.lambda_"}
    if path in names:
        return names[path]
    return path.replace("target.circle.", "circle.", 1)


def test_occlusions(tmp_path):
    """Scenario.occlusions (scenario key occlusions, issue 37): set as a list of [dot, from, frames], the run's
    visibility columns are 0 exactly there (written out here from the key's meaning), the summary counts them, and
    run_servo's rows are hvs-servo --hide's CSV; the laws that need every point raise ValueError."""
    sc = halleyvs.paper_scenario()
    assert sc.occlusions == []
    sc.occlusions = [[2, 60, 15], (0, 150, 8)]
    assert sc.occlusions == [[2, 60, 15], [0, 150, 8]]
    r = halleyvs.run_servo(sc, "Reach", seed=9002)
    it = r.rows["iter"]
    for dot in (1, 2, 3):
        hidden = ((dot == 2) & (it >= 60) & (it <= 74)) | ((it >= 150) & (it <= 157))
        np.testing.assert_array_equal(r.rows[f"visible{dot}"], np.where(hidden, 0.0, 1.0))
    assert r.summary.hidden_frames == [8, 23, 8] and r.summary.partial_frames == 23
    assert r.status == "converged" and r.summary.t_err_mm <= 1.0 and r.summary.r_err_deg <= 0.1
    out = tmp_path / "hide.csv"
    subprocess.run([env_path("HVS_SERVO"), "--law", "Reach", "--seed", "9002", "--hide", "2:60:15", "--hide",
                    "0:150:8", "--output", str(out)], check=True, capture_output=True, text=True)
    with open(out, newline="") as f:
        table = list(csv.reader(f))
    assert list(r.rows) == table[0] and len(table) - 1 == len(it)
    assert [csv_text(x) for x in r.rows["visible2"]] == [row[table[0].index("visible2")] for row in table[1:]]
    with pytest.raises(ValueError, match=r"^occlusions: law C needs every point in every frame"):
        halleyvs.run_servo(sc, "C")
    sc.occlusions = [[4, 60, 15]]
    with pytest.raises(ValueError, match=r"^occlusions\[0\]: the dot must be an integer in \[0, 3\]"):
        sc.validate()
    with pytest.raises(ValueError, match=r"^occlusions\[0\]: must be \[dot, from, frames\] of integers"):
        sc.occlusions = [[1, -60, 15]]


def test_scenario_keys_are_the_attributes():
    """Every key of the table (halleyvs.scenario_keys()) is an attribute of Scenario, with the table's default and the
    table's docstring; a key added to the table without its attribute fails here."""
    sc = halleyvs.paper_scenario()
    keys = halleyvs.scenario_keys()
    docs = {k["path"]: k["doc"] for k in keys}
    assert len(keys) >= 60 and keys[0]["path"] == "description" and sc.reach.camera is None
    for k in keys:
        if k["type"] == "text" or k["path"] == "target":  # no attribute; Scenario.target is the kind
            continue
        *sections, leaf = attribute_of(k["path"]).split(".")
        optional = k["path"].startswith("reach.camera.")  # a section None until given: its class's defaults
        holder = halleyvs.TaskCameraSpec() if optional else functools.reduce(getattr, sections, sc)
        doc = getattr(type(holder), leaf).__doc__
        # desired_pose and initial_pose share PoseSpec, documented by initial_pose's keys; target_points adds its shape
        table_doc = docs.get(k["path"].replace("desired_pose.", "initial_pose.", 1))
        assert doc.startswith(table_doc), (k["path"], doc, table_doc)
        if k["type"] == "object":
            continue
        value = getattr(holder, leaf)
        got = value.tolist() if isinstance(value, np.ndarray) else value
        expected = getattr(sc.camera, leaf) if optional else json.loads(k["default"])
        assert got == expected, (k["path"], got, expected)
        assert k["help"] in doc


def test_run_sweep_is_hvs_sweeps_csv(tmp_path):
    out = tmp_path / "sweep.csv"
    args = ["--laws", "C,Ki", "--radii-mm", "1,5", "--angles-deg", "0.5", "--poses", "2", "--seeds", "2",
            "--seed", "4", "--iterations", "60", "--threads", "2"]
    subprocess.run([env_path("HVS_SWEEP"), *args, "--output", str(out), "--no-plot", "--quiet"], check=True,
                   capture_output=True, text=True)
    r = halleyvs.run_sweep(halleyvs.paper_scenario(), laws=["C", "Ki"], radii_mm=[1, 5], angles_deg=[0.5], poses=2,
                           seeds=2, seed=4, iterations=60, threads=2)
    text = out.read_text()
    assert r.csv() == text
    assert r.metadata + "\n" + r.summary_csv() == (tmp_path / "sweep-summary.csv").read_text()
    lines = text.splitlines()
    assert r.metadata == lines[0]
    header = lines[1].split(",")
    assert list(r.columns) == header == halleyvs.sweep_csv_header()
    rows = [line.split(",") for line in lines[2:]]
    assert len(rows) == 2 * 2 * 2 * 2
    for j, name in enumerate(header):
        col = r.columns[name]
        texts = list(col) if col.dtype.kind == "U" else [csv_text(x) for x in col]
        assert texts == [row[j] for row in rows], name
    # The rows do not depend on the threads.
    one = halleyvs.run_sweep(halleyvs.paper_scenario(), laws=["C", "Ki"], radii_mm=[1, 5], angles_deg=[0.5],
                             poses=2, seeds=2, seed=4, iterations=60, threads=1)
    assert one.csv() == text


def test_late_encoders_and_the_lag_per_frame(tmp_path):
    """robot.odometry.delay_frames and robot.lag_model from Python: the run is hvs-servo's with --encoder-delay and
    --lag-model (the same rows, the first frame reaching the task ceil(1.5) = 2 iterations late), a bad name is a
    ValueError naming the key."""
    sc = halleyvs.paper_scenario()
    sc.reach.odometry = "measured"
    sc.robot.time_constant_s = 0.1
    sc.robot.odometry.delay_frames = 1.5
    sc.robot.lag_model = "per_frame"
    assert sc.robot.lag_model == "per_frame"
    with pytest.raises(ValueError, match="robot.lag_model: expected continuous or per_frame, got 'smooth'"):
        sc.robot.lag_model = "smooth"
    out = tmp_path / "late.csv"
    subprocess.run([env_path("HVS_SERVO"), "--law", "Reach", "--odometry", "measured", "--time-constant", "0.1",
                    "--encoder-delay", "1.5", "--lag-model", "per_frame", "--iterations", "60", "--output", str(out)],
                   check=True, capture_output=True, text=True)
    with open(out, newline="") as f:
        table = list(csv.reader(f))
    header, lines = table[0], table[1:]
    r = halleyvs.run_servo(sc, "Reach", iterations=60)
    assert lines[0][0] == "2" and len(lines) == 58
    for name in ("iter", "vx", "t_err_mm"):
        j = header.index(name)
        assert [csv_text(x) for x in r.rows[name]] == [row[j] for row in lines], name


def test_a_reach_that_cannot_confirm_its_goal_arrives_at_it():
    """The simulation's Reach told its focal length to 1 % (reach.focal_sigma) without the measured pose (issue 43):
    the task cannot confirm 1 mm at 0.5 m, goes to its estimate of the goal and ends there; the run's status is the
    truth's (noise-free frames, an exact camera: converged), its reason says the task did not confirm it, and the
    summary's stage is 'arrived'. Told the camera exactly (the scenario's default), the same run's stage is 'reached'."""
    sc = halleyvs.paper_scenario()
    exact = halleyvs.run_servo(sc, "Reach", noise_px=0.0, iterations=3000)
    assert exact.summary.stage == "reached" and exact.summary.status == "converged"
    sc.reach.focal_sigma = 0.01
    run = halleyvs.run_servo(sc, "Reach", noise_px=0.0, iterations=3000)
    assert run.summary.stage == "arrived", run.summary.reason
    assert run.summary.status == "converged"
    assert run.summary.reason.startswith("the task arrived at its best estimate of the goal without confirming it (the "
                                         "focal length told to 1 % (focal_sigma), which cannot be learnt without the "
                                         "measured pose, alone predicts the goal to "), run.summary.reason
    assert halleyvs.run_servo(sc, "Ki", noise_px=0.0, iterations=50).summary.stage == ""
