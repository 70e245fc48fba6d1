"""Flight-code quality gates on runtime_c/ and generated/ (issue 4):

- the flight warning set with -Werror, host gcc and arm-none-eabi-gcc, double and float;
- gcc -fanalyzer clean;
- cppcheck --enable=all clean (documented suppressions only), MISRA addon as an advisory
  report (build/c_quality/misra-*.txt, never failing);
- the runtime's C unit tests (runtime_c/tests) under ASan + UBSan and under valgrind;
- no allocation or stdio in the linked host planner library;
- a bounded libFuzzer run over the planner API (fuzz/).

Tools are installed on first use by tools/ensure-apt.sh. Build output: build/c_quality/.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ENSURE_APT = ROOT / "tools" / "ensure-apt.sh"
OUT = ROOT / "build" / "c_quality"


def runtime_sources() -> list[Path]:
    """The runtime's sources: the one list, runtime_c/sources.mk (lines "    src/<file>.c")."""
    text = (ROOT / "runtime_c" / "sources.mk").read_text()
    found = [ROOT / "runtime_c" / m for m in re.findall(r"^\s+(src/\S+\.c)", text, flags=re.M)]
    if not found:
        raise RuntimeError("runtime_c/sources.mk lists no sources")
    return found


RUNTIME_SRC = runtime_sources()
RUNTIME_INC = ROOT / "runtime_c" / "include"
GEN = {"double": ROOT / "generated" / "xu2008", "float": ROOT / "generated" / "xu2008_float"}
DEFS = {"double": [], "float": ["-DSYMGEN_USE_FLOAT", "-DSYMGEN_MAX_N=6"]}
WARN = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion", "-Wshadow",
        "-Wdouble-promotion", "-Werror"]
ARM_CPU = {"float": ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"],
           "double": ["-mcpu=cortex-m7", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv5-d16"]}
JOBS = max(1, min(4, os.cpu_count() or 1))


def ensure_apt(*packages: str) -> None:
    r = subprocess.run(["sh", str(ENSURE_APT), *packages], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.fail(f"tools/ensure-apt.sh {' '.join(packages)} failed:\n{r.stdout}\n{r.stderr}")


def run(cmd: list[str], timeout: float = 900, check: bool = True, **kw) -> subprocess.CompletedProcess:
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=timeout, **kw)
    if check and r.returncode != 0:
        pytest.fail(f"{' '.join(map(str, cmd))} exited {r.returncode}\n--- stdout\n{r.stdout[-8000:]}\n"
                    f"--- stderr\n{r.stderr[-8000:]}")
    return r


def sources(precision: str) -> list[Path]:
    return RUNTIME_SRC + sorted(GEN[precision].glob("*.c"))


def compile_all(cc: str, flags: list[str], precision: str, outdir: Path) -> list[str]:
    """Compile every runtime + generated source; returns the failures (with their output)."""
    outdir.mkdir(parents=True, exist_ok=True)

    def one(src: Path):
        cmd = [cc, *flags, *DEFS[precision], f"-I{RUNTIME_INC}", f"-I{GEN[precision]}",
               "-c", str(src), "-o", str(outdir / (src.stem + ".o"))]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
        return None if r.returncode == 0 and not r.stderr.strip() else f"{src.name}:\n{r.stderr}"

    with ThreadPoolExecutor(JOBS) as ex:
        return [f for f in ex.map(one, sources(precision)) if f]


# ---------------------------------------------------------------- compilers

@pytest.mark.parametrize("precision", ["double", "float"])
def test_strict_warnings_host_gcc(precision):
    fails = compile_all("gcc", WARN + ["-O2"], precision, OUT / f"host-{precision}")
    assert not fails, "\n".join(fails)


@pytest.mark.parametrize("precision", ["double", "float"])
def test_strict_warnings_arm_none_eabi_gcc(precision):
    ensure_apt("gcc-arm-none-eabi", "libnewlib-arm-none-eabi")
    fails = compile_all("arm-none-eabi-gcc", WARN + ["-O2"] + ARM_CPU[precision], precision,
                        OUT / f"arm-{precision}")
    assert not fails, "\n".join(fails)


@pytest.mark.parametrize("precision", ["double", "float"])
def test_gcc_fanalyzer(precision):
    fails = compile_all("gcc", ["-std=c99", "-O2", "-fanalyzer", "-Werror"], precision,
                        OUT / f"analyzer-{precision}")
    assert not fails, "\n".join(fails)


# ---------------------------------------------------------------- cppcheck

# Suppressions, each with its reason:
CPPCHECK_SUPPRESS = [
    # The runtime is a library: its public functions are called by firmware, bindings and
    # tests that are not part of the checked set.
    "unusedFunction",
    # System headers (<math.h>, <stddef.h>...) are deliberately not given to cppcheck.
    "missingIncludeSystem",
]


@pytest.mark.parametrize("precision", ["double", "float"])
def test_cppcheck(precision):
    ensure_apt("cppcheck")
    OUT.mkdir(parents=True, exist_ok=True)
    files = RUNTIME_SRC + [GEN[precision] / "xu2008_model.c", GEN[precision] / "xu2008_dls.c"]
    # (no -j: cppcheck skips the unusedFunction check when it runs in parallel)
    cmd = ["cppcheck", "--enable=all", "--std=c99", "--error-exitcode=1", "--inline-suppr", "-q",
           f"-I{RUNTIME_INC}", f"-I{GEN[precision]}", *DEFS[precision],
           *[f"--suppress={s}" for s in CPPCHECK_SUPPRESS], *map(str, files)]
    r = run(cmd, check=False)
    assert r.returncode == 0 and not r.stderr.strip(), r.stderr


def test_cppcheck_misra_advisory(tmp_path):
    """MISRA C:2012 addon as an advisory report (rule ids only: the rule texts are not
    shipped with cppcheck); the test records the count and never fails on findings. The
    addon's dump and ctu-info files go to a fresh build folder: without one cppcheck writes
    them next to the sources, into generated/, where the up-to-date check of the committed
    code (run in parallel) would see them."""
    ensure_apt("cppcheck")
    OUT.mkdir(parents=True, exist_ok=True)
    files = RUNTIME_SRC + [GEN["double"] / "xu2008_model.c", GEN["double"] / "xu2008_dls.c"]
    r = run(["cppcheck", "--addon=misra", "--std=c99", "-q", f"--cppcheck-build-dir={tmp_path}", f"-I{RUNTIME_INC}",
             f"-I{GEN['double']}", "--suppress=missingIncludeSystem", *map(str, files)], check=False)
    report = OUT / "misra-double.txt"
    report.write_text(r.stderr)
    rules: dict[str, int] = {}
    for m in re.finditer(r"\[misra-c2012-([0-9.]+)\]", r.stderr):
        rules[m.group(1)] = rules.get(m.group(1), 0) + 1
    print(f"\nMISRA advisory: {sum(rules.values())} findings in {len(rules)} rules "
          f"(report {report.relative_to(ROOT)}): "
          + ", ".join(f"{k}: {v}" for k, v in sorted(rules.items(), key=lambda kv: -kv[1])))


# ---------------------------------------------------------------- generated kernels

def test_source_list_is_complete():
    """Every runtime_c/src/*.c is in the one source list (runtime_c/sources.mk), once."""
    listed = [p.name for p in RUNTIME_SRC]
    assert len(listed) == len(set(listed)), listed
    assert set(listed) == {p.name for p in (ROOT / "runtime_c" / "src").glob("*.c")}


def test_unrolled_kernels_are_generated():
    """runtime_c/src/kernels_unrolled.h is exactly what runtime_c/gen_kernels.py writes."""
    r = run([sys.executable, ROOT / "runtime_c" / "gen_kernels.py", "--check"], check=False)
    assert r.returncode == 0, r.stderr


# ---------------------------------------------------------------- runtime unit tests

RT_TESTS = ROOT / "runtime_c" / "tests"
# runtime_c/tests/Makefile runs ./$(BUILD)/test_*: BUILD must be relative to that folder.
RT_BUILD = os.path.relpath(OUT / "runtime-tests", RT_TESTS)


def _passed_line(out: str) -> str:
    lines = [x for x in out.splitlines() if re.fullmatch(r"\d+ passed, \d+ failed", x.strip())]
    assert lines, out[-3000:]
    return lines[-1]


def test_runtime_unit_tests_asan_ubsan():
    r = run(["make", "-C", RT_TESTS, f"BUILD={RT_BUILD}", "asan"])
    lines = [x for x in r.stdout.splitlines() if re.fullmatch(r"\d+ passed, \d+ failed", x.strip())]
    assert len(lines) == 2 and all(x.endswith(" 0 failed") for x in lines), r.stdout[-3000:]
    assert "runtime error" not in r.stdout + r.stderr
    assert "ERROR: AddressSanitizer" not in r.stdout + r.stderr


@pytest.mark.parametrize("config", ["double", "float"])
def test_runtime_unit_tests_valgrind(config):
    ensure_apt("valgrind")
    exe = OUT / "runtime-tests" / f"test_{config}"
    run(["make", "-C", RT_TESTS, f"BUILD={RT_BUILD}", f"{RT_BUILD}/test_{config}"])
    r = run(["valgrind", "--error-exitcode=99", "--leak-check=full", "--errors-for-leak-kinds=all",
             "--track-origins=yes", "-q", exe])
    assert _passed_line(r.stdout).endswith(" 0 failed")
    assert r.stderr.strip() == "", r.stderr


# ---------------------------------------------------------------- linked library

def test_no_malloc_free_printf_in_host_library():
    """The host planner library (runtime + generated model, gcc -O2) has no allocation and
    no stdio: the only external references are libm and memcpy/memset."""
    fails = compile_all("gcc", ["-std=c99", "-O2"], "double", OUT / "lib-double")
    assert not fails, "\n".join(fails)
    objs = sorted((OUT / "lib-double").glob("*.o"))
    lib = OUT / "libsymgen_planner_host.a"
    lib.unlink(missing_ok=True)
    run(["ar", "rcs", lib, *objs])
    out = run(["nm", "-A", lib]).stdout
    undefined = {x.split()[-1] for x in out.splitlines() if " U " in x}
    defined = {x.split()[-1] for x in out.splitlines() if len(x.split()) >= 3 and x.split()[-2] in "TtDdBbRr"}
    external = undefined - defined
    forbidden = {"malloc", "calloc", "realloc", "free", "aligned_alloc", "posix_memalign",
                 "printf", "fprintf", "sprintf", "snprintf", "vprintf", "vfprintf", "puts",
                 "putchar", "fputs", "fputc", "fwrite", "fopen", "exit", "abort", "__assert_fail"}
    assert not external & forbidden, sorted(external & forbidden)
    # and the linker's own _GLOBAL_OFFSET_TABLE_ (the assembler names it where PIE code takes
    # an external function's address: the generated wrappers hand their CasADi function on)
    allowed = {"sin", "cos", "sincos", "sqrt", "atan2", "hypot", "floor", "fabs", "memcpy", "memset",
               "memmove", "_GLOBAL_OFFSET_TABLE_"}
    assert external <= allowed, sorted(external - allowed)


# ---------------------------------------------------------------- fuzzing

def test_fuzz_planner_bounded_run():
    """A few seconds of libFuzzer per precision over the committed seed corpus: no crash,
    no sanitizer report, no property violation (fuzz/fuzz_planner.c)."""
    ensure_apt("clang", "libclang-rt-14-dev")
    seconds = os.environ.get("SYMGEN_FUZZ_SECONDS", "5")
    r = run(["make", "-C", ROOT / "fuzz", f"SECONDS={seconds}", "run"], timeout=1800)
    out = r.stdout + r.stderr
    assert "ERROR:" not in out and "SUMMARY:" not in out, out[-4000:]
    done = re.findall(r"Done (\d+) runs", out)
    assert len(done) == 2 and all(int(d) > 100 for d in done), out[-2000:]
    print("\nfuzz runs: " + ", ".join(done))


def test_property_extremes_every_public_function():
    """fuzz/properties.c under ASan + UBSan, double and float (issue 12): every public
    function called with finite inputs across the whole range of the precision (denormals
    to the largest value, both signs), one argument at a time and whole vectors scaled,
    the planner also with a mode switch; after every call: a documented status, on OK every
    output finite and in its domain (unit quaternions, rotations, limits), on an error the
    documented state unchanged. No check may fail."""
    ensure_apt("clang", "libclang-rt-14-dev")
    r = run(["make", "-C", ROOT / "fuzz", "properties"], timeout=1800)
    out = r.stdout + r.stderr
    assert "runtime error" not in out and "ERROR:" not in out, out[-4000:]
    lines = re.findall(r"properties \((double|float)\): (\d+) passed, (\d+) failed", out)
    assert sorted(p for p, _, _ in lines) == ["double", "float"], out[-2000:]
    for p, ok, bad in lines:
        print(f"\nproperties {p}: {ok} passed, {bad} failed")
        assert int(bad) == 0 and int(ok) > 20000
