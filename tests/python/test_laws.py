"""The laws from Python: (1) against the C++ library on the same states, read from tests/python/law_reference
(every law, 20 seeded states, the paper's singular goal first): the same twist to 1e-15 relative, the same rank,
singular values and control matrix; (2) against numpy implementations of each law's equation (README's table),
written here independently, on states where the control matrix is far from the SVD threshold."""
import json
import subprocess

import numpy as np
import pytest

import halleyvs
from conftest import env_path


@pytest.fixture(scope="module")
def reference():
    out = subprocess.run([env_path("HVS_LAW_REFERENCE"), "20"], check=True, capture_output=True, text=True).stdout
    return [{k: (np.array(v) if k != "laws" else v) for k, v in st.items()} for st in json.loads(out)]


def relative(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), np.finfo(float).tiny)


def test_law_names_are_the_libraries():
    assert halleyvs.law_names() == ["D", "C", "M", "G", "N", "K", "Ks", "Ki", "DLS", "LM", "KDLS", "KiDLS"]


def test_every_law_equals_the_cpp_law(reference):
    assert len(reference) == 20
    for st in reference:
        for name in halleyvs.law_names():
            ref = st["laws"][name]
            r = halleyvs.make_law(name).compute(st["s"], st["s_star"], st["L"], st["L_star"], st["H"], st["H_star"])
            assert relative(r.v, ref["v"]) <= 1e-15, name
            assert r.rank == ref["rank"], name
            assert relative(r.singular_values, ref["singular_values"]) <= 1e-15, name
            assert relative(r.control_matrix, ref["control_matrix"]) <= 1e-15, name


# ---- numpy implementations of the equations (README, "The control laws") ----

def pinv(A, thr):
    """SVD pseudo-inverse, singular values <= thr * largest counted as zero (numpy's rcond is that rule)."""
    return np.linalg.pinv(A, rcond=thr)


def damped(A, mu):
    """A^#_mu = sum_i sigma_i / (sigma_i^2 + mu^2) v_i u_i^T."""
    U, S, Vt = np.linalg.svd(A, full_matrices=False)
    return Vt.T @ np.diag(S / (S**2 + mu**2)) @ U.T


def numpy_law(name, st, lam=0.5, lam1=1.0, thr=1e-4, mu=3e-3):
    s, ss, L, Ls, H, Hs = st["s"], st["s_star"], st["L"], st["L_star"], st["H"], st["H_star"]
    e = s - ss
    if name == "D":
        return -lam * pinv(Ls, thr) @ e
    if name == "C":
        return -lam * pinv(L, thr) @ e
    if name == "M":
        return -lam * pinv((L + Ls) / 2, thr) @ e
    if name == "G":
        return -lam * L.T @ e
    if name == "N":
        K1 = L.T @ L + np.einsum("kij,k->ij", H, e)
        return -lam * pinv(K1, thr) @ L.T @ e
    if name == "K":
        step = pinv(L, thr) @ e  # L^+ e; row i of the correction is (L^+ e)^T H_i
        return -lam * pinv(L - lam1 / 2 * np.einsum("j,kjl->kl", step, H), thr) @ e
    if name == "Ks":
        step = pinv(Ls, thr) @ e
        return -lam * pinv(Ls - lam1 / 2 * np.einsum("j,kjl->kl", step, Hs), thr) @ e
    if name == "Ki":
        rows = L / np.sum(L**2, axis=1, keepdims=True)  # L_i^+T = L_i / |L_i|^2
        return -lam * pinv(L - lam1 / 2 * np.einsum("k,kj,kjl->kl", e, rows, H), thr) @ e
    if name == "DLS":
        # L^T (L L^T + mu^2 I)^-1 e = (L^T L + mu^2 I)^-1 L^T e: the 6 x 6 form, better conditioned for k > 6.
        return -lam * np.linalg.solve(L.T @ L + mu**2 * np.eye(6), L.T @ e)
    if name == "LM":
        A = L.T @ L
        return -lam * pinv(A + mu * np.diag(np.diag(A)), thr) @ L.T @ e
    if name == "KDLS":
        w = damped(L, mu) @ e
        return -lam * damped(L - lam1 / 2 * np.einsum("j,kjl->kl", w, H), mu) @ e
    if name == "KiDLS":
        rows = L / (np.sum(L**2, axis=1, keepdims=True) + mu**2)
        return -lam * damped(L - lam1 / 2 * np.einsum("k,kj,kjl->kl", e, rows, H), mu) @ e
    raise AssertionError(name)


def well_separated(sv, thr=1e-4):
    """No singular value within a factor 10 of the threshold: the rank, hence v, does not hang on rounding."""
    sv = np.asarray(sv)
    r = sv / sv[0]
    return not np.any((r > thr / 10) & (r < thr * 10))


def test_every_law_equals_its_equation_in_numpy(reference):
    checked = {name: 0 for name in halleyvs.law_names()}
    worst = {}
    for st in reference:
        for name in halleyvs.law_names():
            r = halleyvs.make_law(name).compute(st["s"], st["s_star"], st["L"], st["L_star"], st["H"], st["H_star"])
            if not well_separated(r.singular_values):
                continue
            cond = r.singular_values[0] / r.singular_values[r.rank - 1]
            err = relative(r.v, numpy_law(name, st))
            worst[name] = max(worst.get(name, 0.0), err / cond)
            # Two computations of the same equation (Eigen's SVD in the library, LAPACK's through numpy, and other
            # orders of operations) agree to some eps times the condition number over the kept singular values: at
            # most 72 eps cond on these states (DLS), 14 times below the bound.
            assert err <= 1e3 * np.finfo(float).eps * cond, (name, err, cond)
            checked[name] += 1
    assert all(n >= 15 for n in checked.values()), checked


def test_laws_without_hessians_may_omit_them_and_the_others_raise_the_cpp_message(reference):
    st = reference[1]
    k = len(st["s"])
    for name in halleyvs.law_names():
        law = halleyvs.make_law(name)
        full = law.compute(st["s"], st["s_star"], st["L"], st["L_star"], st["H"], st["H_star"])
        if not law.uses_hessians:
            r = law.compute(st["s"], st["s_star"], st["L"], st["L_star"], H_star=st["H_star"])
            np.testing.assert_array_equal(r.v, full.v)
        else:
            with pytest.raises(ValueError, match=rf"^hvs::Law\w+: H has 0 Hessians, expected {k} \(one per feature"):
                law.compute(st["s"], st["s_star"], st["L"], st["L_star"])
    with pytest.raises(ValueError, match=rf"^hvs::LawKStar: H_star has 0 Hessians, expected {k}"):
        halleyvs.make_law("Ks").compute(st["s"], st["s_star"], st["L"], st["L_star"], st["H"])


def test_make_law_gains_reach_the_law(reference):
    st = reference[2]
    base = halleyvs.make_law("C").compute(st["s"], st["s_star"], st["L"], st["L_star"], st["H"], st["H_star"])
    fast = halleyvs.make_law("C", lambda_=1.0).compute(st["s"], st["s_star"], st["L"], st["L_star"])
    np.testing.assert_allclose(fast.v, 2 * base.v, rtol=1e-15)
    law = halleyvs.make_law("KiDLS", lambda_=0.3, lambda1=0.7, svd_threshold=1e-6, damping=1e-2)
    assert (law.name, law.lambda_, law.lambda1, law.svd_threshold, law.damping) == ("KiDLS", 0.3, 0.7, 1e-6, 1e-2)
    v = law.compute(st["s"], st["s_star"], st["L"], st["L_star"], st["H"], st["H_star"]).v
    np.testing.assert_allclose(v, numpy_law("KiDLS", st, lam=0.3, lam1=0.7, thr=1e-6, mu=1e-2), rtol=1e-10)


def test_every_function_and_method_has_a_docstring():
    """help() says what the C++ comment says: beyond pybind11's signature line, every public function, method and
    property has a text of its own."""
    missing = []
    for name in dir(halleyvs):
        obj = getattr(halleyvs, name)
        if name.startswith("_") or not callable(obj):
            continue
        members = [(name, obj)]
        if isinstance(obj, type):
            members += [(f"{name}.{m}", getattr(obj, m)) for m in vars(obj) if not m.startswith("_")]
        for label, member in members:
            doc = member.__doc__ or ""
            own = [line for line in doc.splitlines() if line.strip() and not line.startswith(label.split(".")[-1] + "(")]
            if not own:
                missing.append(label)
    assert not missing, missing
    assert "one of law_names()" in halleyvs.make_law.__doc__
