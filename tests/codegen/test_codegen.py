"""Code generation: determinism, committed files up to date, strict C build, C vs CasADi,
what is exported by default and with --functions."""
from __future__ import annotations

import ctypes
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import symgen
from symgen.cbind.build import runtime_sources
from symgen.codegen import generator, postprocess
from symgen.codegen.render import c_literal
from symgen.model import trig_columns
from symgen.random_robot import random_robot_file, random_tree

ROOT = Path(__file__).resolve().parents[2]
GENERATED = ROOT / "generated"
RUNTIME_INC = ROOT / "runtime_c" / "include"
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion", "-Wshadow",
          "-Wdouble-promotion", "-Werror"]
# Generated C evaluates the same operation sequence as CasADi's virtual machine; without
# FMA contraction the results agree to a few ulps. Relative to max(1, |reference|_max):
C_VS_CASADI_TOL = 1e-12
# (measured: bit-identical, 0.0, at 200 states for every function.)
# Float build against the double reference: float's unit roundoff is 6e-8 and the
# expressions are a few thousand operations deep; measured worst 7.3e-7 (H, Gv at 200
# states), so 1e-5 leaves a margin of ~14x while still catching a double/float mix-up.
FLOAT_VS_DOUBLE_TOL = 1e-5
N_STATES = 200
# The committed paper-robot expression code (step + fk only); issue 10 target.
MAX_EXPR_LINES = 3000
OPT_IN = [f for f in generator.KNOWN_FUNCTIONS if f not in generator.DEFAULT_FUNCTIONS]


def rel_err(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.abs(a - b).max() / max(1.0, np.abs(b).max()))


def random_states(robot, count, seed):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        yield q, rng.uniform(robot.lower_limits, robot.upper_limits)


@pytest.mark.parametrize("precision", ["double", "float"])
def test_committed_generated_code_is_up_to_date(precision, tmp_path):
    """The suite regenerates into a temporary folder; it must match generated/ byte for byte."""
    robot = symgen.load_robot("xu2008")
    out = tmp_path / "gen"
    generator.write_folder(generator.generate(robot, precision), out)
    committed = GENERATED / ("xu2008" if precision == "double" else "xu2008_float")
    names = sorted(p.name for p in committed.iterdir())
    assert names == sorted(p.name for p in out.iterdir())
    for name in names:
        assert (out / name).read_bytes() == (committed / name).read_bytes(), (
            f"{committed / name} differs from what `make generate` writes now: run make generate")


def test_generation_is_deterministic():
    robot = symgen.load_robot("xu2008")
    a = generator.generate(robot, "double")
    b = generator.generate(robot, "double")
    assert [(f.name, f.text) for f in a] == [(f.name, f.text) for f in b]


def test_manifest_records_versions_and_hashes():
    m = json.loads((GENERATED / "xu2008" / "manifest.json").read_text())
    robot = symgen.load_robot("xu2008")
    assert m["casadi_version"] == ca.__version__ == "3.8.2"
    assert m["symgen_version"] == symgen.__version__
    assert m["robot_sha256"] == robot.sha256
    assert m["precision"] == "double" and m["n"] == 6
    import hashlib
    for name, digest in m["files"].items():
        assert hashlib.sha256((GENERATED / "xu2008" / name).read_bytes()).hexdigest() == digest
    text = "".join(p.read_text() for p in (GENERATED / "xu2008").iterdir())
    for word in ("2026", "2025", "UTC", "generated on", "Date"):
        assert word not in text


def test_float_build_has_no_double_arithmetic():
    for name in ("xu2008_expr.c", "xu2008_expr.h", "xu2008_model.c", "xu2008_model.h"):
        code = (GENERATED / "xu2008_float" / name).read_text()
        assert postprocess.double_precision_leftovers(code) == [], name
    code = (GENERATED / "xu2008_float" / "xu2008_expr.c").read_text()
    assert "30.f" in code and "#define casadi_real float" in code
    # the joints' cos and sin come in through `trig` (symgen_sincos in the glue): xu2008's
    # expression code calls no sin or cos; a mimic joint at multiplier * theta + offset keeps
    # its own, which the float pass turns into sinf / cosf and leaves alone in double
    assert not re.search(r"\b(sin|cos)f?\(", code)
    tree = random_tree(7, seed=3, mimic=True)
    assert len(trig_columns(tree)) < tree.n or any(c[1] not in (None, 1.0) for c in tree.tree.coord)
    fcode = {f.name: f.text for f in generator.generate(tree, "float")}[f"{tree.name}_expr.c"]
    dcode = {f.name: f.text for f in generator.generate(tree, "double")}[f"{tree.name}_expr.c"]
    assert "sinf(" in fcode and "cosf(" in fcode and not re.search(r"\b(sin|cos)\(", fcode)
    assert "sinf(" not in dcode and "sin(" in dcode and "cos(" in dcode


def test_float_checker_finds_double_leftovers():
    assert postprocess.double_precision_leftovers("x = 2.5 * y;") == ["literal 2.5"]
    assert postprocess.double_precision_leftovers("x = sqrt(y);") == ["call sqrt("]
    assert postprocess.double_precision_leftovers("double x;") == ["type double"]
    assert postprocess.double_precision_leftovers("/* 2.5 sqrt( double */ x = 1e-3f;") == []
    assert postprocess.to_single_precision('a=1.5e-01*sin(b); s="2.0"; /* 3.0 */') == \
        'a=1.5e-01f*sinf(b); s="2.0"; /* 3.0 */'
    assert postprocess.to_single_precision("arg[0][1]+x1.y+2.") == "arg[0][1]+x1.y+2.f"


def test_c_literal_is_exact():
    for x in (0.1, 1 / 3, 425.0, -4.71238898038469, 1e-300):
        assert float(c_literal(x, "double")) == x
        assert np.float32(float(c_literal(x, "float")[:-1])) == np.float32(x)


def _cli_generate(*args):
    return subprocess.run([sys.executable, "-m", "symgen.cli", "generate", *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT)


def test_bad_precision_and_bad_robot_write_nothing(tmp_path):
    with pytest.raises(generator.CodegenError, match="precision"):
        generator.generate(symgen.load_robot("xu2008"), "half")
    bad = tmp_path / "bad.toml"
    bad.write_text((ROOT / "symgen" / "robots" / "xu2008.toml").read_text().replace("mass = 400.0", "mass = -1.0"))
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("old")
    r = _cli_generate(bad, "--out", out)
    assert r.returncode == 1 and "base.mass" in r.stderr and "bad.toml" in r.stderr
    assert [p.name for p in out.iterdir()] == ["keep.txt"]


def test_default_exports_only_what_the_runtime_calls():
    """generated/ holds step (the planner's call, through <robot>_eval_terms) and fk only."""
    m = json.loads((GENERATED / "xu2008" / "manifest.json").read_text())
    assert sorted(m["functions"]) == sorted(generator.DEFAULT_FUNCTIONS) and m["opt_in_functions"] == []
    for d in ("xu2008", "xu2008_float"):
        expr = (GENERATED / d / "xu2008_expr.c").read_text()
        assert expr.count("\n") <= MAX_EXPR_LINES, expr.count("\n")
        exported = set(re.findall(r"CASADI_SYMBOL_EXPORT int (xu2008_\w+)\(const casadi_real\*\* arg", expr))
        assert exported == {"xu2008_step", "xu2008_fk"}, exported
        glue = (GENERATED / d / "xu2008_model.c").read_text() + (GENERATED / d / "xu2008_model.h").read_text()
        assert set(re.findall(r"xu2008_eval_(\w+)\(", glue)) == {"terms", "step", "fk"}


def test_opt_in_functions_are_exported_and_recorded(tmp_path):
    out = tmp_path / "gen"
    r = _cli_generate("xu2008", "--out", out, "--functions", "Gv, Jg")
    assert r.returncode == 0, r.stderr
    m = json.loads((out / "manifest.json").read_text())
    assert list(m["functions"]) == ["Gv", "Jg", "fk", "step"]  # sorted keys
    assert m["opt_in_functions"] == ["Jg", "Gv"]                # emission order (KNOWN_FUNCTIONS)
    glue = (out / "xu2008_model.c").read_text()
    assert "int xu2008_eval_Jg(" in glue and "int xu2008_eval_Gv(" in glue and "xu2008_eval_H(" not in glue
    assert "--functions Jg,Gv" in (out / "README.md").read_text()
    # the API takes the same names, as a list or one string, and gives the same files
    robot = symgen.load_robot("xu2008")
    files = {f.name: f.text for f in generator.generate(robot, "double", ["Gv", "Jg"])}
    assert files == {f.name: f.text for f in generator.generate(robot, "double", "Jg,Gv")}
    assert files == {p.name: p.read_text() for p in out.iterdir()}


def test_unknown_function_is_one_line_and_writes_nothing(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("old")
    r = _cli_generate("xu2008", "--out", out, "--functions", "Jg,Jacobian")
    assert r.returncode == 1 and r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    assert "--functions" in lines[0] and "'Jacobian'" in lines[0] and "Gv" in lines[0], lines[0]
    assert [p.name for p in out.iterdir()] == ["keep.txt"]
    with pytest.raises(generator.CodegenError, match="unknown function 'nope'.*known: step, fk"):
        generator.generate(symgen.load_robot("xu2008"), "double", ["nope"])


def _compile_shared(gen_dir: Path, out: Path, extra=()):
    """The generated folder with the runtime (its glue calls symgen_sincos), as its build
    files combine them."""
    srcs = sorted(str(p) for p in gen_dir.glob("*.c")) + [str(p) for p in runtime_sources()]
    cmd = ["cc", *STRICT, "-O2", "-fPIC", "-shared", "-ffp-contract=off", f"-I{RUNTIME_INC}",
           f"-I{RUNTIME_INC.parent / 'src'}", f"-I{gen_dir}", *extra, *srcs, "-o", str(out), "-lm"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return out


@pytest.fixture(scope="module")
def full(tmp_path_factory):
    """xu2008 with every function (--functions all the opt-in ones), double and float, in a
    temporary folder, built as shared libraries."""
    d = tmp_path_factory.mktemp("cg")
    robot = symgen.load_robot("xu2008")
    out = {}
    for precision, extra in (("double", []), ("float", ["-DSYMGEN_USE_FLOAT"])):
        gen = d / f"gen_{precision}"
        generator.write_folder(generator.generate(robot, precision, OPT_IN), gen)
        out[precision] = _compile_shared(gen, d / f"libxu2008_{precision}.so", extra)
        out[f"{precision}_dir"] = gen
    return out


def _eval_wrapper(lib, robot, fname, f, q, th, ctype, status=0):
    dt = np.float64 if ctype is ctypes.c_double else np.float32
    qa, ta = np.ascontiguousarray(q, dt), np.ascontiguousarray(th, dt)
    outs = [np.zeros(f.sparsity_out(i).numel(), dt) for i in range(f.n_out())]
    ptr = lambda a: a.ctypes.data_as(ctypes.POINTER(ctype))  # noqa: E731
    rc = getattr(lib, f"{robot.name}_eval_{fname}")(ptr(qa), ptr(ta), *[ptr(o) for o in outs])
    assert rc == status, (fname, rc)
    return outs


def test_wrappers_return_ok_only_with_finite_outputs(full):
    """An audit: the dense wrappers returned SYMGEN_OK with NaN outputs for a quaternion of
    zeros (a dropped star-tracker sample) or with a NaN in it. A NaN/Inf input is now
    SYMGEN_ERR_NONFINITE (-2), for any joint (only rotating ones were caught); a finite input with a
    non-finite output SYMGEN_ERR_MODEL (-9); SYMGEN_OK has every output finite."""
    robot = symgen.load_robot("xu2008")
    model = symgen.build(robot)
    for precision, ctype in (("double", ctypes.c_double), ("float", ctypes.c_float)):
        lib = ctypes.CDLL(str(full[precision]))
        q, th = next(iter(random_states(robot, 1, 4)))
        for fname, f in model.functions.items():
            for got in _eval_wrapper(lib, robot, fname, f, q, th, ctype):
                assert np.isfinite(got).all()
            _eval_wrapper(lib, robot, fname, f, np.zeros(4), th, ctype, status=-9)
            for bad in (np.nan, np.inf):
                _eval_wrapper(lib, robot, fname, f, np.r_[q[:3], bad], th, ctype, status=-2)
                _eval_wrapper(lib, robot, fname, f, q, np.r_[th[:-1], bad], ctype, status=-2)


def test_generated_c_matches_casadi(full):
    """Every dense wrapper, at 200 random states, against the CasADi Function."""
    robot = symgen.load_robot("xu2008")
    model = symgen.build(robot)
    lib = ctypes.CDLL(str(full["double"]))
    worst = {}
    for q, th in random_states(robot, N_STATES, 1):
        for fname, f in model.functions.items():
            got = _eval_wrapper(lib, robot, fname, f, q, th, ctypes.c_double)
            for i, g in enumerate(got):
                e = rel_err(g, np.array(f.call([q, th])[i]).ravel(order="F"))
                worst[fname] = max(worst.get(fname, 0.0), e)
    assert sorted(worst) == sorted(generator.KNOWN_FUNCTIONS)
    assert max(worst.values()) <= C_VS_CASADI_TOL, worst


def test_float_build_close_to_double(full):
    robot = symgen.load_robot("xu2008")
    model = symgen.build(robot)
    lib = ctypes.CDLL(str(full["float"]))
    worst = 0.0
    for q, th in random_states(robot, N_STATES, 2):
        for fname in ("step", "Jg", "Gv"):
            f = model.functions[fname]
            got = _eval_wrapper(lib, robot, fname, f, q, th, ctypes.c_float)
            for i, g in enumerate(got):
                worst = max(worst, rel_err(g, np.array(f.call([q, th])[i]).ravel(order="F")))
    assert worst <= FLOAT_VS_DOUBLE_TOL, worst


def test_null_arguments_are_rejected(full, tmp_path):
    lib = ctypes.CDLL(str(full["double"]))
    q = np.array([1.0, 0, 0, 0])
    assert lib.xu2008_eval_Jg(q.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), None, None) == -1
    committed = ctypes.CDLL(str(_compile_shared(GENERATED / "xu2008", tmp_path / "lib.so")))
    assert committed.xu2008_eval_fk(q.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), None, *[None] * 7) == -1
    assert committed.xu2008_eval_terms(q.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), None, None) == -1


def test_committed_c_matches_casadi(tmp_path):
    """The committed (default) folder: step and fk against CasADi."""
    robot = symgen.load_robot("xu2008")
    model = symgen.build(robot)
    lib = ctypes.CDLL(str(_compile_shared(GENERATED / "xu2008", tmp_path / "lib.so")))
    worst = 0.0
    for q, th in random_states(robot, 50, 6):
        for fname in generator.DEFAULT_FUNCTIONS:
            f = model.functions[fname]
            for i, g in enumerate(_eval_wrapper(lib, robot, fname, f, q, th, ctypes.c_double)):
                worst = max(worst, rel_err(g, np.array(f.call([q, th])[i]).ravel(order="F")))
    assert worst <= C_VS_CASADI_TOL, worst


def test_casadi_external_round_trip(full, tmp_path):
    """casadi.external loads the compiled expression code back into Python (CasADi's loader
    reads sparsity patterns as 64-bit casadi_int, so this build overrides the int choice)."""
    robot = symgen.load_robot("xu2008")
    model = symgen.build(robot)
    out = tmp_path / "libext.so"
    r = subprocess.run(["cc", "-O2", "-fPIC", "-shared", "-Dcasadi_int=long long",
                        str(full["double_dir"] / "xu2008_expr.c"), "-o", str(out), "-lm"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    ext = ca.external("xu2008_Jg", str(out))
    assert ext.name_in() == ["quat", "theta", "trig"]
    for q, th in random_states(robot, 20, 3):
        # the expression code's third input: cos, sin of each joint (what the glue computes)
        trig = np.ravel(np.column_stack([np.cos(th), np.sin(th)]))
        assert rel_err(ext(q, th, trig), model.Jg(q, th)) <= C_VS_CASADI_TOL


def test_two_robots_link_into_one_library(tmp_path):
    """Symbols carry the robot prefix: two generated robots link together."""
    other = random_robot_file(4, seed=11)
    gen_other = tmp_path / other.name
    generator.write_folder(generator.generate(other, "double"), gen_other)
    srcs = sorted(str(p) for p in (GENERATED / "xu2008").glob("*.c")) + sorted(str(p) for p in gen_other.glob("*.c"))
    srcs += [str(p) for p in runtime_sources()]
    out = tmp_path / "libboth.so"
    r = subprocess.run(["cc", *STRICT, "-fPIC", "-shared", f"-I{RUNTIME_INC}", f"-I{RUNTIME_INC.parent / 'src'}",
                        f"-I{GENERATED / 'xu2008'}",
                        f"-I{gen_other}", *srcs, "-o", str(out), "-lm"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    lib = ctypes.CDLL(str(out))
    assert lib.xu2008_eval_step and getattr(lib, f"{other.name}_eval_step")
    nm = subprocess.run(["nm", "-g", "--defined-only", str(out)], capture_output=True, text=True).stdout
    syms = [line.split()[-1] for line in nm.splitlines() if line.split()[1] in "TDRB"]
    # the robots' prefixes, and the one runtime both glues call (symgen_sincos) linked once
    assert all(s.startswith(("xu2008_", other.name + "_", "symgen_")) or s.startswith("_") for s in syms), syms
    assert any(s.startswith("xu2008_") for s in syms) and any(s.startswith(other.name + "_") for s in syms)


def test_random_robot_codegen_matches_casadi(tmp_path):
    robot = random_robot_file(5, seed=4, prismatic=True)
    gen = tmp_path / robot.name
    generator.write_folder(generator.generate(robot, "double", ["Jg"]), gen)
    lib = ctypes.CDLL(str(_compile_shared(gen, tmp_path / "lib.so")))
    model = symgen.build(robot)
    for q, th in random_states(robot, 30, 5):
        got = _eval_wrapper(lib, robot, "Jg", model.Jg, q, th, ctypes.c_double)[0]
        assert rel_err(got, np.array(model.Jg(q, th)).ravel(order="F")) <= C_VS_CASADI_TOL


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")
def test_cmake_fragment_exists():
    text = (GENERATED / "xu2008" / "CMakeLists.txt").read_text()
    assert "add_library(xu2008_model STATIC" in text
    assert "xu2008_expr.c" in (GENERATED / "xu2008" / "xu2008.mk").read_text()


# ----------------------------------------------------------------- the runtime's SYMGEN_MAX_N


def _compile_max_n_probe(tmp_path, *flags):
    """Compile and run a program printing SYMGEN_MAX_N as symgen.h defines it."""
    src = tmp_path / "probe.c"
    src.write_text('#include <stdio.h>\n#include "symgen.h"\nint main(void) { printf("%d\\n", SYMGEN_MAX_N); return 0; }\n')
    exe = tmp_path / "probe"
    r = subprocess.run(["cc", "-std=c99", f"-I{RUNTIME_INC}", *flags, str(src), "-o", str(exe)],
                       capture_output=True, text=True)
    return r, (subprocess.run([str(exe)], capture_output=True, text=True).stdout.strip() if r.returncode == 0 else None)


def test_max_n_bounds_are_read_from_the_runtime_header(tmp_path):
    """The default and the largest SYMGEN_MAX_N, as parsed, are what the C compiler sees."""
    from symgen.codegen import runtime_bounds

    b = runtime_bounds.max_n()
    assert b.header == str(RUNTIME_INC / "symgen.h")
    r, value = _compile_max_n_probe(tmp_path)
    assert r.returncode == 0 and int(value) == b.default, r.stderr
    r, value = _compile_max_n_probe(tmp_path, f"-DSYMGEN_MAX_N={b.largest}")
    assert r.returncode == 0 and int(value) == b.largest, r.stderr
    r, _ = _compile_max_n_probe(tmp_path, f"-DSYMGEN_MAX_N={b.largest + 1}")
    assert r.returncode != 0 and "SYMGEN_MAX_N must be in" in r.stderr
    with pytest.raises(runtime_bounds.RuntimeHeaderError, match="cannot read the runtime header"):
        runtime_bounds.max_n(tmp_path / "missing.h")
    (tmp_path / "other.h").write_text("#define SYMGEN_MAX_M 6\n")
    with pytest.raises(runtime_bounds.RuntimeHeaderError, match="no SYMGEN_MAX_N default"):
        runtime_bounds.max_n(tmp_path / "other.h")


def _robot_file(tmp_path, n):
    from symgen.random_robot import random_robot, robot_to_toml

    path = tmp_path / f"arm{n}.toml"
    path.write_text(robot_to_toml(random_robot(n, seed=3)))
    return path


@pytest.fixture(scope="module")
def above_default(tmp_path_factory):
    """A robot with one joint more than the runtime's default SYMGEN_MAX_N, generated by the CLI."""
    from symgen.codegen import runtime_bounds

    d = tmp_path_factory.mktemp("maxn")
    n = runtime_bounds.max_n().default + 1
    gen = d / "gen"
    r = _cli_generate(_robot_file(d, n), "--out", gen)
    return n, gen, r


def test_robot_above_the_default_max_n_is_generated_with_its_bound(above_default):
    n, gen, r = above_default
    assert r.returncode == 0, r.stderr
    note = r.stderr.strip().splitlines()
    assert len(note) == 1 and f"n = {n} joints, above the runtime's default SYMGEN_MAX_N" in note[0], note
    assert f"-DSYMGEN_MAX_N={n}" in note[0]
    name = f"random{n}_3"
    mk = (gen / f"{name}.mk").read_text()
    assert f"-ge {n} && echo $(SYMGEN_MAX_N) || echo {n}),{n})" in mk and "-DSYMGEN_MAX_N=$(SYMGEN_MAX_N)" in mk
    assert f'"N;{n}"' in (gen / "CMakeLists.txt").read_text()
    assert f"-DSYMGEN_MAX_N={n}" in (gen / "README.md").read_text()
    # the shipped robots need no bound of their own
    assert "SYMGEN_MAX_N :=" not in (GENERATED / "xu2008" / "xu2008.mk").read_text()


def test_robot_above_the_default_max_n_builds_with_its_make_fragment(above_default, tmp_path):
    n, gen, _ = above_default
    name = f"random{n}_3"
    main_c = tmp_path / "main.c"
    main_c.write_text(f'#include "{name}_model.h"\nint main(void) {{ return {name}_model.n == {n} ? 0 : 1; }}\n')
    (tmp_path / "Makefile").write_text(
        f"include {gen}/{name}.mk\n"
        f"app: main.c $({name.upper()}_SRC) $(SYMGEN_RUNTIME_SRC)\n"
        f"\t$(CC) -std=c99 -Wall -Werror $({name.upper()}_CFLAGS) $^ -o $@ -lm\n")
    r = subprocess.run(["make", "-s", f"SYMGEN_RUNTIME_DIR={ROOT / 'runtime_c'}", "app"], cwd=tmp_path,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert subprocess.run([str(tmp_path / "app")]).returncode == 0
    # without the bound the generated header says what to do
    r = subprocess.run(["cc", "-std=c99", f"-I{RUNTIME_INC}", f"-I{gen}", "-c", str(gen / f"{name}_model.c"),
                        "-o", str(tmp_path / "m.o")], capture_output=True, text=True)
    assert r.returncode != 0 and f"-DSYMGEN_MAX_N={n} or more" in r.stderr


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")
def test_robot_above_the_default_max_n_builds_with_its_cmake_file(above_default, tmp_path):
    n, gen, _ = above_default
    name = f"random{n}_3"
    build = tmp_path / "build"
    cfg = subprocess.run(["cmake", "-S", str(gen), "-B", str(build), f"-DSYMGEN_RUNTIME_DIR={ROOT / 'runtime_c'}"],
                         capture_output=True, text=True)
    assert cfg.returncode == 0, cfg.stdout + cfg.stderr
    b = subprocess.run(["cmake", "--build", str(build)], capture_output=True, text=True)
    assert b.returncode == 0, b.stdout + b.stderr
    assert (build / f"lib{name}_model.a").exists()


def test_robot_above_the_largest_max_n_is_refused(tmp_path):
    from symgen.codegen import runtime_bounds

    b = runtime_bounds.max_n()
    path = _robot_file(tmp_path, b.largest + 1)
    out = tmp_path / "gen"
    r = _cli_generate(path, "--out", out)
    assert r.returncode == 1 and r.stdout == "", r.stderr
    assert r.stderr.strip().splitlines() == [
        f"symgen generate: {path}: link: the arm has n = {b.largest + 1} joints; the C runtime supports at most "
        f"SYMGEN_MAX_N = {b.largest} ({b.header})"]
    assert not out.exists()


# ----------------------------------------------------------------- several end effectors


@pytest.fixture(scope="module")
def dualarm_gen(tmp_path_factory):
    """The shipped dual-arm robot (n = 14, k = 2), generated by the CLI."""
    gen = tmp_path_factory.mktemp("dualarm") / "gen"
    r = _cli_generate(ROOT / "symgen" / "robots" / "dualarm.toml", "--out", gen)
    assert r.returncode == 0, r.stderr
    return gen


def test_two_end_effectors_set_max_ee_and_max_m(dualarm_gen):
    """k = 2: the manifest's runtime_defines and both build fragments size the runtime for
    14 joints, 2 end effectors and the 15 task rows of the largest two-arm mode."""
    m = json.loads((dualarm_gen / "manifest.json").read_text())
    assert m["runtime_defines"] == {"SYMGEN_MAX_N": 14, "SYMGEN_MAX_EE": 2, "SYMGEN_MAX_M": 15}
    mk = (dualarm_gen / "dualarm.mk").read_text()
    # each size raised to the robot's (never lowered: several robots' fragments, the largest)
    for flag in ("SYMGEN_MAX_EE := $(if $(SYMGEN_MAX_EE),", "-ge 2 && echo $(SYMGEN_MAX_EE) || echo 2),2)",
                 "SYMGEN_MAX_M := $(if $(SYMGEN_MAX_M),", "-ge 15 && echo $(SYMGEN_MAX_M) || echo 15),15)",
                 "-DSYMGEN_MAX_EE=$(SYMGEN_MAX_EE)", "-DSYMGEN_MAX_M=$(SYMGEN_MAX_M)"):
        assert flag in mk, flag
    h = (dualarm_gen / "dualarm_model.h").read_text()
    assert "#define DUALARM_NEE 2" in h and "0: left_tool" in h and "1: right_tool" in h
    # the serial robot keeps the defaults: no runtime_defines, no bounds in its fragment
    assert "runtime_defines" not in json.loads((GENERATED / "xu2008" / "manifest.json").read_text())
    assert "SYMGEN_MAX_EE :=" not in (GENERATED / "xu2008" / "xu2008.mk").read_text()


def test_two_end_effectors_build_with_the_make_fragment(dualarm_gen, tmp_path):
    main_c = tmp_path / "main.c"
    main_c.write_text('#include "dualarm_model.h"\n'
                      "int main(void) { return (dualarm_model.n == 14 && dualarm_model.k == 2 && SYMGEN_MAX_EE == 2\n"
                      "                        && SYMGEN_MAX_M == 15) ? 0 : 1; }\n")
    (tmp_path / "Makefile").write_text(
        f"include {dualarm_gen}/dualarm.mk\n"
        "app: main.c $(DUALARM_SRC) $(SYMGEN_RUNTIME_SRC)\n"
        "\t$(CC) -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror $(DUALARM_CFLAGS) $^ -o $@ -lm\n")
    r = subprocess.run(["make", "-s", f"SYMGEN_RUNTIME_DIR={ROOT / 'runtime_c'}", "app"], cwd=tmp_path,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert subprocess.run([str(tmp_path / "app")]).returncode == 0
    # without SYMGEN_MAX_EE the generated header says what to do
    r = subprocess.run(["cc", "-std=c99", f"-I{RUNTIME_INC}", f"-I{dualarm_gen}", "-DSYMGEN_MAX_N=14", "-c",
                        str(dualarm_gen / "dualarm_model.c"), "-o", str(tmp_path / "m.o")], capture_output=True, text=True)
    assert r.returncode != 0 and "-DSYMGEN_MAX_EE=2 or more" in r.stderr


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")
def test_two_end_effectors_build_with_the_cmake_file(dualarm_gen, tmp_path):
    build = tmp_path / "build"
    cfg = subprocess.run(["cmake", "-S", str(dualarm_gen), "-B", str(build), f"-DSYMGEN_RUNTIME_DIR={ROOT / 'runtime_c'}"],
                         capture_output=True, text=True)
    assert cfg.returncode == 0, cfg.stdout + cfg.stderr
    b = subprocess.run(["cmake", "--build", str(build)], capture_output=True, text=True)
    assert b.returncode == 0, b.stdout + b.stderr
    # the runtime's compile definitions carry the robot's sizes (raised target properties)
    flags = [f.read_text() for f in build.rglob("flags.make")]
    assert flags and all("-DSYMGEN_MAX_EE=2" in f and "-DSYMGEN_MAX_M=15" in f and "-DSYMGEN_MAX_N=14" in f
                         for f in flags), flags
