"""The sigma of docs/planner.md step 4 against the true smallest singular value (an SVD of
the task matrix A, independent of both implementations), on the singular scenarios and a
paper run, for the C runtime's log.

Contract: where the logged sigma >= epsilon it is a lower bound of the true sigma (up to
rounding: relative 1e-9) or the iterated estimate (an upper bound, within 1e-6 relative of
the truth here, the iteration having converged); below epsilon it is the iterated estimate.
The singular-region flag is (logged sigma < epsilon), and it agrees with (true sigma <
epsilon) except within 1e-6 relative of epsilon. Tolerances: 1e-9 covers the rounding of a
factor of cond <= 1e5 in double; 1e-6 the 8-sweep convergence on these paths.
"""
from __future__ import annotations

import numpy as np
import pytest

from symgen.planning import backends
from symgen.planning.scenario import load_scenario
from symgen.reference import planner_numpy as ref

CASES = ("singular-4.5-absolute", "singular-4.5-absolute-exact", "paper-4.1")


@pytest.fixture(scope="module")
def c_build(tmp_path_factory):
    return tmp_path_factory.mktemp("sigma_bound_c")


@pytest.mark.parametrize("name", CASES)
def test_logged_sigma_against_svd(c_build, name):
    sc = load_scenario(name)
    log = backends.run(sc, "c", build_dir=c_build)
    p = ref.Planner(sc)
    eps = sc.epsilon
    rows = np.flatnonzero(np.asarray(log["status"]) == 0)
    rows = rows[rows < len(log["t"]) - 1][:: max(1, len(rows) // 300)]
    bounded = 0
    for k in rows:
        assert p.eval_terms(log["quat"][k], log["theta"][k])
        A, _ = p.task(float(log["t"][k]))
        true = float(np.linalg.svd(A, compute_uv=False).min())
        s = float(log["sigma"][k])
        assert s <= true * (1 + 1e-6) + 1e-15, (name, k, s, true)
        if s >= eps:
            assert true >= eps * (1 - 1e-9), (name, k, s, true)
            bounded += s < true * (1 - 1e-6)
        if abs(true - eps) > 1e-6 * eps:
            assert int(log["singular"][k]) == int(true < eps), (name, k, s, true)
        assert int(log["singular"][k]) == int(s < eps)
    assert bounded > 0   # the bound was used (the sweeps skipped) on some rows


def _svd_matrix(U, s, V):
    return (U * s) @ V.T


@pytest.mark.parametrize("lam", [0.0, 0.01])
def test_estimate_within_its_guarantee_whatever_the_singular_vectors(lam):
    """docs/planner.md step 4: mu_min <= mu <= m mu_min (mu = sigma^2 + lambda_c^2) for any A,
    in the reference as in the C kernel (runtime_c/tests/test_dls.c): the smallest left
    singular vector orthogonal to [1..1] (where the fixed start [1..1]/sqrt(m) reported the
    next singular value, 4x the true one), and random singular vectors. epsilon = inf: the
    sweeps always run. Tolerance 1e-9 relative: rounding at cond <= 1e3."""
    rng = np.random.default_rng(5)
    s_adv = np.array([1.0, 1.0, 1.0, 1.0, 2e-2, 5e-3])
    cases = []
    for a in range(5):
        U = np.eye(6)
        U[:, [0, 5]] = 0.0
        U[[a, a + 1], 0] = np.sqrt(0.5)
        U[[a, a + 1], 5] = [np.sqrt(0.5), -np.sqrt(0.5)]
        others = [i for i in range(6) if i not in (a, a + 1)]
        for col, i in zip(range(1, 5), others):
            U[:, col] = np.eye(6)[i]
        assert np.allclose(U.T @ U, np.eye(6)) and abs(U[:, 5].sum()) < 1e-15
        cases.append(_svd_matrix(U, s_adv, np.linalg.qr(rng.standard_normal((7, 7)))[0][:, :6]))
    for _ in range(60):
        s = 10.0 ** -rng.uniform(0, 3, 6)
        U = np.linalg.qr(rng.standard_normal((6, 6)))[0]
        V = np.linalg.qr(rng.standard_normal((7, 7)))[0][:, :6]
        cases.append(_svd_matrix(U, s, V))
    for A in cases:
        smin = float(np.linalg.svd(A, compute_uv=False).min())
        L = ref.qr_factor(A, lam)
        sigma = ref.sigma_estimate(L, lam * lam)
        mu, mu_min = sigma * sigma + lam * lam, smin * smin + lam * lam
        assert mu_min * (1 - 1e-9) <= mu <= 6 * mu_min * (1 + 1e-9), (smin, sigma, lam)
    # the audit's matrix: found now (the fixed start gave 0.02)
    A = cases[0]
    assert ref.sigma_estimate(ref.qr_factor(A, 0.0), 0.0) <= 5e-3 * np.sqrt(6)
