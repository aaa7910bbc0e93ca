"""halleyvs.Servo (hvs::Servo for points given as arrays) against the laws it runs, and in a loop written the way a
user would write one: the camera moved by the twist under the exponential map (numpy, here), the points re-projected,
the error brought to zero."""
import numpy as np

import halleyvs
from test_features import camera_motion

TARGET = np.array([[-0.05, -0.05, 0], [0.05, -0.05, 0], [0.05, 0.05, 0], [-0.05, 0.05, 0]])  # 4 points, 10 cm


def project(cMo, P):
    Q = P @ cMo[:3, :3].T + cMo[:3, 3]
    return np.column_stack([Q[:, 0] / Q[:, 2], Q[:, 1] / Q[:, 2], Q[:, 2]])


def pose(t, R=np.eye(3)):
    M = np.eye(4)
    M[:3, :3], M[:3, 3] = R, t
    return M


def rotation(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def test_servo_computes_the_law_it_runs():
    cur = project(pose([0.02, -0.01, 0.6], rotation([1, 2, 3], 0.1)), TARGET)
    des = project(pose([0, 0, 0.5]), TARGET)
    s, L, H = halleyvs.stack_point_features(cur)
    ss, Ls, Hs = halleyvs.stack_point_features(des)
    task = halleyvs.Servo()
    task.add_points(cur, des)
    # vpServo's defaults: law D, threshold 1e-6; a constant gain for the comparison.
    assert task.law == "D" and task.pseudo_inverse_threshold == 1e-6 and task.dimension == 8
    task.set_lambda(0.5)
    v = task.compute_control_law()
    ref = halleyvs.make_law("D", lambda_=0.5, svd_threshold=1e-6).compute(s, ss, L, Ls)
    np.testing.assert_allclose(v, ref.v, rtol=1e-15)
    np.testing.assert_array_equal(task.error, s - ss)
    for name in halleyvs.law_names():
        task.set_law(name, lambda_=0.7)
        v = task.compute_control_law()
        ref = halleyvs.make_law(name, lambda_=0.7).compute(s, ss, L, Ls, H, Hs)
        # The task reads L from vpFeaturePoint::interaction() (servo.h), ViSP's rounding of the same entries (an ulp
        # apart), and applies its gain to the law's unit-gain twist: rounding amplified by the control matrix's
        # condition number over the kept singular values.
        cond = ref.singular_values[0] / ref.singular_values[ref.rank - 1]
        assert np.max(np.abs(v - ref.v)) <= 10 * np.finfo(float).eps * cond * np.max(np.abs(ref.v)), name
        assert task.task_rank == ref.rank, name
        # Weyl: a perturbation dA moves each singular value by at most |dA|_2, a few ulps of the largest.
        sv = ref.singular_values
        assert np.max(np.abs(task.task_singular_values - sv)) <= 10 * np.finfo(float).eps * sv[0], name


def test_a_python_loop_converges():
    """ViSP's tutorial-ibvs-4pts loop with law Ki, the camera moved here; 150 iterations of 0.04 s at lambda 0.5."""
    cMo = pose([0.03, -0.02, 0.65], rotation([1, -1, 2], 0.2))
    des = project(pose([0, 0, 0.5]), TARGET)
    task = halleyvs.Servo()
    task.add_points(project(cMo, TARGET), des)
    task.set_law("Ki", lambda_=0.5)
    e0 = None
    for _ in range(150):
        task.set_points(project(cMo, TARGET))
        v = task.compute_control_law()
        e0 = np.linalg.norm(task.error) if e0 is None else e0
        R, p = camera_motion(v, 0.04)  # the camera moves by exp(0.04 v): cMo' = (cMc')^-1 cMo
        cMo = np.linalg.inv(pose(p, R)) @ cMo
    # An exponential decrease at rate lambda: |e| ~ e0 exp(-0.5 * 6 s) = 0.05 e0; Ki is faster than that here.
    assert np.linalg.norm(task.error) < 0.06 * e0, (np.linalg.norm(task.error), e0)
    assert task.task_rank == 6
