"""The pose filter and the Cramer-Rao bound from Python: the filter recovers a pose from exact projections and
tracks it through exact motion; information_bound equals sigma^2 / N (L^T L)^+ over the kept singular values of L,
computed here with numpy."""
import numpy as np

import halleyvs
from test_features import camera_motion
from test_servo import pose, project, rotation

TARGET = np.array([[0, 0, 0], [0.06, 0, 0], [0, 0.06, 0]])


def test_filter_recovers_and_tracks_the_pose():
    cMo = pose([0.01, 0.02, 0.55], rotation([1, 0.5, 0.2], 0.15))
    f = halleyvs.ThreePointPoseEstimator(TARGET)
    assert not f.initialized
    prior = pose([0.0, 0.0, 0.5])
    est = f.initialize(project(cMo, TARGET)[:, :2], prior)
    assert f.initialized and est.shape == (4, 4)
    np.testing.assert_allclose(est, cMo, atol=1e-9)
    np.testing.assert_allclose(f.depths, project(cMo, TARGET)[:, 2], atol=1e-9)
    C = f.covariance
    assert C.shape == (6, 6)
    np.testing.assert_allclose(C, C.T, atol=1e-18)
    assert np.all(np.linalg.eigvalsh(C) > 0)
    v = np.array([0.01, -0.005, 0.002, 0.01, 0.0, -0.02])
    for _ in range(20):
        R, p = camera_motion(v, 0.04)
        cMo = np.linalg.inv(pose(p, R)) @ cMo
        f.update(v, 0.04, project(cMo, TARGET)[:, :2])
    np.testing.assert_allclose(f.cMo, cMo, atol=1e-8)
    assert f.last_update["residual_rms"] < 1e-10 and f.last_update["iterations"] >= 1
    # Frames at rest, (F, N, 2): their mean is processed as one frame.
    g = halleyvs.ThreePointPoseEstimator(TARGET)
    frames = np.repeat(project(cMo, TARGET)[None, :, :2], 5, axis=0)
    np.testing.assert_allclose(g.initialize(frames, prior), cMo, atol=1e-9)
    assert set(g.init_info) == {"p3p_solutions", "candidates", "consistent", "from_prior", "residual_rms",
                                "prior_distance"}


def numpy_bound(L, sigma, frames, thr):
    U, S, Vt = np.linalg.svd(L, full_matrices=False)
    keep = S > thr * S[0]
    C = sigma**2 / frames * (Vt[keep].T / S[keep] ** 2) @ Vt[keep]
    return C, 1000 * np.sqrt(np.trace(C[:3, :3])), np.degrees(np.sqrt(np.trace(C[3:, 3:]))), int(keep.sum())


def test_information_bound_is_the_pseudo_inverse_of_the_information():
    sc = halleyvs.paper_scenario()
    for cMo in [sc.desired_pose.matrix(), sc.initial_pose.matrix(), pose([0.03, 0, 0.4], rotation([0, 1, 0], 0.2))]:
        _, L, _ = halleyvs.stack_point_features(project(cMo, sc.target_points))
        b = halleyvs.information_bound(L, 0.1 / 800, 25)
        C, t_mm, r_deg, rank = numpy_bound(L, 0.1 / 800, 25, 1e-4)
        assert b.rank == rank
        np.testing.assert_allclose(b.covariance, C, rtol=1e-9, atol=1e-9 * np.max(np.abs(C)))
        assert abs(b.t_mm - t_mm) <= 1e-9 * t_mm and abs(b.r_deg - r_deg) <= 1e-9 * r_deg
        s = halleyvs.information_bound(sc, cMo, 0.1, 25)
        assert s.rank == b.rank and abs(s.t_mm - b.t_mm) <= 1e-12 * b.t_mm
    # At the singular goal the image sees 5 directions at first order.
    _, L, _ = halleyvs.stack_point_features(project(sc.desired_pose.matrix(), sc.target_points))
    assert halleyvs.information_bound(L, 0.1 / 800, 25).rank == 5
