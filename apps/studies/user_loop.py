"""A user's Python loop as written outside the project (issue 43): halleyvs.ReachTask at its defaults on an isoceles
scene the project's tests do not use (0.5 m). Modes: ideal (each twist executed exactly, no pose read, noise 0.5 px);
arm (3 frames of latency, a 0.1 s lag, the execution 0.5 % off, encoders reading each increment 0.5 % off per
component, the measured pose given; noise 0.1 px). key=value sets a ReachParams field (focal_sigma, encoder_error...).
Prints one line per seed and the counts (false reached: reported reached at some frame, outside 1 mm / 0.1 deg at
the end), with the median time to the end; the counts of docs/reach.md, "Defaults that describe a lab".

    PYTHONPATH=build/python /usr/bin/python3 apps/studies/user_loop.py MODE FIRST_SEED RUNS [key=value ...]
"""
import sys

import numpy as np

import halleyvs


def exp_se3(v, t):
    w, u = t * v[3:], t * v[:3]
    th, W = np.linalg.norm(w), np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    a, b = (np.sin(th) / th, (1 - np.cos(th)) / th**2) if th > 1e-12 else (1.0, 0.5)
    c = (th - np.sin(th)) / th**3 if th > 1e-12 else 1 / 6
    M = np.eye(4)
    M[:3, :3], M[:3, 3] = np.eye(3) + a * W + b * W @ W, (np.eye(3) + b * W + c * W @ W) @ u
    return M


def log_se3(M):
    R, p = M[:3, :3], M[:3, 3]
    th = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))
    if th < 1e-12:
        return np.concatenate([p, np.zeros(3)])
    W = (R - R.T) * th / (2 * np.sin(th))
    w = np.array([W[2, 1], W[0, 2], W[1, 0]])
    A = np.eye(3) - 0.5 * W + (1 / th**2) * (1 - (th * np.sin(th)) / (2 * (1 - np.cos(th)))) * W @ W
    return np.concatenate([A @ p, w])


def rot(rx, ry, rz):
    return exp_se3(np.array([0, 0, 0, rx, ry, rz]), 1.0)


mode, seed0, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
kv = dict(a.split("=") for a in sys.argv[4:])
points = np.array([[0, 0, 0], [0.08, 0, 0], [0.04, 0.09, 0]], float)  # isoceles
cdMo = rot(np.radians(-6), np.radians(8), np.radians(15))
cdMo[:3, 3] = [0, 0, 0.5]
px, py, u0, v0, dt = 800.0, 800.0, 320.0, 240.0, 0.04
sigma = 0.5 if mode == "ideal" else 0.1
counts = dict(runs=0, within1=0, within5=0, reached=0, false_reached=0, arrived=0, unconfirmed=0, other=0)
times = []
for seed in range(seed0, seed0 + n):
    rng = np.random.default_rng(seed)
    params = halleyvs.ReachParams()
    for k, v in kv.items():
        setattr(params, k, float(v))
    task = halleyvs.ReachTask(params)
    task.set_target(points)
    task.set_camera_parameters(px, py, u0, v0)
    task.set_image_noise(sigma)
    task.set_sampling_time(dt)
    task.set_desired_pose(cdMo)
    d = rng.normal(0, 1, 6)
    cMo = np.linalg.inv(exp_se3(np.concatenate([0.007 * d[:3], np.radians(0.6) * d[3:]]), 1.0)) @ cdMo
    eps = 1 + 0.005 * rng.normal(0, 1, 6) if mode == "arm" else np.ones(6)
    kappa = 1 + 0.005 * rng.normal(0, 1, 6)
    fMw = rot(0.3, -0.2, 0.5)
    fMw[:3, 3] = [0.5, 0.1, 0.6]
    fMc = fMw @ np.linalg.inv(cMo)
    queue = [np.zeros(6)] * (3 if mode == "arm" else 0)
    vel = np.zeros(6)
    stage, ever, f = None, False, 0
    for f in range(20000):
        Q = points @ cMo[:3, :3].T + cMo[:3, 3]
        cogs = np.column_stack([u0 + px * Q[:, 0] / Q[:, 2], v0 + py * Q[:, 1] / Q[:, 2]])
        cogs += rng.normal(0, sigma, cogs.shape)
        v = task.compute_control_law(cogs, fMc) if mode == "arm" else task.compute_control_law(cogs)
        stage = task.stage
        ever = ever or stage == "reached"
        if stage in ("reached", "arrived", "unconfirmed", "dwell-limit"):
            break
        queue.append(np.asarray(v))
        u = queue.pop(0) * eps
        before = cMo.copy()
        for s in range(20):
            h = dt / 20
            vel = u + np.exp(-h / 0.1) * (vel - u) if mode == "arm" else u
            cMo = np.linalg.inv(exp_se3(vel, h)) @ cMo
        xi = log_se3(before @ np.linalg.inv(cMo)) * kappa  # wMc_before^-1 wMc_after
        fMc = fMc @ exp_se3(xi, 1.0)
    cdMc = cdMo @ np.linalg.inv(cMo)
    t = 1000 * np.linalg.norm(cdMc[:3, 3])
    r = np.degrees(np.arccos(np.clip((np.trace(cdMc[:3, :3]) - 1) / 2, -1, 1)))
    in1 = t <= 1.0 and r <= 0.1
    counts["runs"] += 1
    counts["within1"] += in1
    counts["within5"] += t <= 5.0
    counts["reached"] += stage == "reached"
    counts["false_reached"] += ever and not in1
    counts["arrived"] += stage == "arrived"
    counts["unconfirmed"] += stage == "unconfirmed"
    counts["other"] += stage not in ("reached", "arrived", "unconfirmed")
    times.append(f * dt)
    print(f"seed {seed}: {stage} after {f} frames, {t:.3f} mm {r:.4f} deg")
print(mode, kv, counts, "median time %.1f s" % np.median(times))
