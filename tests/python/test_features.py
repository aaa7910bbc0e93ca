"""Point features from Python against independent references written here with numpy: the closed form of the
interaction matrix (paper eq. 15-16), first differences of the true point motion for L and central second differences
of it (Richardson-extrapolated) for the Hessians, defined by x'' = L_x v' + v^T H_x v (eq. 17)."""
import numpy as np
import pytest

import halleyvs

RNG_SEED = 20261217


def random_points(n, rng):
    """n points (x, y, Z): x, y in [-0.5, 0.5], Z in [0.2, 2] m, as a servo sees them."""
    return np.column_stack([rng.uniform(-0.5, 0.5, n), rng.uniform(-0.5, 0.5, n), rng.uniform(0.2, 2.0, n)])


def closed_form_L(x, y, Z):
    """Eq. 15-16, typed from the paper."""
    return np.array([[-1 / Z, 0, x / Z, x * y, -(1 + x * x), y],
                     [0, -1 / Z, y / Z, 1 + y * y, -x * y, -x]])


def hat(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def camera_motion(v, t):
    """The camera's displacement (R, p) after moving with the constant twist v = (v, w) (camera frame) for t: the
    exponential of se(3), R = exp(t [w]), p = V(t w) t v."""
    w = t * np.asarray(v[3:])
    u = t * np.asarray(v[:3])
    th = np.linalg.norm(w)
    W = hat(w)
    if th < 1e-12:
        R = np.eye(3) + W + W @ W / 2
        V = np.eye(3) + W / 2 + W @ W / 6
    else:
        R = np.eye(3) + np.sin(th) / th * W + (1 - np.cos(th)) / th**2 * W @ W
        V = np.eye(3) + (1 - np.cos(th)) / th**2 * W + (th - np.sin(th)) / th**3 * W @ W
    return R, V @ u


def image_at(P, v, t):
    """(x, y) of the fixed scene point P (camera frame at t = 0) seen by the camera after t: P(t) = R^T (P - p)."""
    R, p = camera_motion(v, t)
    Q = R.T @ (P - p)
    return Q[:2] / Q[2]


def second_derivative(P, v, h):
    """d2(x, y)/dt2 at t = 0 by central second differences, Richardson-extrapolated from h and h/2 (error O(h^4))."""
    f0 = image_at(P, v, 0.0)

    def d2(k):
        return (image_at(P, v, k) - 2 * f0 + image_at(P, v, -k)) / k**2

    return (4 * d2(h / 2) - d2(h)) / 3


def test_interaction_matrix_is_the_closed_form():
    rng = np.random.default_rng(RNG_SEED)
    pts = np.vstack([random_points(1000, rng), [[0.0, 0.0, 0.5], [0.0, 0.0, 1.0]]])  # and exactly on the axis
    for x, y, Z in pts:
        L = halleyvs.point_interaction_matrix(x, y, Z)
        assert L.shape == (2, 6) and L.dtype == np.float64
        np.testing.assert_allclose(L, closed_form_L(x, y, Z), rtol=1e-15, atol=0)


def test_interaction_matrix_is_the_first_derivative_of_the_motion():
    rng = np.random.default_rng(RNG_SEED + 1)
    h = 1e-6  # central difference: truncation h^2 |x'''| / 6 ~ 1e-12, rounding eps |x| / h ~ 1e-10
    for x, y, Z in random_points(200, rng):
        P = Z * np.array([x, y, 1.0])
        v = rng.normal(size=6)
        fd = (image_at(P, v, h) - image_at(P, v, -h)) / (2 * h)
        np.testing.assert_allclose(halleyvs.point_interaction_matrix(x, y, Z) @ v, fd, rtol=0, atol=1e-8)


def test_hessians_are_the_second_derivative_of_the_motion():
    """v^T H v against second differences at random twists, and every entry through polarization at the basis
    twists: H_ij = (q(e_i + e_j) - q(e_i) - q(e_j)) / 2 with q(v) = d2x/dt2 under v."""
    rng = np.random.default_rng(RNG_SEED + 2)
    # The step, from the error against step on 30 points x 5 twists (this function at h = scale * Z): worst relative
    # error 4e-7 at scale 1e-2 (truncation), 1.9e-8 at 3e-3, 1.6e-8 at 1e-3, 1.4e-7 at 3e-4 (rounding). A wrong entry,
    # such as the paper's printed H_x(3,5), is off by 4x^2/Z, orders of magnitude above the tolerance.
    scale = 2e-3
    worst = 0.0
    for x, y, Z in np.vstack([random_points(100, rng), [[0.0, 0.0, 0.5]]]):
        P = Z * np.array([x, y, 1.0])
        h = scale * Z
        Hx, Hy = halleyvs.point_hessian_x(x, y, Z), halleyvs.point_hessian_y(x, y, Z)
        assert Hx.shape == (6, 6) and Hy.shape == (6, 6)
        np.testing.assert_array_equal(Hx, Hx.T)
        np.testing.assert_array_equal(Hy, Hy.T)
        for v in rng.normal(size=(5, 6)):
            fd = second_derivative(P, v, h)
            got = np.array([v @ Hx @ v, v @ Hy @ v])
            worst = max(worst, np.max(np.abs(got - fd) / (1 + np.abs(fd))))
        E = np.eye(6)
        q = {(i, j): second_derivative(P, E[i] + E[j], h) for i in range(6) for j in range(i, 6)}
        qi = {i: second_derivative(P, E[i], h) for i in range(6)}
        for i in range(6):
            for j in range(i, 6):
                ref = qi[i] if i == j else (q[i, j] - qi[i] - qi[j]) / 2
                worst = max(worst, abs(Hx[i, j] - ref[0]) / (1 + abs(ref[0])),
                            abs(Hy[i, j] - ref[1]) / (1 + abs(ref[1])))
    assert worst < 1e-7, worst


def test_paper_entry_35_of_Hx_is_a_typo():
    """H_x(3,5) (v_z, w_y; 1-based as in the paper) is -(1 + 4x^2)/(2Z), not the printed -(1 - 4x^2)/(2Z)."""
    x, y, Z = 0.3, -0.1, 0.7
    P = Z * np.array([x, y, 1.0])
    E = np.eye(6)
    h = 2e-3 * Z
    ref = (second_derivative(P, E[2] + E[4], h) - second_derivative(P, E[2], h) - second_derivative(P, E[4], h))[0] / 2
    got = halleyvs.point_hessian_x(x, y, Z)[2, 4]
    assert got == pytest.approx(-(1 + 4 * x * x) / (2 * Z), rel=1e-15)
    assert got == pytest.approx(ref, abs=1e-7)
    assert abs(-(1 - 4 * x * x) / (2 * Z) - ref) > 0.1  # the printed entry is not the motion's


def test_stack_is_the_points_in_order():
    rng = np.random.default_rng(RNG_SEED + 3)
    xyZ = random_points(4, rng)
    s, L, H = halleyvs.stack_point_features(xyZ)
    assert s.shape == (8,) and L.shape == (8, 6) and H.shape == (8, 6, 6)
    for i, (x, y, Z) in enumerate(xyZ):
        np.testing.assert_array_equal(s[2 * i:2 * i + 2], [x, y])
        np.testing.assert_array_equal(L[2 * i:2 * i + 2], halleyvs.point_interaction_matrix(x, y, Z))
        np.testing.assert_array_equal(H[2 * i], halleyvs.point_hessian_x(x, y, Z))
        np.testing.assert_array_equal(H[2 * i + 1], halleyvs.point_hessian_y(x, y, Z))
    # Any sequence of rows of 3 is taken, converted to float64.
    s2, _, _ = halleyvs.stack_point_features([[0, 0, 1], [1, 2, 3]])
    np.testing.assert_array_equal(s2, [0, 0, 1, 2])
