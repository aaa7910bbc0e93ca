"""The package's edges (issue 30): a value at the end of its range raises the package's ValueError naming it (never
pybind11's TypeError nor ViSP's RuntimeError, never a silent inf, never minutes of work); the files it writes and
reads are the C++ library's (hvs::OutputFile, hvs::readFileBounded): a link keeps being a link, a FIFO or a device
is written directly, an endless input fails at once naming its bound."""
import os
import stat
import threading

import numpy as np
import pytest

import halleyvs


def square(n=4):
    t = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    return np.column_stack([0.1 * np.cos(t), 0.1 * np.sin(t), np.zeros(n)])


def test_set_target_refuses_more_points_than_its_bound():
    task = halleyvs.ReachTask()
    rng = np.random.default_rng(3)
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::setTarget: at most 1000 points \(the work of one frame\), "
                                         r"got 1000000$"):
        task.set_target(rng.uniform(-1.0, 1.0, (1000000, 3)))
    task.set_target(rng.uniform(-1.0, 1.0, (1000, 3)))  # the bound itself is a target


def test_pose_estimator_refuses_more_points_than_its_bound():
    rng = np.random.default_rng(4)
    with pytest.raises(ValueError, match=r"^hvs::ThreePointPoseEstimator::ThreePointPoseEstimator: at most 1000 "
                                         r"target points \(the work of one frame\), got 1000000$"):
        halleyvs.ThreePointPoseEstimator(rng.uniform(-1.0, 1.0, (1000000, 3)))


@pytest.mark.parametrize("px, py", [(0.0, 800.0), (800.0, 0.0), (1e-7, 800.0), (-800.0, 800.0), (float("nan"), 800.0)])
def test_camera_parameters_zero_is_a_value_error_as_negative_is(px, py):
    task = halleyvs.ReachTask()
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::setCameraParameters: px and py must be finite and > 0"):
        task.set_camera_parameters(px, py, 320.0, 240.0)
    task.set_camera_parameters(800.0, 800.0, 320.0, 240.0)


@pytest.mark.parametrize("args, who", [
    ((1e308, 0.1, 1.0), "pointInteractionMatrix"),  # 1 + x^2 overflows
    ((0.1, 1e308, 1.0), "pointInteractionMatrix"),
    ((0.1, 0.1, 1e-200), "pointHessianX"),  # 1/Z^2 overflows, 1/Z does not
    ((1e150, 0.1, 1.0), "pointHessianX"),  # x^2 is finite, 2 x (1 + x^2) is not
    ((0.1, 1e150, 1.0), "pointHessianY"),
])
def test_a_result_that_is_not_finite_is_a_value_error(args, who):
    f = {"pointInteractionMatrix": halleyvs.point_interaction_matrix, "pointHessianX": halleyvs.point_hessian_x,
         "pointHessianY": halleyvs.point_hessian_y}[who]
    with pytest.raises(ValueError, match=r"^hvs::%s: the result is not finite \(x, y or 1/Z too large for double "
                                         r"precision\): x = " % who):
        f(*args)
    with pytest.raises(ValueError, match=r"^hvs::stackPointFeatures: point 1: the result is not finite"):
        halleyvs.stack_point_features([[0.1, 0.1, 1.0], list(args)])


def test_finite_results_at_large_inputs_are_kept():
    # The closed form (paper eq. 15-16) where no entry overflows: x = 1e150 has x^2 = 1e300.
    x, y, Z = 1e150, 0.5, 2.0
    L = halleyvs.point_interaction_matrix(x, y, Z)
    assert L[0, 4] == -(1.0 + x * x) and L[0, 3] == x * y and L[1, 5] == -x and L[0, 2] == x / Z
    H = halleyvs.point_hessian_x(0.1, 0.2, 1e-100)  # 1/Z^2 = 1e200
    assert np.isfinite(H).all() and H[0, 2] == -(1.0 / 1e-100) ** 2


@pytest.mark.parametrize("value", [-1, 2**64, -2**70])
def test_a_seed_out_of_range_is_a_value_error_naming_it(value):
    sc = halleyvs.paper_scenario()
    message = r"seed: must be an integer in \[0, 2\^64\), got %d$" % value
    with pytest.raises(ValueError, match="^" + message):
        halleyvs.run_servo(sc, "Ki", iterations=1, seed=value)
    with pytest.raises(ValueError, match="^" + message):
        halleyvs.run_sweep(sc, laws=["Ki"], poses=1, iterations=1, seed=value)
    with pytest.raises(ValueError, match="^NoiseSpec." + message):
        sc.noise.seed = value
    sc.noise.seed = 2**64 - 1  # the range's ends are seeds
    assert sc.noise.seed == 2**64 - 1
    assert halleyvs.run_servo(sc, "Ki", iterations=1, seed=0).summary.iterations == 1


@pytest.mark.parametrize("obj, name, bits", [
    (halleyvs.ServoSpec, "iterations", 32), (halleyvs.ServoSpec, "rest_frames", 32),
    (halleyvs.CameraSpec, "width", 32), (halleyvs.ImageSpec, "desired_frames", 32),
    (halleyvs.CircleSpec, "contour_points", 32), (halleyvs.ReachSpec, "teach_iterations", 32),
    (halleyvs.PoseEstimatorParams, "seed", 32), (halleyvs.PoseEstimatorParams, "init_samples", 32),
    (halleyvs.ReachParams, "dwell_max", 32), (halleyvs.ReachParams, "hold", 32),
])
def test_every_unsigned_field_refuses_a_negative_int_with_a_value_error(obj, name, bits):
    o = obj()
    kept = getattr(o, name)
    for value in (-1, 2**bits):
        with pytest.raises(ValueError, match=r"^%s\.%s: must be an integer in \[0, 2\^%d\), got %d$" %
                           (obj.__name__, name, bits, value)):
            setattr(o, name, value)
    assert getattr(o, name) == kept
    setattr(o, name, 2**bits - 1)
    assert getattr(o, name) == 2**bits - 1
    with pytest.raises(TypeError):  # not an integer at all: the wrong type, as Python says
        setattr(o, name, 1.5)


def goal():
    return np.array([[1, 0, 0, 0.01], [0, 1, 0, -0.02], [0, 0, 1, 0.5], [0, 0, 0, 1]], float), np.eye(6) * 1e-6


def test_save_taught_goal_frames_out_of_range(tmp_path):
    cdMo, cov = goal()
    for frames in (-1, 2**31):
        with pytest.raises(ValueError, match=r"^frames: must be an integer in \[0, 2\^31\), got %d$" % frames):
            halleyvs.save_taught_goal(str(tmp_path / "goal.json"), cdMo, cov, frames)
    assert list(tmp_path.iterdir()) == []


def test_save_taught_goal_through_a_link_keeps_the_link(tmp_path):
    cdMo, cov = goal()
    target = tmp_path / "real" / "goal.json"
    target.parent.mkdir()
    target.write_text("earlier")
    link = tmp_path / "link.json"
    link.symlink_to(os.path.relpath(target, tmp_path))
    halleyvs.save_taught_goal(str(link), cdMo, cov, 7)
    assert link.is_symlink() and target.is_file()
    back = halleyvs.load_taught_goal(str(target))
    assert np.array_equal(back[0], cdMo) and np.array_equal(back[1], cov) and back[2] == 7
    dangling = tmp_path / "dangling.json"
    dangling.symlink_to("made-by-the-write.json")
    halleyvs.save_taught_goal(str(dangling), cdMo, cov, 7)
    assert dangling.is_symlink() and (tmp_path / "made-by-the-write.json").read_text() == target.read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dangling.json", "link.json", "made-by-the-write.json",
                                                          "real"]


def test_save_taught_goal_into_a_fifo_writes_it_directly(tmp_path):
    cdMo, cov = goal()
    reference = tmp_path / "reference.json"
    halleyvs.save_taught_goal(str(reference), cdMo, cov, 3)
    fifo = tmp_path / "goal.fifo"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(open(fifo, "rb").read()))
    reader.start()
    halleyvs.save_taught_goal(str(fifo), cdMo, cov, 3)
    reader.join()
    assert got == [reference.read_bytes()]
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["goal.fifo", "reference.json"]


def test_save_taught_goal_into_a_device(tmp_path):
    if os.geteuid() != 0:
        pytest.skip("mknod needs root")
    cdMo, cov = goal()
    null = tmp_path / "null"
    os.mknod(null, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    halleyvs.save_taught_goal(str(null), cdMo, cov, 3)
    assert stat.S_ISCHR(os.lstat(null).st_mode)
    full = tmp_path / "full"
    os.mknod(full, 0o666 | stat.S_IFCHR, os.makedev(1, 7))
    with pytest.raises(ValueError, match=r"^hvs::saveTaughtGoal: .*/full: write failed \(No space left on device\)$"):
        halleyvs.save_taught_goal(str(full), cdMo, cov, 3)
    assert stat.S_ISCHR(os.lstat(full).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["full", "null"]


def test_an_endless_input_fails_at_once():
    if not os.path.exists("/dev/zero"):
        pytest.skip("no /dev/zero")
    # A NUL byte is never in a text file: the reader stops at the first one.
    with pytest.raises(ValueError, match=r"^/dev/zero: the scenario file is not text: a NUL byte at byte 1 \(at most "
                                         r"4194304 bytes of text are read\)$"):
        halleyvs.load_scenario("/dev/zero")
    with pytest.raises(ValueError, match=r"^/dev/urandom: the scenario file is not text: a NUL byte at byte \d+ "):
        halleyvs.load_scenario("/dev/urandom")  # a NUL in its first 64 KiB but with a probability of e^-256
    with pytest.raises(ValueError, match=r"^hvs::loadTaughtGoal: /dev/zero: the taught goal is not text: a NUL byte "
                                         r"at byte 1 \(at most 65536 bytes of text are read\)$"):
        halleyvs.load_taught_goal("/dev/zero")


def test_an_endless_text_fails_at_its_bound(tmp_path):
    fifo = tmp_path / "endless.fifo"
    os.mkfifo(fifo)

    def endless():
        try:
            with open(fifo, "wb") as f:
                while True:
                    f.write(b" " * 65536)
        except BrokenPipeError:
            pass

    writer = threading.Thread(target=endless)
    writer.start()
    with pytest.raises(ValueError, match=r"endless.fifo: the scenario file is longer than its bound, 4194304 bytes$"):
        halleyvs.load_scenario(str(fifo))
    writer.join()
