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
