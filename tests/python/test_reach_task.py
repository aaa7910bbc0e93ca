"""halleyvs.ReachTask in a loop written in Python (the camera moved here, under the exponential map in numpy) against
the simulation's Reach (run_servo(..., "Reach"), an adapter over the same C++ task fed by the simulator), and its bad
inputs with the C++ messages; apps/python/reach_loop.py converges (test_examples.py)."""
import math

import numpy as np
import pytest

import halleyvs
from test_features import camera_motion
from test_servo import pose


def configured(sc, sigma_px):
    """The task as the simulation's adapter configures it from a scenario (src/simulation/controllers/reach.cpp)."""
    cam = sc.camera
    params = halleyvs.ReachParams()
    params.odometry_error = sc.robot.odometry.scale_error  # the robot's specification; the plan's dwell depends on it
    params.focal_sigma = sc.reach.focal_sigma  # what the scenario tells its task of the camera (0: known exactly)
    task = halleyvs.ReachTask(params)
    task.set_target(sc.target_points)
    task.set_camera_parameters(cam.px, cam.py, cam.u0, cam.v0)
    task.set_image_noise(sigma_px)
    task.set_sampling_time(sc.servo.sampling_time)
    task.set_desired_pose(sc.desired_pose.matrix())
    task.set_velocity_limits([sc.saturation.max_translation] * 3 + [math.radians(sc.saturation.max_rotation_deg)] * 3)
    return task


def test_a_python_loop_gives_the_simulations_twists():
    """Noise-free (the adapter then gives the task 0.01 px): the Python loop projects the points exactly and moves the
    camera with its own exponential map, the simulation with ViSP's; the frames of rest, the trip to the waypoint and
    the dwell there (short: the task takes the exact frames for 0.01 px) are compared. (On the way back to the singular
    goal the filter's weak direction amplifies the two roundings 750 times more: 5.0e-10 of the largest component.)"""
    sc = halleyvs.paper_scenario()
    n = 700
    run = halleyvs.run_servo(sc, "Reach", noise_px=0.0, iterations=n)
    task = configured(sc, 0.01)
    cMo = sc.initial_pose.matrix()
    P = sc.target_points
    twists, stages, back = [], set(), None
    for k in range(n):
        Q = P @ cMo[:3, :3].T + cMo[:3, 3]
        v = task.compute_control_law_normalized(np.column_stack([Q[:, 0] / Q[:, 2], Q[:, 1] / Q[:, 2]]))
        twists.append(v)
        stages.add(task.stage)
        if task.stage == "to-goal" and back is None:
            back = k
        R, p = camera_motion(v, sc.servo.sampling_time)
        cMo = np.linalg.inv(pose(p, R)) @ cMo
    assert {"rest", "to-waypoint", "dwell", "to-goal"} <= stages, stages
    sim = np.column_stack([run.rows[c] for c in ["vx", "vy", "vz", "wx", "wy", "wz"]])
    assert run.summary.status == "converged" and len(sim) < n  # the simulation ends where the task reports reached
    twists, sim = np.array(twists)[:back], sim[:back]
    # Two implementations of the same motion (numpy's and ViSP's exponential map and projection) round differently:
    # the difference stays at the level of the rounding of the poses, amplified by the filter (6.6e-13 of the largest
    # component measured; the bound is 15 times that).
    scale = np.max(np.abs(sim))
    assert np.max(np.abs(twists - sim)) <= 1e-11 * scale, np.max(np.abs(twists - sim)) / scale
    assert task.frames == n and task.has_pose_estimate
    assert task.pose_estimate.shape == (4, 4) and task.pose_covariance.shape == (6, 6) and task.depths.shape == (3,)
    np.testing.assert_allclose(task.pose_estimate, cMo, atol=1e-6)


def test_reach_task_raises_the_cpp_messages():
    sc = halleyvs.paper_scenario()
    task = halleyvs.ReachTask()
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::computeControlLaw: no target: call setTarget\(\) first$"):
        task.compute_control_law_normalized(np.zeros((3, 2)))
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::setTarget: needs at least 3 points, got 2$"):
        task.set_target(sc.target_points[:2])
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::setTarget: points 1, 2 and 3 are collinear"):
        task.set_target([[0, 0, 0], [0.06, 0, 0], [0.12, 0, 0]])
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::setImageNoise: the noise must be a finite number > 0 \(px\), "
                                         r"got 0$"):
        task.set_image_noise(0.0)
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::setSamplingTime: .*got -0.04$"):
        task.set_sampling_time(-0.04)
    with pytest.raises(ValueError, match=r"^cdMo: expected shape \(4, 4\), got \(3, 4\)$"):
        task.set_desired_pose(np.eye(4)[:3])
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::getPoseEstimate: no estimate yet"):
        task.pose_estimate
    task = configured(sc, 0.1)
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::computeControlLaw: expected 3 points \(one per target "
                                         r"point\), got 2$"):
        task.compute_control_law(np.zeros((2, 2)))
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::computeControlLaw: centroid 2 is not finite, got \(nan, 1\) "
                                         r"px$"):
        task.compute_control_law([[320, 240], [math.nan, 1], [300, 200]])
    with pytest.raises(ValueError, match=r"^cogs: expected shape \(N, 2\), got \(3, 3\)$"):
        task.compute_control_law(np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"^v_max: expected shape \(6,\), got \(5,\)$"):
        task.set_velocity_limits(np.ones(5))
    task.compute_control_law([[320, 240], [416, 240], [320, 336]])
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::setSamplingTime: the task is under way \(frames so far: 1\); "
                                         r"call reset\(\) first$"):
        task.set_sampling_time(0.02)
    task.reset()
    task.set_sampling_time(0.02)


def test_a_goal_taught_in_a_python_loop_is_the_desired_pose(tmp_path):
    """teach_desired_pose() in a Python loop at the paper's singular goal, exact projections and exact motion: the
    learnt goal is the desired pose to 1e-6 mm; save_taught_goal() and load_taught_goal() give it back bit for bit;
    a broken file raises ValueError naming the path and the key."""
    sc = halleyvs.paper_scenario()
    cam, cdMo = sc.camera, sc.desired_pose.matrix()
    task = halleyvs.ReachTask()
    task.set_target(sc.target_points)
    task.set_camera_parameters(cam.px, cam.py, cam.u0, cam.v0)
    task.set_image_noise(0.1)
    rough = pose([0.01, -0.01, 0.01], np.eye(3)) @ cdMo  # 17 mm off: only picks among the P3P roots
    task.teach_desired_pose(rough)
    assert task.is_teaching
    cMo = cdMo.copy()
    for _ in range(20000):
        Q = sc.target_points @ cMo[:3, :3].T + cMo[:3, 3]
        v = task.compute_control_law_normalized(np.column_stack([Q[:, 0] / Q[:, 2], Q[:, 1] / Q[:, 2]]))
        if task.stage == "taught":
            break
        R, p = camera_motion(v, sc.servo.sampling_time)
        cMo = np.linalg.inv(pose(p, R)) @ cMo
    assert task.stage == "taught", task.stage
    goal, cov, frames = task.taught_goal
    assert np.linalg.norm(goal[:3, 3] - cdMo[:3, 3]) < 1e-9 and np.abs(goal[:3, :3] - cdMo[:3, :3]).max() < 1e-9
    assert cov.shape == (6, 6) and frames == 500
    path = str(tmp_path / "goal.json")
    halleyvs.save_taught_goal(path, goal, cov, frames)
    back, back_cov, back_frames = halleyvs.load_taught_goal(path)
    assert np.array_equal(back, goal) and np.array_equal(back_cov, cov) and back_frames == frames
    with open(path, "w") as f:
        f.write('{"cdMo": {"type_id": "opencv-matrix", "rows": 3, "cols": 3, "dt": "d", "data": [1,0,0,0,1,0,0,0,1]}}')
    with pytest.raises(ValueError, match=r"^hvs::loadTaughtGoal: .*goal.json: key 'cdMo' must be 4 x 4, got 3 x 3$"):
        halleyvs.load_taught_goal(path)


def test_the_measured_pose_is_taken_positional_or_keyword():
    """compute_control_law(cogs, fMc) with fMc positional or keyword gives the same twists: a camera that stands still
    and reports the same pose each frame, in a base frame of its own; then a frame without fMc raises, naming the
    frames, until reset(). The declared dynamics and the monitor's settings are ReachParams fields."""
    sc = halleyvs.paper_scenario()
    cMo = sc.desired_pose.matrix()
    P = sc.target_points
    Q = P @ cMo[:3, :3].T + cMo[:3, 3]
    cogs = np.column_stack([320 + 800 * Q[:, 0] / Q[:, 2], 240 + 800 * Q[:, 1] / Q[:, 2]])
    fMc = pose([0.4, -0.1, 0.7], np.eye(3)) @ np.linalg.inv(cMo)
    a, b = configured(sc, 0.1), configured(sc, 0.1)
    for _ in range(30):
        np.testing.assert_array_equal(a.compute_control_law(cogs, fMc), b.compute_control_law(cogs, fMc=fMc))
    assert a.uses_measured_pose and b.uses_measured_pose and a.stage == b.stage
    with pytest.raises(ValueError, match=r"every later frame must give it too \(frame 31 did not\)"):
        a.compute_control_law(cogs)
    with pytest.raises(ValueError, match=r"^fMc: expected shape \(4, 4\), got \(3, 4\)$"):
        a.compute_control_law(cogs, fMc[:3])
    a.reset()
    assert not a.uses_measured_pose
    a.compute_control_law(cogs)
    c = a.consistency
    assert c["consistent"] and c["frames"] == 0 and c["flagged_at"] == 0
    p = halleyvs.ReachParams()
    p.latency_frames, p.time_constant, p.consistency_window, p.consistency_z = 2, 0.08, 25, 5.0
    assert halleyvs.ReachTask(p).params.latency_frames == 2
    p.time_constant = -1.0
    with pytest.raises(ValueError, match=r"time_constant must be a finite number >= 0, got -1$"):
        halleyvs.ReachTask(p)


def test_the_calibration_is_reported_and_its_parameters_checked():
    """ReachParams' calibration fields (C++ encoder_error, focal_sigma, time_offset_sigma, dynamics_error) with their
    defaults (issue 43: encoders of 0.5 %, an arm not calibrated); calibration, a dict: before the filter starts the priors, then with fMc the focal scale and the time
    offset in the filter's state (a camera at rest learns nothing of them: each stays at its prior); without fMc the
    stated focal sigma, not estimated. A bad value raises the C++ message naming it."""
    p = halleyvs.ReachParams()
    assert (p.encoder_error, p.focal_sigma, p.time_offset_sigma, p.time_jitter, p.dynamics_error) == (
        0.005, 0.01, 0.04, 0.002, 0.2)
    sc = halleyvs.paper_scenario()
    cMo = sc.desired_pose.matrix()
    P = sc.target_points
    Q = P @ cMo[:3, :3].T + cMo[:3, 3]
    cogs = np.column_stack([320 + 800 * Q[:, 0] / Q[:, 2], 240 + 800 * Q[:, 1] / Q[:, 2]])
    fMc = np.linalg.inv(cMo)
    task = halleyvs.ReachTask(p)
    task.set_target(P)
    task.set_camera_parameters(800, 800, 320, 240)
    task.set_desired_pose(cMo)
    assert task.calibration == {"focal_estimated": False, "focal_scale": 1.0, "focal_scale_sigma": 0.01,
                                "offset_estimated": False, "time_offset": 0.0, "time_offset_sigma": 0.0}
    for _ in range(30):
        task.compute_control_law(cogs, fMc)
    c = task.calibration
    assert c["focal_estimated"] and c["offset_estimated"]
    assert abs(c["focal_scale"] - 1.0) < 1e-6 and abs(c["focal_scale_sigma"] - 0.01) < 1e-4
    assert abs(c["time_offset"]) < 1e-9 and abs(c["time_offset_sigma"] - 0.04) < 1e-9
    blind = configured(sc, 0.1)
    for _ in range(30):
        blind.compute_control_law(cogs)
    assert not blind.calibration["focal_estimated"] and blind.calibration["focal_scale_sigma"] == 0.0
    p.focal_sigma = 0.7
    with pytest.raises(ValueError, match=r"focal_sigma must be in \[0, 0.5\] .*, got 0.7$"):
        halleyvs.ReachTask(p)


def test_set_target_takes_the_dots_radii_and_the_plan_is_the_tasks():
    """set_target(points, radii=...) gives the filter discs (C++ setTarget(points, radii)); the bad radii raise the C++
    messages; waypoint_plan is the waypoint the task goes to, every dot of the planned waypoint inside the image."""
    sc = halleyvs.paper_scenario()
    task = configured(sc, 0.5)
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::setTarget: expected 3 radii \(one per point\), got 2$"):
        task.set_target(sc.target_points, radii=[0.004, 0.004])
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::setTarget: radius 3 must be a finite number >= 0 \(m\), "
                                         r"got -1$"):
        task.set_target(sc.target_points, radii=[0.004, 0.004, -1.0])
    task.set_target(sc.target_points, radii=[0.00375] * 3)
    task.set_image_size(640, 480)
    plan = task.waypoint_plan
    assert plan["feasible"] and plan["largest_dot_px"] <= task.params.max_dot_px
    np.testing.assert_array_equal(plan["cwMo"], task.waypoint)
    Q = sc.target_points @ plan["cwMo"][:3, :3].T + plan["cwMo"][:3, 3]
    u, v = sc.camera.u0 + sc.camera.px * Q[:, 0] / Q[:, 2], sc.camera.v0 + sc.camera.py * Q[:, 1] / Q[:, 2]
    margin = task.params.image_margin_px
    assert np.all((u >= margin) & (u <= 639 - margin) & (v >= margin) & (v <= 479 - margin)), (u, v)
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::setImageSize: the image size must be at least 1 x 1 px, "
                                         r"got 640 x 0$"):
        task.set_image_size(640, 0)


def test_partial_frames_take_an_n_bool_array_as_in_cpp():
    """compute_control_law(cogs, visible[, fMc]) (C++ computeControlLaw(cogs, visible, fMc)): with every dot visible it
    gives the twists of compute_control_law(cogs) bit for bit, in each form (positional, keyword, a list of bools);
    a hidden dot's centroid (NaN) is never read: the twists with its true centroid; no dot seen: a zero twist and
    visibility['holding']; a wrong size or dtype raises ValueError naming it. The camera moves in numpy."""
    sc = halleyvs.paper_scenario()
    fMc0 = pose([0.4, -0.1, 0.7], np.eye(3))
    rng = np.random.default_rng(37)

    def frames(n, hide):
        """n frames of the moving camera (each task moved by its own twist), hide(k) the hidden dots of frame k."""
        tasks = [configured(sc, 0.1) for _ in range(6)]
        poses = [sc.initial_pose.matrix() for _ in tasks]
        out = []
        for k in range(n):
            noise = rng.normal(0.0, 0.1, (3, 2))
            visible = np.ones(3, bool)
            visible[list(hide(k))] = False
            twists = []
            for t, (task, cMo) in enumerate(zip(tasks, poses)):
                Q = sc.target_points @ cMo[:3, :3].T + cMo[:3, 3]
                cogs = np.column_stack([320 + 800 * Q[:, 0] / Q[:, 2], 240 + 800 * Q[:, 1] / Q[:, 2]]) + noise
                fMc = fMc0 @ np.linalg.inv(cMo)
                hidden_nan = cogs.copy()
                hidden_nan[~visible] = math.nan
                call = [lambda: task.compute_control_law(cogs, fMc),                          # the old call
                        lambda: task.compute_control_law(cogs, visible, fMc),                 # C++'s order
                        lambda: task.compute_control_law(cogs, visible=visible, fMc=fMc),     # keywords
                        lambda: task.compute_control_law(hidden_nan, fMc, visible=visible),   # NaN hidden
                        lambda: task.compute_control_law(hidden_nan, list(visible), fMc),     # a list of bools
                        lambda: task.compute_control_law(cogs, visible=visible, fMc=fMc)][t]
                twists.append(call())
                R, p = camera_motion(twists[-1], sc.servo.sampling_time)
                poses[t] = np.linalg.inv(pose(p, R)) @ cMo
            out.append((visible, twists, [task.visibility for task in tasks]))
        return out

    for visible, twists, _ in frames(60, lambda k: []):  # every dot seen: the old twists, bit for bit
        for v in twists[1:]:
            np.testing.assert_array_equal(v, twists[0])
    hidden = lambda k: [1] if 30 <= k < 40 else ([0, 1, 2] if 45 <= k < 50 else [])
    for k, (visible, twists, vis) in enumerate(frames(60, hidden)):  # tasks 1 to 5: partial frames
        for v in twists[2:]:
            np.testing.assert_array_equal(v, twists[1])
        assert vis[1]["visible"] == visible.sum() and vis[1]["holding"] == (not visible.any())
        if not visible.any():
            assert np.all(twists[1] == 0.0) and vis[1]["blind_frames"] == k - 44
    assert vis[1]["partial_frames"] == 15 and vis[1]["blind_total"] == 5 and vis[0]["partial_frames"] == 0

    task = configured(sc, 0.1)
    cogs = [[320, 240], [416, 240], [320, 336]]
    with pytest.raises(ValueError, match=r"^hvs::ReachTask::computeControlLaw: expected 3 visibility flags \(one per "
                                         r"target point\), got 2$"):
        task.compute_control_law(cogs, np.ones(2, bool))
    with pytest.raises(ValueError, match=r"^visible: expected an \(N,\) bool array, got shape \(3,\) of dtype float64$"):
        task.compute_control_law(cogs, visible=np.ones(3))
    with pytest.raises(ValueError, match=r"^visible: expected an \(N,\) bool array, got shape \(3, 1\) of dtype bool$"):
        task.compute_control_law_normalized(np.zeros((3, 2)), visible=np.ones((3, 1), bool))
    with pytest.raises(ValueError, match=r"visible and fMc each given twice"):
        task.compute_control_law(cogs, np.ones(3, bool), visible=np.ones(3, bool))
    assert task.frames == 0
    task.compute_control_law_normalized(np.array([[0.0, 0.0], [math.nan, 0.0], [0.0, 0.1]]), [True, False, True])
    assert task.frames == 1 and task.visibility["visible"] == 2 and task.consistency["dof"] == 0  # at rest: none yet
    assert halleyvs.ReachTask().dwell_frames == 0  # no target yet (the dwell counts dots per target point)


def test_a_python_loop_at_the_defaults_arrives_at_the_goal_without_claiming_it():
    """The user's loop with ReachParams at its defaults, an exact camera and no measured pose, each twist executed 0.5 %
    off per component, at 0.1 px (issue 43): told the focal length to 1 %, which no dwell can learn, the task says at
    the first frame that it cannot confirm the tolerance (can_confirm False, confirm_note naming focal_sigma), still
    goes to its estimate of the goal, within 1 mm and 0.1 deg of the truth, and ends 'arrived', never 'reached', its
    achieved_bound some 3 x 1 % of the 0.5 m depth. On a target and goal of this test: an isoceles triangle, 0.46 m."""
    P = np.array([[0.0, 0.0, 0.0], [0.07, 0.0, 0.0], [0.035, 0.08, 0.0]])
    cdMo = pose([0.0, 0.0, 0.46], camera_motion([0, 0, 0, 0.1, -0.08, 0.3], 1.0)[0])
    rng = np.random.default_rng(7)
    eps = 1 + 0.005 * rng.normal(0, 1, 6)
    task = halleyvs.ReachTask()
    task.set_target(P)
    task.set_camera_parameters(800, 800, 320, 240)
    task.set_image_noise(0.1)
    task.set_desired_pose(cdMo)
    R0, p0 = camera_motion([0.006, -0.005, 0.008, 0.012, -0.01, 0.009], 1.0)
    cMo = np.linalg.inv(pose(p0, R0)) @ cdMo
    stages, first = [], None
    for k in range(8000):
        Q = P @ cMo[:3, :3].T + cMo[:3, 3]
        cogs = np.column_stack([320 + 800 * Q[:, 0] / Q[:, 2], 240 + 800 * Q[:, 1] / Q[:, 2]])
        v = task.compute_control_law(cogs + rng.normal(0, 0.1, cogs.shape))
        if first is None:
            first = (task.can_confirm, task.confirm_note)
        if not stages or stages[-1] != task.stage:
            stages.append(task.stage)
        if task.stage in ("reached", "arrived", "unconfirmed"):
            break
        R, p = camera_motion(eps * v, 0.04)
        cMo = np.linalg.inv(pose(p, R)) @ cMo
    assert stages == ["rest", "to-waypoint", "dwell", "to-goal", "arrived"], stages
    assert first[0] is False and first[1].startswith("the focal length told to 1 % (focal_sigma), which cannot be "
                                                     "learnt without the measured pose, alone predicts the goal to ")
    assert not task.can_confirm
    assert task.stage_text.startswith("arrived (cannot confirm 1 mm, 0.1 deg at 3 sigma: the focal length told")
    cdMc = cdMo @ np.linalg.inv(cMo)
    angle = np.degrees(np.arccos(np.clip((np.trace(cdMc[:3, :3]) - 1) / 2, -1, 1)))
    assert 1000 * np.linalg.norm(cdMc[:3, 3]) <= 1.0 and angle <= 0.1
    t_mm, r_deg = task.achieved_bound
    assert 1.0 < t_mm < 3 * 0.01 * 460 + 1.5 and abs(t_mm - 3 * task.predicted_error[0]) < 1e-9
