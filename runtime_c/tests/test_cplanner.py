"""The ctypes bridge (symgen/cplanner.py) on the toy model of runtime_c/tests/toy_model.c.

The C planner is compared, over whole runs, with a straightforward numpy implementation of
docs/planner.md written in this file for the same toy model: every mode, damping and
integrator must agree to 1e-12. When generated/xu2008/ exists, a paper-size run of the
generated model is checked too. Run: python -m pytest runtime_c/tests/test_cplanner.py
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from symgen import cplanner

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
TOY = HERE / "toy_model.c"


@pytest.fixture(scope="module")
def toy_lib(tmp_path_factory):
    return cplanner.build_shared_library(None, tmp_path_factory.mktemp("toy"), extra_sources=[TOY])


@pytest.fixture(scope="module")
def toy_lib_float(tmp_path_factory):
    return cplanner.build_shared_library(None, tmp_path_factory.mktemp("toyf"), "float",
                                         extra_sources=[TOY])


# ---------------------------------------------------------------------------- numpy reference

HS = np.diag([3.0, 2.8, 3.2])
H = np.array([[0.2, 0, 0, 1.0, 0.1, 0], [0, 0.2, 0, 0, 1.0, 0.1], [0, 0, 0.2, 0.1, 0, 1.0]])
JLM_W = -H / np.diag(HS)[:, None]
RATE = 5.0
LIMIT = 10.0


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])


def rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def toy_terms(theta):
    a, b, g = theta[3], theta[4], theta[5]
    p_e = np.array([0.8 + theta[0] + 0.1 * theta[3], 0.1 + theta[1] + 0.1 * theta[4],
                    0.5 + theta[2] + 0.1 * theta[5]])
    R_e = rz(a) @ ry(b) @ rx(g)
    Jg = np.zeros((6, 6))
    Jg[:3, :3] = np.eye(3)
    Jg[:3, 3:] = 0.1 * np.eye(3)
    Jg[3:, 3] = [0, 0, 1.0]
    Jg[3:, 4] = [-math.sin(a), math.cos(a), 0]
    Jg[3:, 5] = [math.cos(a) * math.cos(b), math.sin(a) * math.cos(b), -math.sin(b)]
    return dict(Hs=HS, H=H, Jg=Jg, Jlm_w=JLM_W, p_e=p_e, R_e=R_e)


def profile(t, t_f, t_s):
    v = 1.0 / (t_f - t_s)
    a = v / t_s
    if t <= 0.0:
        return 0.0, 0.0
    if t < t_s:
        return a * t * t / 2.0, a * t
    if t <= t_f - t_s:
        return a * t_s * t_s / 2.0 + v * (t - t_s), v
    if t < t_f:
        r = t_f - t
        return 1.0 - a * r * r / 2.0, a * r
    return 1.0, 0.0


def skew(u):
    return np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])


def rot(u, angle):
    k = skew(u)
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def axis_angle(r0, rf):
    d = rf @ r0.T
    e = 0.5 * np.array([d[2, 1] - d[1, 2], d[0, 2] - d[2, 0], d[1, 0] - d[0, 1]])
    c = 0.5 * (np.trace(d) - 1.0)
    ne = np.linalg.norm(e)
    if ne > 1e-8:
        return e / ne, math.atan2(ne, c)
    if c > 0:
        return np.array([1.0, 0, 0]), 0.0
    m = 0.5 * (d + np.eye(3))
    j = int(np.argmax(np.diag(m)))
    u = m[:, j] / math.sqrt(m[j, j])
    return u / np.linalg.norm(u), math.pi


def quat_matrix(q):
    w, x, y, z = np.asarray(q) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def qmul(p, q):
    pw, pv, qw, qv = p[0], p[1:], q[0], q[1:]
    return np.concatenate([[pw * qw - pv @ qv], pw * qv + qw * pv + np.cross(pv, qv)])


class Singular(Exception):
    pass


def chol_ok(m):
    thr = 1e-13 * max(np.trace(m) / 6, np.finfo(float).tiny)
    try:
        L = np.linalg.cholesky(m)
    except np.linalg.LinAlgError:
        return None
    return L if np.all(np.diag(L) ** 2 > thr) else None


def sigma_est(mc, L, lam_c2):
    x = np.ones(6) / math.sqrt(6)
    for _ in range(8):
        y = np.linalg.solve(L.T, np.linalg.solve(L, x))
        x = y / np.linalg.norm(y)
    return math.sqrt(max(x @ mc @ x - lam_c2, 0.0))


def ref_rates(cfg, path, theta, q, t):
    tm = toy_terms(theta)
    s, sd = profile(t, cfg["t_f"], cfg["t_s"])
    p_d = path["p0"] + s * path["d"]
    R_d = rot(path["u_e"], s * path["phi_e"]) @ path["R0e"]
    v_d, w_d, w0_d = sd * path["d"], path["u_e"] * path["phi_e"] * sd, path["u_b"] * path["phi_b"] * sd
    K, mode = cfg["feedback_gain"], cfg["mode"]
    if K > 0:
        v_d = v_d + K * (p_d - tm["p_e"])
        w_d = w_d + K * 0.5 * sum(np.cross(tm["R_e"][:, j], R_d[:, j]) for j in range(3))
    top = -tm["Hs"] @ w0_d if mode in (4, 5) else np.zeros(3)
    if mode == 1:
        A, b = tm["Jg"], np.concatenate([v_d, w_d])
    elif mode in (2, 4):
        A, b = np.vstack([tm["H"], tm["Jg"][:3]]), np.concatenate([top, v_d])
    else:
        A, b = np.vstack([tm["H"], tm["Jg"][3:]]), np.concatenate([top, w_d])
    M = A @ A.T
    eps = cfg["epsilon"]
    if cfg["damping"] == "constant":
        lam2 = cfg["lambda"] ** 2
        L = chol_ok(M + lam2 * np.eye(6))
        sigma = sigma_est(M + lam2 * np.eye(6), L, lam2)
    else:
        L = chol_ok(M)
        sigma = 0.0 if L is None else sigma_est(M, L, 0.0)
        lam2 = 0.0
        if cfg["damping"] == "none":
            if L is None or sigma < eps:
                raise Singular
        elif sigma < eps:
            lam2 = cfg["lambda_max"] ** 2 * (1 - (sigma / eps) ** 2)
            L = chol_ok(M + lam2 * np.eye(6))
    y = np.linalg.solve(L.T, np.linalg.solve(L, b))
    qdot = A.T @ y
    assert np.all(np.abs(qdot) <= RATE)
    return dict(qdot=qdot, w0=tm["Jlm_w"] @ qdot, b=b, Aqdot=A @ qdot, lam=math.sqrt(lam2),
                sigma=sigma, p_e=tm["p_e"], R_e=tm["R_e"], p_d=p_d, R_d=R_d)


def ref_run(cfg, theta0, quat0):
    tm = toy_terms(theta0)
    path = dict(p0=tm["p_e"], d=cfg["p_target"] - tm["p_e"], R0e=tm["R_e"])
    path["u_e"], path["phi_e"] = axis_angle(tm["R_e"], cfg["R_target"])
    path["u_b"], path["phi_b"] = axis_angle(quat_matrix(quat0), quat_matrix(cfg["quat_target"]))
    dt, N = cfg["dt"], round(cfg["t_f"] / cfg["dt"])
    theta, q = np.array(theta0, float), np.array(quat0, float)
    log = {k: [] for k in ("t", "theta", "quat", "qdot", "b", "Aqdot", "lam", "sigma", "p_e", "p_d")}
    for k in range(N):
        t = k * dt
        r1 = ref_rates(cfg, path, theta, q, t)
        if cfg["integrator"] == "euler":
            theta_n = theta + dt * r1["qdot"]
            v = r1["w0"] * dt
            nv = np.linalg.norm(v)
            dq = np.concatenate([[1.0], v / 2]) if nv < 1e-8 else \
                np.concatenate([[math.cos(nv / 2)], math.sin(nv / 2) * (v / nv)])
            q_n = qmul(dq, q)
            q_n = q_n / np.linalg.norm(q_n)
        else:
            def f(th, qq, tt):
                r = ref_rates(cfg, path, th, qq, tt)
                return r["qdot"], 0.5 * qmul(np.concatenate([[0.0], r["w0"]]), qq)
            k1 = (r1["qdot"], 0.5 * qmul(np.concatenate([[0.0], r1["w0"]]), q))
            k2 = f(theta + dt / 2 * k1[0], q + dt / 2 * k1[1], t + dt / 2)
            k3 = f(theta + dt / 2 * k2[0], q + dt / 2 * k2[1], t + dt / 2)
            k4 = f(theta + dt * k3[0], q + dt * k3[1], t + dt)
            theta_n = theta + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            q_n = q + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
            q_n = q_n / np.linalg.norm(q_n)
        assert np.all(np.abs(theta_n) <= LIMIT)
        for key, val in (("t", t), ("theta", theta), ("quat", q), ("qdot", r1["qdot"]), ("b", r1["b"]),
                         ("Aqdot", r1["Aqdot"]), ("lam", r1["lam"]), ("sigma", r1["sigma"]),
                         ("p_e", r1["p_e"]), ("p_d", r1["p_d"])):
            log[key].append(val)
        theta, q = theta_n, q_n
    log["t"].append(N * dt)
    log["theta"].append(theta)
    log["quat"].append(q)
    return {k: np.array(v) for k, v in log.items()}


# ---------------------------------------------------------------------------- cases

THETA0 = [0.1, 0.0, 0.0, 0.0, 0.0, 0.0]
QUAT0 = [1.0, 0.0, 0.0, 0.0]


def make_config(mode, damping="constant", integrator="euler", gain=0.0):
    cfg = dict(mode=mode, damping=damping, integrator=integrator, dt=0.01, t_f=4.0, t_s=1.0,
               epsilon=1e-3, feedback_gain=gain, lambda_max=0.0,
               p_target=np.array([1.0, 0.05, 0.45]), R_target=rz(0.3) @ ry(-0.2) @ rx(0.25))
    cfg["lambda"] = 0.01 if damping == "constant" else 0.0
    if damping == "adaptive":
        cfg["lambda_max"] = 0.05
        cfg["epsilon"] = 2.0  # above the toy's sigma (< 1.1): the adaptive branch always damps
    h = 0.05
    cfg["quat_target"] = np.array([math.cos(h), 0.6 * math.sin(h), 0.0, -0.8 * math.sin(h)]) \
        if mode in (4, 5) else np.array(QUAT0)
    return cfg


CASES = [(m, d, i, g) for m in (1, 2, 3, 4, 5) for d in ("constant", "adaptive", "none")
         for i in ("euler", "rk4") for g in (0.0, 2.0)
         if not (m != 1 and g != 0.0 and i == "rk4")]


@pytest.mark.parametrize("mode,damping,integrator,gain", CASES)
def test_c_matches_numpy_reference(toy_lib, mode, damping, integrator, gain):
    cfg = make_config(mode, damping, integrator, gain)
    log = cplanner.run(toy_lib, "toy_model", cfg, THETA0, QUAT0)
    ref = ref_run(cfg, THETA0, QUAT0)
    N = 400
    assert log["t"].shape == (N + 1,) and np.all(log["status"] == 0)
    assert log["theta"].shape == (N + 1, 6) and log["R_e"].shape == (N + 1, 3, 3)
    np.testing.assert_array_equal(log["t"], np.arange(N + 1) * 0.01)
    for key in ("theta", "quat"):
        np.testing.assert_allclose(log[key], ref[key], rtol=0, atol=1e-12, err_msg=key)
    for key in ("qdot", "b", "Aqdot", "lam", "sigma", "p_e", "p_d"):
        np.testing.assert_allclose(log[key][:N], ref[key], rtol=0, atol=1e-12, err_msg=key)
    # last row of a complete run
    assert np.all(log["qdot"][N] == 0) and np.all(log["b"][N] == 0) and np.all(log["Aqdot"][N] == 0)
    assert log["lam"][N] == log["lam"][N - 1] and log["sigma"][N] == log["sigma"][N - 1]
    np.testing.assert_allclose(log["p_d"][N], cfg["p_target"], atol=1e-15)
    np.testing.assert_allclose(log["R_d"][N], cfg["R_target"], atol=1e-15)
    np.testing.assert_allclose(log["p_e"][N], toy_terms(log["theta"][N])["p_e"], atol=1e-15)
    if damping == "adaptive":
        assert np.all(log["singular"][:N] == 1) and np.all(log["lam"][:N] > 0)


def test_default_targets_and_run_log_keys(toy_lib):
    cfg = make_config(2)
    del cfg["R_target"], cfg["quat_target"]
    log = cplanner.run(toy_lib, "toy_model", cfg, THETA0, QUAT0)
    assert set(log) >= {"t", "status", "theta", "qdot", "quat", "p_e", "R_e", "b", "Aqdot", "lam",
                        "sigma", "singular", "p_d", "R_d", "p_target", "R_target", "quat_target"}
    np.testing.assert_array_equal(log["R_target"], log["R_e"][0])
    np.testing.assert_array_equal(log["quat_target"], QUAT0)
    np.testing.assert_allclose(log["R_d"], np.broadcast_to(log["R_e"][0], log["R_d"].shape), atol=1e-15)


def test_stopped_run_rate_limit(toy_lib):
    cfg = make_config(1)
    log = cplanner.run(toy_lib, "toy_slow_model", cfg, THETA0, QUAT0)
    K = len(log["t"]) - 1
    assert 1 < K < 400
    assert np.all(log["status"][:K] == 0) and log["status"][K] == -7
    assert np.all(log["qdot"][K] == 0) and log["sigma"][K] > 0 and log["lam"][K] == 0.01
    # the stopped row is the unchanged state K, its pose and its desired pose
    np.testing.assert_allclose(log["p_e"][K], toy_terms(log["theta"][K])["p_e"], atol=1e-15)


def test_stopped_run_singular_and_model(toy_lib):
    log = cplanner.run(toy_lib, "toy_singular_model", make_config(1, "none"), THETA0, QUAT0)
    assert len(log["t"]) == 1 and log["status"][0] == -5 and log["singular"][0] == 1
    assert log["sigma"][0] < 1e-6
    log = cplanner.run(toy_lib, "toy_late_fail_model", make_config(1), THETA0, QUAT0)
    assert log["status"][-1] == -9 and np.all(np.isnan(log["p_e"][-1]))


def test_init_errors(toy_lib):
    cfg = make_config(1)
    with pytest.raises(cplanner.CPlannerError) as e:
        cplanner.run(toy_lib, "toy_model", {**cfg, "mode": 7}, THETA0, QUAT0)
    assert e.value.status == -4
    with pytest.raises(cplanner.CPlannerError) as e:
        cplanner.run(toy_lib, "toy_model", {**cfg, "dt": 0.03}, THETA0, QUAT0)
    assert e.value.status == -3
    with pytest.raises(cplanner.CPlannerError) as e:
        cplanner.run(toy_lib, "toy_model", {**cfg, "t_s": float("nan")}, THETA0, QUAT0)
    assert e.value.status == -2
    with pytest.raises(cplanner.CPlannerError) as e:
        cplanner.run(toy_lib, "toy_model", cfg, THETA0[:5], QUAT0)
    assert e.value.status == -3
    with pytest.raises(cplanner.CPlannerError) as e:
        cplanner.run(toy_lib, "toy_model", {**cfg, "damping": "strong"}, THETA0, QUAT0)
    assert e.value.status == -4
    with pytest.raises(cplanner.CPlannerError):
        cplanner.run(toy_lib, "no_such_model", cfg, THETA0, QUAT0)
    with pytest.raises(cplanner.CPlannerError) as e:
        cplanner.run(toy_lib, "toy_fail_model", cfg, THETA0, QUAT0)
    assert e.value.status == -9
    with pytest.raises(ValueError):
        cplanner.run(toy_lib, "toy_model", {**cfg, "gain": 1.0}, THETA0, QUAT0)


def test_float_build(toy_lib_float):
    cfg = make_config(1)
    log = cplanner.run(toy_lib_float, "toy_model", cfg, THETA0, QUAT0)
    ref = ref_run(cfg, THETA0, QUAT0)
    assert np.all(log["status"] == 0)
    np.testing.assert_allclose(log["theta"], ref["theta"], atol=2e-4)


XU2008 = REPO / "generated" / "xu2008"


@pytest.mark.skipif(not (XU2008 / "xu2008_model.c").is_file(), reason="generated/xu2008 not present")
def test_generated_xu2008(tmp_path):
    lib = cplanner.build_shared_library(XU2008, tmp_path)
    th0 = np.radians([0.0, 47.72, -93.91, 0.0, -43.82, 0.0])
    cfg = dict(mode=1, damping="constant", integrator="euler", dt=0.01, t_f=20.0, t_s=5.0,
               epsilon=1e-3, feedback_gain=0.0, p_target=[1.5071, 0.0563, 0.7214],
               R_target=rz(math.radians(31.44)) @ ry(math.radians(-20.31)) @ rx(math.radians(153.12)))
    cfg["lambda"] = 0.01
    log = cplanner.run(lib, "xu2008_model", cfg, th0, QUAT0)
    assert len(log["t"]) == 2001 and np.all(log["status"] == 0)
    np.testing.assert_allclose(log["p_e"][-1], cfg["p_target"], atol=5e-3)
    np.testing.assert_allclose(np.linalg.norm(log["quat"], axis=1), 1.0, atol=1e-14)
