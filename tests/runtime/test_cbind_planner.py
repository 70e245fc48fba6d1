"""The binding (symgen/cbind/) on the toy models of runtime_c/tests/toy_model.c.

The C planner is compared over whole runs, every mode, damping and integrator, with the
numpy reference planner (symgen/reference/planner_numpy.py) running the same toy model
written as a CasADi function: the toy is well conditioned (cond(M_c) < 30), so the two
agree to 1e-12. Also: what the binding reads from C (names, modes, field tables), the
build cache, init errors and stopped runs. Run: python -m pytest tests/runtime/test_cbind_planner.py
"""
from __future__ import annotations

import math
import os
import platform
from pathlib import Path
from types import SimpleNamespace

import casadi as ca
import numpy as np
import pytest

import symgen.reference.planner_numpy as ref
from symgen.cbind import build, planner as cplanner
from symgen.cbind.library import CError, load
from symgen.planning.modes import DESCRIBED_MODES

REPO = Path(__file__).resolve().parents[2]
HERE = REPO / "runtime_c" / "tests"

TOY = HERE / "toy_model.c"
N = 400                         # steps of the toy runs: t_f 4 s, dt 0.01 s


@pytest.fixture(scope="module")
def toy_lib():
    return load(build.build_library(None, extra_sources=[TOY]))


@pytest.fixture(scope="module")
def toy_lib_float():
    return load(build.build_library(None, precision="float", extra_sources=[TOY]))


# ---------------------------------------------------------------- the toy model, for the reference

HS = np.diag([3.0, 2.8, 3.2])
H = np.array([[0.2, 0, 0, 1.0, 0.1, 0], [0, 0.2, 0, 0, 1.0, 0.1], [0, 0, 0.2, 0.1, 0, 1.0]])


def toy_step_function() -> ca.Function:
    """toy_model.c's eval6 as a CasADi Function with the generated model's step outputs."""
    quat, th = ca.SX.sym("quat", 4), ca.SX.sym("theta", 6)
    a, b, g = th[3], th[4], th[5]
    p_e = ca.vertcat(0.8 + th[0] + 0.1 * th[3], 0.1 + th[1] + 0.1 * th[4], 0.5 + th[2] + 0.1 * th[5])
    Rz = ca.vertcat(ca.horzcat(ca.cos(a), -ca.sin(a), 0), ca.horzcat(ca.sin(a), ca.cos(a), 0), ca.horzcat(0, 0, 1))
    Ry = ca.vertcat(ca.horzcat(ca.cos(b), 0, ca.sin(b)), ca.horzcat(0, 1, 0), ca.horzcat(-ca.sin(b), 0, ca.cos(b)))
    Rx = ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, ca.cos(g), -ca.sin(g)), ca.horzcat(0, ca.sin(g), ca.cos(g)))
    Jg = ca.SX.zeros(6, 6)
    Jg[:3, :3] = ca.DM.eye(3)
    Jg[:3, 3:] = 0.1 * ca.DM.eye(3)
    Jg[5, 3] = 1.0
    Jg[3, 4], Jg[4, 4] = -ca.sin(a), ca.cos(a)
    Jg[3, 5], Jg[4, 5], Jg[5, 5] = ca.cos(a) * ca.cos(b), ca.sin(a) * ca.cos(b), -ca.sin(b)
    outs = [ca.DM(HS), ca.DM(H), Jg, ca.DM(-H / np.diag(HS)[:, None]), p_e, Rz @ Ry @ Rx, ca.DM([-0.05, 0, 0])]
    return ca.Function("step", [quat, th], [ca.densify(ca.SX(o)) for o in outs],
                       ["quat", "theta"], ["Hs", "H", "Jg", "Jlm_w", "p_e", "R_e", "r_0"])


STEP = toy_step_function()


def rz(a):
    return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1.0]])


def ry(a):
    return np.array([[math.cos(a), 0, math.sin(a)], [0, 1.0, 0], [-math.sin(a), 0, math.cos(a)]])


def rx(a):
    return np.array([[1.0, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])


THETA0 = np.array([0.1, 0.0, 0.0, 0.0, 0.0, 0.0])
QUAT0 = np.array([1.0, 0.0, 0.0, 0.0])


def make_config(mode, damping="constant", integrator="euler", gain=0.0) -> dict:
    cfg = dict(mode=mode, damping=damping, integrator=integrator, dt=0.01, t_f=4.0, t_s=1.0,
               epsilon=1e-3, feedback_gain=gain, lambda_max=0.0,
               p_target=np.array([1.0, 0.05, 0.45]), R_target=rz(0.3) @ ry(-0.2) @ rx(0.25))
    cfg["lambda"] = 0.01 if damping == "constant" else 0.0
    if damping == "adaptive":
        cfg["lambda_max"] = 0.05
        cfg["epsilon"] = 2.0  # above the toy's sigma (< 1.1): the adaptive branch always damps
    h = 0.05
    cfg["quat_target"] = np.array([math.cos(h), 0.6 * math.sin(h), 0.0, -0.8 * math.sin(h)]) \
        if mode in (4, 5) else QUAT0.copy()
    return cfg


def toy_scenario(cfg: dict, modes=DESCRIBED_MODES, rate=5.0):
    """What the reference planner reads of a Scenario, for the toy model."""
    robot = SimpleNamespace(n=6, lower_limits=np.full(6, -10.0), upper_limits=np.full(6, 10.0),
                            rate_limits=np.full(6, rate))
    return SimpleNamespace(
        robot=robot, model=SimpleNamespace(step=STEP), mode=cfg["mode"], modes=modes,
        theta0=THETA0, quat0=QUAT0, p_target=cfg["p_target"], R_target=cfg["R_target"],
        quat_target=cfg["quat_target"], t_f=cfg["t_f"], t_s=cfg["t_s"], dt=cfg["dt"],
        steps=round(cfg["t_f"] / cfg["dt"]), damping=cfg["damping"], lam=cfg["lambda"],
        epsilon=cfg["epsilon"], lambda_max=cfg["lambda_max"], integrator=cfg["integrator"],
        feedback_gain=cfg["feedback_gain"])


def assert_logs_agree(c_log, r_log, atol=1e-12):
    assert len(c_log["t"]) == len(r_log["t"])
    np.testing.assert_array_equal(c_log["status"], r_log["status"])
    np.testing.assert_array_equal(c_log["singular"], r_log["singular"])
    for key in ("t", "theta", "quat", "qdot", "b", "Aqdot", "lam", "sigma", "p_e", "R_e", "p_d", "R_d"):
        np.testing.assert_allclose(c_log[key], r_log[key], rtol=0, atol=atol, err_msg=key)


# ---------------------------------------------------------------- whole runs

CASES = [(m, d, i, g) for m in (1, 2, 3, 4, 5) for d in ("constant", "adaptive", "none")
         for i in ("euler", "rk4") for g in (0.0, 2.0)
         if not (m != 1 and g != 0.0 and i == "rk4")]


@pytest.mark.parametrize("mode,damping,integrator,gain", CASES)
def test_c_matches_reference(toy_lib, mode, damping, integrator, gain):
    cfg = make_config(mode, damping, integrator, gain)
    log = cplanner.run(toy_lib, "toy_model", cfg, THETA0, QUAT0)
    assert log["t"].shape == (N + 1,) and np.all(log["status"] == 0)
    assert log["theta"].shape == (N + 1, 6) and log["R_e"].shape == (N + 1, 3, 3)
    np.testing.assert_array_equal(log["t"], np.arange(N + 1) * 0.01)
    assert_logs_agree(log, ref.run(toy_scenario(cfg)))
    # last row of a complete run
    assert not np.any(log["qdot"][N]) and not np.any(log["b"][N]) and not np.any(log["Aqdot"][N])
    assert log["lam"][N] == log["lam"][N - 1] and log["sigma"][N] == log["sigma"][N - 1]
    np.testing.assert_allclose(log["p_d"][N], cfg["p_target"], atol=1e-15)
    np.testing.assert_allclose(log["R_d"][N], cfg["R_target"], atol=1e-15)
    if damping == "adaptive":
        assert np.all(log["singular"][:N] == 1) and np.all(log["lam"][:N] > 0)


def test_default_targets_and_run_log_keys(toy_lib):
    cfg = make_config(2)
    del cfg["R_target"], cfg["quat_target"]
    log = cplanner.run(toy_lib, "toy_model", cfg, THETA0, QUAT0)
    assert set(log) >= set(cplanner.RUN_LOG_KEYS) | {"p_target", "R_target", "quat_target"}
    np.testing.assert_array_equal(log["R_target"], log["R_e"][0])
    np.testing.assert_array_equal(log["quat_target"], QUAT0)
    np.testing.assert_allclose(log["R_d"], np.broadcast_to(log["R_e"][0], log["R_d"].shape), atol=1e-15)


def test_stopped_run_rate_limit(toy_lib):
    cfg = make_config(1)
    log = cplanner.run(toy_lib, "toy_slow_model", cfg, THETA0, QUAT0)
    K = len(log["t"]) - 1
    assert 1 < K < N
    assert np.all(log["status"][:K] == 0) and log["status"][K] == toy_lib.statuses["SYMGEN_ERR_RATE_LIMIT"]
    assert not np.any(log["qdot"][K]) and log["sigma"][K] > 0 and log["lam"][K] == 0.01
    assert_logs_agree(log, ref.run(toy_scenario(cfg, rate=0.02)))


def test_stopped_run_singular_and_model(toy_lib):
    log = cplanner.run(toy_lib, "toy_singular_model", make_config(1, "none"), THETA0, QUAT0)
    assert len(log["t"]) == 1 and log["status"][0] == toy_lib.statuses["SYMGEN_ERR_SINGULAR"]
    assert log["singular"][0] == 1 and log["sigma"][0] < 1e-6
    log = cplanner.run(toy_lib, "toy_late_fail_model", make_config(1), THETA0, QUAT0)
    assert log["status"][-1] == toy_lib.statuses["SYMGEN_ERR_MODEL"] and np.all(np.isnan(log["p_e"][-1]))


def test_init_errors(toy_lib):
    cfg = make_config(1)
    S = toy_lib.statuses
    for bad, status in (({"mode": 7}, "SYMGEN_ERR_MODE"), ({"dt": 0.03}, "SYMGEN_ERR_RANGE"),
                        ({"t_s": float("nan")}, "SYMGEN_ERR_NONFINITE"), ({"damping": "strong"}, "SYMGEN_ERR_MODE")):
        with pytest.raises(CError) as e:
            cplanner.run(toy_lib, "toy_model", {**cfg, **bad}, THETA0, QUAT0)
        assert e.value.status == S[status] and e.value.status_name == status, bad
    with pytest.raises(CError) as e:
        cplanner.run(toy_lib, "toy_model", cfg, THETA0[:5], QUAT0)
    assert e.value.status == S["SYMGEN_ERR_RANGE"] and "n = 6" in str(e.value)
    with pytest.raises(CError, match="no symbol"):
        cplanner.run(toy_lib, "no_such_model", cfg, THETA0, QUAT0)
    with pytest.raises(CError) as e:
        cplanner.run(toy_lib, "toy_fail_model", cfg, THETA0, QUAT0)
    assert e.value.status == S["SYMGEN_ERR_MODEL"]
    with pytest.raises(ValueError, match="unknown config key 'gain'"):
        cplanner.run(toy_lib, "toy_model", {**cfg, "gain": 1.0}, THETA0, QUAT0)


def test_mode_by_name(toy_lib):
    by_id = cplanner.run(toy_lib, "toy_model", make_config(3), THETA0, QUAT0)
    by_name = cplanner.run(toy_lib, "toy_model", {**make_config(3), "mode": "orientation"}, THETA0, QUAT0)
    np.testing.assert_array_equal(by_id["theta"], by_name["theta"])


def test_float_build(toy_lib_float):
    assert toy_lib_float.info["sizeof_real"] == 4
    cfg = make_config(1)
    log = cplanner.run(toy_lib_float, "toy_model", cfg, THETA0, QUAT0)
    assert np.all(log["status"] == 0)
    np.testing.assert_allclose(log["theta"], ref.run(toy_scenario(cfg))["theta"], atol=2e-4)


# ---------------------------------------------------------------- what the binding reads from C


def test_names_and_modes_from_c(toy_lib):
    assert {name: code for name, code in toy_lib.statuses.items()} == \
        {("SYMGEN_" if s == 0 else "SYMGEN_ERR_") + s.name: int(s) for s in ref.Status}
    assert toy_lib.status_name(12345) == "SYMGEN_STATUS_UNKNOWN"
    assert toy_lib.dampings == {"constant": 1, "adaptive": 2, "none": 3}
    assert toy_lib.integrators == {"euler": 1, "rk4": 2}
    assert cplanner.mode_table(toy_lib) == DESCRIBED_MODES      # no test-only rows in a plain build


def test_field_tables_cover_the_structs(toy_lib):
    """Every field of the config and step info, no overlaps, inside the struct sizes C reports."""
    info = toy_lib.info
    for fields, size in ((toy_lib.config_fields, info["sizeof_config"]),
                         (toy_lib.step_info_fields, info["sizeof_step_info"])):
        spans = sorted((f.offset, f.offset + f.count * f.dtype.itemsize) for f in fields.values())
        assert all(a[1] <= b[0] for a, b in zip(spans, spans[1:])), spans
        assert spans[0][0] == 0 and spans[-1][1] <= size
    assert set(toy_lib.config_fields) == {"mode", "damping", "integrator", "dt", "t_f", "t_s", "lambda", "epsilon",
                                          "lambda_max", "feedback_gain", "p_target", "R_target", "quat_base_target"}
    assert toy_lib.step_info_fields["b"].count == info["max_m"]
    assert toy_lib.step_info_fields["qdot"].count == info["max_n"]


def test_test_only_mode_on_the_toy():
    """The -DSYMGEN_TEST_MODES build adds rows to the table; the C planner runs them and the
    reference, reading the same rows, agrees."""
    lib = load(build.build_library(None, extra_sources=[TOY], defines=["SYMGEN_TEST_MODES"]))
    table = cplanner.mode_table(lib)
    extra = [m for m in table if m not in DESCRIBED_MODES]
    assert extra and table[: len(DESCRIBED_MODES)] == DESCRIBED_MODES
    for mode in extra:
        cfg = make_config(mode.id)
        log = cplanner.run(lib, "toy_model", cfg, THETA0, QUAT0)
        assert log["b"].shape == (N + 1, mode.m) and np.all(log["status"] == 0)
        assert_logs_agree(log, ref.run(toy_scenario(cfg, modes=table)))


# ---------------------------------------------------------------- the builder


def test_sources_come_from_sources_mk(tmp_path):
    listed = build.runtime_sources()
    text = (REPO / "runtime_c" / "sources.mk").read_text()
    assert listed and all(f"{p.relative_to(REPO / 'runtime_c')}" in text for p in listed)
    fake = tmp_path / "rt"
    (fake / "src").mkdir(parents=True)
    (fake / "src" / "a.c").write_text("int a;\n")
    (fake / "sources.mk").write_text("X := \\\n    src/a.c \\\n    src/missing.c\n")
    with pytest.raises(build.BuildError, match="missing.c"):
        build.runtime_sources(fake)


def test_build_cache_reuses_and_rebuilds(tmp_path):
    src = tmp_path / "extra.c"
    src.write_text("int symgen_test_extra(void) { return 1; }\n")
    a = build.build_library(None, extra_sources=[src], cache_dir=tmp_path / "cache")
    stamp = os.stat(a).st_mtime_ns
    assert build.build_library(None, extra_sources=[src], cache_dir=tmp_path / "cache") == a
    assert os.stat(a).st_mtime_ns == stamp                       # not recompiled
    src.write_text("int symgen_test_extra(void) { return 2; }\n")
    b = build.build_library(None, extra_sources=[src], cache_dir=tmp_path / "cache")
    assert b != a and b.is_file()                                # new content, new library
    assert build.build_library(None, extra_sources=[src], cache_dir=tmp_path / "cache",
                               defines=["SYMGEN_MAX_N=6"]) not in (a, b)
    assert not list((tmp_path / "cache").glob("*.tmp"))          # no temporary left behind
    with pytest.raises(build.BuildError, match="failed"):
        bad = tmp_path / "bad.c"
        bad.write_text("this is not C\n")
        build.build_library(None, extra_sources=[bad], cache_dir=tmp_path / "cache")


def test_build_local_binding_flag_only_where_accepted(tmp_path):
    """-fno-semantic-interposition goes into the library build when the compiler takes it, and
    a compiler that rejects it still builds the library (without it)."""
    import shutil

    cc = shutil.which("cc") or shutil.which("gcc")
    log = tmp_path / "calls.log"
    strict = tmp_path / "strict-cc"
    strict.write_text("#!/bin/sh\n"
                      f"echo \"$*\" >> {log}\n"
                      "for a in \"$@\"; do\n"
                      f"  if [ \"$a\" = \"{build.LOCAL_BINDING}\" ]; then echo 'unknown flag' >&2; exit 1; fi\n"
                      "done\n"
                      f"exec {cc} \"$@\"\n")
    strict.chmod(0o755)
    src = tmp_path / "extra.c"
    src.write_text("int symgen_test_extra(void) { return 3; }\n")
    assert build._accepts(cc, build.LOCAL_BINDING)
    assert not build._accepts(str(strict), build.LOCAL_BINDING)
    assert not build._accepts(cc, "-fsymgen-no-such-flag")
    lib = build.build_library(None, extra_sources=[src], cache_dir=tmp_path / "cache", cc=str(strict))
    assert lib.is_file()
    compile_lines = [line for line in log.read_text().splitlines() if "-shared" in line]
    assert compile_lines and all(build.LOCAL_BINDING not in line for line in compile_lines)
    # the accepting compiler gets it (its command is in the error of a failing build)
    bad = tmp_path / "bad.c"
    bad.write_text("this is not C\n")
    with pytest.raises(build.BuildError, match=build.LOCAL_BINDING):
        build.build_library(None, extra_sources=[bad], cache_dir=tmp_path / "cache", cc=cc)


def test_cpu_avx_detection(tmp_path):
    """_cpu_has_avx reads the avx token of the flags line (avx2 or avx512f alone are other
    tokens; a missing or unreadable file is no AVX)."""
    info = tmp_path / "cpuinfo"
    info.write_text("processor\t: 0\nflags\t\t: fpu sse2 avx avx2 fma\n")
    assert build._cpu_has_avx(info)
    info.write_text("processor\t: 0\nflags\t\t: fpu sse2 sse4_2 avx2x avx512f\n")
    assert not build._cpu_has_avx(info)
    info.write_text("processor\t: 0\nFeatures\t: fp asimd\n")      # an ARM host's format
    assert not build._cpu_has_avx(info)
    assert not build._cpu_has_avx(tmp_path / "missing")


def test_host_isa_flag_in_the_cache_key_and_same_bits(tmp_path, monkeypatch):
    """-mavx (HOST_ISA) goes into the library build exactly when host_isa_flags says so
    (SYMGEN_CBIND_PORTABLE=1, host_isa=False and a process under valgrind leave it out), the
    two builds are different library files, and a whole paper-4.1 run log of the paper robot
    is the same bits from both."""
    from symgen.planning.backends import run_c
    from symgen.planning.scenario import load_scenario

    cc = build.find_compiler()
    monkeypatch.setenv("SYMGEN_CBIND_PORTABLE", "1")
    assert build.host_isa_flags(cc) == []
    portable = build.build_library(REPO / "generated" / "xu2008", cache_dir=tmp_path)
    log_portable = run_c(load_scenario("paper-4.1"), build_dir=tmp_path)
    monkeypatch.setenv("SYMGEN_CBIND_PORTABLE", "0")
    flags = build.host_isa_flags(cc)
    expect = (platform.machine().lower() in ("x86_64", "amd64") and build._cpu_has_avx()
              and build._accepts(cc, build.HOST_ISA))
    assert flags == ([build.HOST_ISA] if expect else [])
    native = build.build_library(REPO / "generated" / "xu2008", cache_dir=tmp_path)
    assert (native != portable) == expect
    assert build.build_library(REPO / "generated" / "xu2008", cache_dir=tmp_path, host_isa=False) == portable
    # a process under valgrind (its preload in LD_PRELOAD) builds without the flag
    monkeypatch.setenv("LD_PRELOAD", "/usr/libexec/valgrind/vgpreload_core-amd64-linux.so")
    assert build.host_isa_flags(cc) == []
    monkeypatch.delenv("LD_PRELOAD")
    log_native = run_c(load_scenario("paper-4.1"), build_dir=tmp_path)
    assert set(log_native) == set(log_portable)
    for key, value in log_portable.items():
        a, b = np.asarray(value), np.asarray(log_native[key])
        assert a.shape == b.shape and a.tobytes() == b.tobytes(), key


def test_float_longest_run_named_before_c(toy_lib, toy_lib_float):
    """A float run beyond SYMGEN_RUN_MAX_STEPS (2^22 steps; C init refuses it too) is a named
    error from the binding; at the limit, and in double, the rule does not fire."""
    from symgen.cbind.validate import RUN_MAX_STEPS, check_config

    assert RUN_MAX_STEPS[4] == 2 ** 22
    cfg = {**make_config(1), "t_f": 0.01 * (2 ** 22 + 2)}
    with pytest.raises(CError) as e:
        cplanner.run(toy_lib_float, "toy_model", cfg, THETA0, QUAT0)
    assert e.value.status_name == "SYMGEN_ERR_RANGE" and "SYMGEN_RUN_MAX_STEPS = 4194304" in str(e.value)
    norm = cplanner._normalise(toy_lib, cfg)
    assert check_config(toy_lib, norm, THETA0, QUAT0) == []
    at_limit = cplanner._normalise(toy_lib_float, {**cfg, "t_f": 0.01 * 2 ** 22})
    assert check_config(toy_lib_float, at_limit, THETA0, QUAT0) == []
