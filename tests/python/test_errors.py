"""Bad input raises, never crashes: hvs::Exception becomes ValueError with the C++ message; a wrong shape raises
ValueError naming the argument and both shapes; NaN and negative depths raise; the interpreter survives them all."""
import math

import numpy as np
import pytest

import halleyvs


def state(k=6):
    rng = np.random.default_rng(7)
    xyZ = np.column_stack([rng.uniform(-0.2, 0.2, k // 2), rng.uniform(-0.2, 0.2, k // 2), rng.uniform(0.4, 0.8, k // 2)])
    s, L, H = halleyvs.stack_point_features(xyZ)
    xyZ[:, :2] += 0.01
    ss, Ls, Hs = halleyvs.stack_point_features(xyZ)
    return s, ss, L, Ls, H, Hs


@pytest.mark.parametrize("args, message", [
    ((0.1, 0.2, -0.5), r"^hvs::pointInteractionMatrix: point is behind the camera \(depth must be > 0\): Z = -0.5$"),
    ((0.1, 0.2, 0.0), r"^hvs::pointInteractionMatrix: point is behind the camera \(depth must be > 0\): Z = 0$"),
    ((math.nan, 0.2, 0.5), r"^hvs::pointInteractionMatrix: x is not finite: x = nan$"),
    ((0.1, math.inf, 0.5), r"^hvs::pointInteractionMatrix: y is not finite: y = inf$"),
    ((0.1, 0.2, math.nan), r"^hvs::pointInteractionMatrix: depth is not finite: Z = nan$"),
])
def test_point_functions_raise_the_cpp_message(args, message):
    with pytest.raises(ValueError, match=message):
        halleyvs.point_interaction_matrix(*args)
    for f, who in [(halleyvs.point_hessian_x, "pointHessianX"), (halleyvs.point_hessian_y, "pointHessianY")]:
        with pytest.raises(ValueError, match=message.replace("pointInteractionMatrix", who)):
            f(*args)


def test_stack_raises_on_shape_nan_and_depth():
    with pytest.raises(ValueError, match=r"^xyZ: expected shape \(N, 3\), got \(3, 2\)$"):
        halleyvs.stack_point_features(np.zeros((3, 2)))
    with pytest.raises(ValueError, match=r"^xyZ: expected shape \(N, 3\), got \(3,\)$"):
        halleyvs.stack_point_features([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"^xyZ: expected shape \(N, 3\), got \(0, 3\)$"):
        halleyvs.stack_point_features(np.zeros((0, 3)))
    with pytest.raises(ValueError, match=r"point 1.*Z = -1"):
        halleyvs.stack_point_features([[0, 0, 1], [0, 0, -1]])
    with pytest.raises(ValueError, match=r"point 0.*x is not finite"):
        halleyvs.stack_point_features([[math.nan, 0, 1]])


def test_law_compute_raises_on_shapes_and_nan():
    s, ss, L, Ls, H, Hs = state()
    law = halleyvs.make_law("Ki")
    with pytest.raises(ValueError, match=r"^s_star: expected shape \(6,\), got \(4,\)$"):
        law.compute(s, ss[:4], L, Ls, H, Hs)
    with pytest.raises(ValueError, match=r"^L: expected shape \(6, 6\), got \(6, 5\)$"):
        law.compute(s, ss, L[:, :5], Ls, H, Hs)
    with pytest.raises(ValueError, match=r"^H: expected shape \(6, 6, 6\), got \(5, 6, 6\)$"):
        law.compute(s, ss, L, Ls, H[:5], Hs)
    with pytest.raises(ValueError, match=r"^s: expected shape \(n,\), got \(6, 1\)$"):
        law.compute(s[:, None], ss, L, Ls, H, Hs)
    bad = L.copy()
    bad[2, 3] = math.nan
    with pytest.raises(ValueError, match=r"^hvs::LawKi: L\(2,3\) = nan$"):
        law.compute(s, ss, bad, Ls, H, Hs)
    badH = H.copy()
    badH[1, 0, 0] = math.inf
    with pytest.raises(ValueError, match=r"^hvs::LawKi: H\[1\]\(0,0\) = inf$"):
        law.compute(s, ss, L, Ls, badH, Hs)
    with pytest.raises(TypeError):
        law.compute("abc", ss, L, Ls, H, Hs)


def test_make_law_raises_the_cpp_message():
    with pytest.raises(ValueError, match=r"^hvs::makeLaw: unknown law name 'X'; valid names are D, C, M, G, N, K"):
        halleyvs.make_law("X")
    with pytest.raises(ValueError, match=r"lambda must be finite and > 0, got lambda = -1"):
        halleyvs.make_law("C", lambda_=-1)
    with pytest.raises(ValueError, match=r"svd_threshold"):
        halleyvs.make_law("C", svd_threshold=1.5)
    with pytest.raises(ValueError, match=r"damping"):
        halleyvs.make_law("DLS", damping=math.nan)


def test_servo_raises():
    task = halleyvs.Servo()
    with pytest.raises(ValueError, match=r"^hvs::Servo::computeControlLaw: no feature: call addFeature\(\) first$"):
        task.compute_control_law()
    with pytest.raises(ValueError, match=r"^xyZ\[1\]: Z = -0.500000, expected a finite depth > 0$"):
        task.add_points([[0, 0, 0.5], [0.1, 0, -0.5]], [[0, 0, 0.5], [0.1, 0, 0.5]])
    with pytest.raises(ValueError, match=r"^xyZ_star: expected shape \(2, 3\), got \(1, 3\)$"):
        task.add_points([[0, 0, 0.5], [0.1, 0, 0.5]], [[0, 0, 0.5]])
    task.add_points([[0, 0, 0.5], [0.1, 0, 0.5], [0, 0.1, 0.5]], [[0, 0, 0.5], [0.1, 0, 0.5], [0, 0.1, 0.5]])
    with pytest.raises(ValueError, match=r"^xyZ\[0\]: x = nan, expected a finite number$"):
        task.set_points([[math.nan, 0, 0.5], [0.1, 0, 0.5], [0, 0.1, 0.5]])
    with pytest.raises(ValueError, match=r"^hvs::Servo::setLambda: lambda must be finite and > 0, got -1$"):
        task.set_lambda(-1.0)
    with pytest.raises(ValueError, match=r"unknown law name 'Kx'"):
        task.set_law("Kx")


def test_pose_estimator_raises():
    target = [[0, 0, 0], [0.06, 0, 0], [0, 0.06, 0]]
    with pytest.raises(ValueError, match=r"^hvs::ThreePointPoseEstimator::ThreePointPoseEstimator: needs at least 3"):
        halleyvs.ThreePointPoseEstimator(target[:2])
    with pytest.raises(ValueError, match=r"collinear or coincident"):
        halleyvs.ThreePointPoseEstimator([[0, 0, 0], [0.06, 0, 0], [0.12, 0, 0]])
    f = halleyvs.ThreePointPoseEstimator(target)
    with pytest.raises(ValueError, match=r"^hvs::ThreePointPoseEstimator::update: called before initialize\(\)$"):
        f.update(np.zeros(6), 0.04, np.zeros((3, 2)))
    with pytest.raises(ValueError, match=r"^cMo_prior: expected shape \(4, 4\), got \(3, 3\)$"):
        f.initialize(np.zeros((3, 2)), np.eye(3))
    bad = np.eye(4)
    bad[0, 1] = 0.5
    with pytest.raises(ValueError, match=r"^cMo_prior: the upper-left 3 x 3 block is not a rotation"):
        f.initialize(np.zeros((3, 2)), bad)
    bad = np.eye(4)
    bad[2, 3] = math.nan
    with pytest.raises(ValueError, match=r"^cMo_prior: entry \(2, 3\) is nan, expected a finite number$"):
        f.initialize(np.zeros((3, 2)), bad)
    with pytest.raises(ValueError, match=r"^xy: expected shape \(3, 2\), got \(2, 2\)$"):
        f.initialize(np.zeros((2, 2)), np.eye(4))
    with pytest.raises(ValueError, match=r"^xy: expected shape \(N, 2\) or \(F, N, 2\) with N = 3, got \(4, 2, 2\)$"):
        f.initialize(np.zeros((4, 2, 2)), np.eye(4))


def test_information_bound_raises():
    L = halleyvs.stack_point_features([[0, 0, 0.5], [0.1, 0, 0.5], [0, 0.1, 0.5]])[1]
    with pytest.raises(ValueError, match=r"^frames: must be an integer in \[1, 2\^32\), got 0$"):
        halleyvs.information_bound(L, 1e-4, 0)
    with pytest.raises(ValueError, match=r"sigma"):
        halleyvs.information_bound(L, -1.0, 10)
    with pytest.raises(ValueError, match=r"^L: expected shape \(m, 6\), got \(6, 5\)$"):
        halleyvs.information_bound(L[:, :5], 1e-4, 10)
    bad = L.copy()
    bad[4, 1] = math.nan
    with pytest.raises(ValueError, match=r"^L: entry \(4, 1\) is nan, expected a finite number$"):
        halleyvs.information_bound(bad, 1e-4, 10)


def test_scenario_and_runs_raise_the_cpp_message(tmp_path):
    sc = halleyvs.paper_scenario()
    with pytest.raises(ValueError, match=r"^depth: unknown depth mode 'guess'"):
        sc.depth = "guess"
    with pytest.raises(ValueError, match=r"^measurement: unknown measurement 'video' \(expected gaussian or image\)$"):
        sc.measurement = "video"
    sc.servo.lambda_ = -1.0
    with pytest.raises(ValueError, match=r"^servo.lambda: must be a finite number > 0, got -1$"):
        sc.validate()
    with pytest.raises(ValueError, match=r"^servo.lambda: must be a finite number > 0, got -1$"):
        halleyvs.run_servo(sc, "C", iterations=3)
    sc = halleyvs.paper_scenario()
    sc.target_points = [[0, 0, 0], [0.06, 0, 0]]
    with pytest.raises(ValueError, match=r"^target.points: needs at least 3 points, got 2$"):
        halleyvs.run_servo(sc)
    sc = halleyvs.paper_scenario()
    with pytest.raises(ValueError, match=r"^hvs::makeController: unknown controller 'X' \(expected D, C, M, G, N, K, Ks, Ki, DLS, LM, KDLS, KiDLS, Reach, PBVS\)$"):
        halleyvs.run_servo(sc, "X", iterations=3)
    with pytest.raises(ValueError, match=r"^noise_px: must be a finite number >= 0, got nan$"):
        halleyvs.run_servo(sc, "C", noise_px=math.nan)
    with pytest.raises(ValueError, match=r"^iterations: must be an integer >= 1, got 0$"):
        halleyvs.run_servo(sc, "C", iterations=0)
    with pytest.raises(ValueError, match=r"^depth: unknown depth mode 'guess'"):
        halleyvs.run_servo(sc, "C", depth="guess")
    with pytest.raises(ValueError, match=r"none.json: cannot read the scenario file$"):
        halleyvs.load_scenario(str(tmp_path / "none.json"))
    (tmp_path / "bad.json").write_text('{"servo": {"lamda": 0.5}}')
    with pytest.raises(ValueError, match=r"bad.json: unknown key 'servo.lamda' \(known keys of servo: lambda, lambda1,"):
        halleyvs.load_scenario(str(tmp_path / "bad.json"))
    with pytest.raises(ValueError, match=r"^radii_mm: each radius must be a finite number >= 0, got -1$"):
        halleyvs.run_sweep(sc, laws=["C"], radii_mm=[-1.0], iterations=3)
    with pytest.raises(ValueError, match=r"^poses: must be an integer in \[1, 1000000\], got 0$"):
        halleyvs.run_sweep(sc, laws=["C"], poses=0, iterations=3)
    with pytest.raises(ValueError, match=r"^laws: law 'C' given twice$"):
        halleyvs.run_sweep(sc, laws=["C", "C"], iterations=3)
    with pytest.raises(ValueError, match=r"^shard: expected i/n with 1 <= i <= n, got '3/2'"):
        halleyvs.run_sweep(sc, laws=["C"], shard="3/2", iterations=3)


CTRL_C_CHILD = """
import sys, threading, time, halleyvs
sc = halleyvs.paper_scenario()
t0 = time.perf_counter()
halleyvs.run_servo(sc, 'D', iterations=2000)
per_iteration = (time.perf_counter() - t0) / 2000
# The main thread keeps the GIL until run_servo releases it for the run: the announcing thread can only print then.
sys.setswitchinterval(1000.0)
phase = 'before'
def announce():
    while phase != 'running':
        time.sleep(0.001)
    print('running', per_iteration, flush=True)
threading.Thread(target=announce, daemon=True).start()
phase = 'running'
t1 = time.perf_counter()
try:
    halleyvs.run_servo(sc, 'D', iterations=10**6)
    print('completed', flush=True)
except KeyboardInterrupt:
    print('interrupted', time.perf_counter() - t1, flush=True)
    raise
"""


def test_ctrl_c_interrupts_a_run():
    """SIGINT during run_servo raises KeyboardInterrupt at the next check (every 100 rows), not after the run.

    Waits on the child's state, not on time: the child announces itself from a second thread that can only run once
    run_servo has released the GIL for the run, so the signal comes inside the run on any machine. That the run was
    cut short is a ratio measured in the child: the interrupted call took less than half of what 10^6 iterations
    take at the speed of its own 2000-iteration run a moment before (the whole run is 500 times that).
    """
    import signal
    import subprocess
    import sys

    child = subprocess.Popen([sys.executable, "-c", CTRL_C_CHILD], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
    line = child.stdout.readline().split()
    assert line and line[0] == "running", line
    per_iteration = float(line[1])
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=600)  # a guard against a hang, not a timing: the run alone takes 20-30 s
    assert child.returncode != 0 and "KeyboardInterrupt" in err, err
    words = out.split()
    assert words and words[0] == "interrupted", out
    assert float(words[1]) < 0.5 * 10**6 * per_iteration, (out, per_iteration)
