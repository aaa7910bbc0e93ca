#!/usr/bin/python3
"""Reach in a Python loop: halleyvs.ReachTask brings the camera to the paper's singular goal, where no law driven by
the image error can (README, "Reaching the singular goal"). The loop is the user's: it moves the camera (the
exponential map, numpy), projects the three points and adds its own Gaussian noise to the centroids (pixels).

    PYTHONPATH=build/python /usr/bin/python3 apps/python/reach_loop.py [--seed S] [--noise-px 0.1] [--iterations N]

prints the frame at which each stage starts and the final pose error. The loop ends when the task reports the goal
reached (its covariance within the tolerance), or arrived (at its estimate of the goal, when what it is told cannot
confirm the tolerance: its stage text says why and what it promises), or unconfirmed, or after N frames (default
40000).
"""
import argparse

import numpy as np

import halleyvs

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--noise-px", type=float, default=0.1)
parser.add_argument("--iterations", type=int, default=40000)
args = parser.parse_args()

sc = halleyvs.paper_scenario()  # the scene: three points, the singular goal cdMo, the initial pose p_i, the camera
cam, dt, points = sc.camera, sc.servo.sampling_time, sc.target_points
params = halleyvs.ReachParams()
params.focal_sigma = 0.0  # the camera is the simulated one exactly (a lab's: keep the 1 % default and give fMc)
task = halleyvs.ReachTask(params)
task.set_target(points)
task.set_camera_parameters(cam.px, cam.py, cam.u0, cam.v0)
task.set_image_noise(args.noise_px)
task.set_sampling_time(dt)
task.set_desired_pose(sc.desired_pose.matrix())


def exp_se3(v, t):
    """The camera's displacement (4 x 4) after moving with the twist v (camera frame) for t."""
    w, u = t * v[3:], t * v[:3]
    th, W = np.linalg.norm(w), np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    a, b = (np.sin(th) / th, (1 - np.cos(th)) / th**2) if th > 1e-12 else (1.0, 0.5)
    c = (th - np.sin(th)) / th**3 if th > 1e-12 else 1 / 6
    M = np.eye(4)
    M[:3, :3], M[:3, 3] = np.eye(3) + a * W + b * W @ W, (np.eye(3) + b * W + c * W @ W) @ u
    return M


rng = np.random.default_rng(args.seed)
cMo, stage, frames = sc.initial_pose.matrix(), None, 0
for k in range(args.iterations):
    Q = points @ cMo[:3, :3].T + cMo[:3, 3]  # the points in the camera frame
    cogs = np.column_stack([cam.u0 + cam.px * Q[:, 0] / Q[:, 2], cam.v0 + cam.py * Q[:, 1] / Q[:, 2]])
    v = task.compute_control_law(cogs + rng.normal(0.0, args.noise_px, cogs.shape))
    frames = k + 1
    if task.stage != stage:
        stage = task.stage
        print(f"frame {k}: {task.stage_text}")
    if stage in ("reached", "arrived", "dwell-limit", "unconfirmed"):
        break
    cMo = np.linalg.inv(exp_se3(v, dt)) @ cMo  # the robot moves the camera by exp(v dt)
cdMc = sc.desired_pose.matrix() @ np.linalg.inv(cMo)
angle = np.degrees(np.arccos(np.clip((np.trace(cdMc[:3, :3]) - 1) / 2, -1, 1)))
print(f"after {frames} frames: {1000 * np.linalg.norm(cdMc[:3, 3]):.3f} mm and {angle:.4f} deg from the goal")
