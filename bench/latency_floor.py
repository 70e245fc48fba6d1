"""The data-dependent core of one planner step (issue 13): how fast a step could be if all
but its core were free.

A step's model terms (the expression code) need the state the last step left; its DLS solve
needs those terms; the next state needs the solve. bench/src/latency_floor.c times these as
dependency chains, each call waiting for the last one's result, in one process for each
build, for a scenario whose mode's task matrix is J_g itself (a free base and every
end-effector task, e.g. mode 1: paper-4.1, the default, or dualarm-dual-pose):

- terms: the step terms alone (the joints' sin/cos and the expression code);
- dls:   the mode's DLS solve alone (factor, sigma, forward substitution, apply);
- core:  terms, then the DLS on their J_g, then the next joints from its qdot: the part of a
         step that no reordering of the code can overlap with itself;
- step:  symgen_planner_step.

Builds: the package's flags (symgen.cbind.build: BASE_FLAGS and host_isa_flags, linked
statically); when the package adds -mavx here, the same without it (SSE2, x86-64's baseline)
and with -march=x86-64-v2 (SSE4.2 without AVX); and the strongest host variant of
bench/flags_study.py. Each binary runs `--repeats` times, alternating; the
table keeps the best ns per call of each part.

    .venv/bin/python bench/latency_floor.py [--scenario paper-4.1] [--repeats 5]
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import clib  # noqa: E402
import common  # noqa: E402
import flags_study  # noqa: E402

DRIVER = common.SRC / "latency_floor.c"
PARTS = ("terms", "dls", "core", "step")


def builds() -> dict[str, tuple[str, list[str]]]:
    """label -> (compiler, flags) of the builds to time."""
    from symgen.cbind.build import BASE_FLAGS, host_isa_flags

    base = [f for f in BASE_FLAGS if f not in ("-fPIC", "-shared")]
    isa = host_isa_flags(common.CC)
    out = {"package": (common.CC, base + isa)}
    if isa:
        # the same code in the legacy SSE encodings: x86-64's baseline, and x86-64-v2 (SSE4.2,
        # no AVX: the default -march of some distributions' compilers)
        out["package, SSE2 encoding"] = (common.CC, base)
        out["package, x86-64-v2 (SSE4.2)"] = (common.CC, base + ["-march=x86-64-v2"])
    strong = flags_study.strongest_host_variant()
    cc = flags_study.HOST_CC.get(strong.split("_", 1)[0], common.CC)
    out["strongest"] = (cc, base + isa + flags_study.HOST_VARIANTS[strong])
    return out


def compile_driver(label: str, cc: str, flags: list[str], gen: Path, defines: list[str]) -> Path:
    """The driver for gen's model (its build-size defines: the planner file's struct layout)."""
    from symgen.cbind.build import RUNTIME_DIR, runtime_sources

    prefix = common.manifest(gen)["robot"]
    exe = common.BUILD / "latency-floor" / prefix / ("driver-" + "".join(ch if ch.isalnum() else "_" for ch in label))
    exe.parent.mkdir(parents=True, exist_ok=True)
    srcs = [DRIVER, common.SRC / "bench_timing.c", *runtime_sources(), *sorted(gen.glob("*.c"))]
    model = [f'-DLF_MODEL_HEADER="{prefix}_model.h"', f"-DLF_MODEL={prefix}_model", *[f"-D{d}" for d in defines]]
    cmd = [cc, *flags, *model, f"-I{RUNTIME_DIR / 'include'}", f"-I{RUNTIME_DIR / 'src'}", f"-I{gen}",
           *map(str, srcs), "-o", str(exe), "-lm"]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return exe


def run(repeats: int = 5, quick: bool = False, scenario: str = "paper-4.1") -> dict:
    from symgen.planning.scenario import load_scenario

    sc = load_scenario(scenario)
    gen = common.model_dir(sc.robot.name)
    lib = clib.build(gen, "latency-floor")
    init = common.BUILD / "latency-floor" / f"planner_init-{sc.name}.bin"
    init.parent.mkdir(parents=True, exist_ok=True)
    init.write_bytes(lib.planner(sc).init)
    defines = lib.defines   # every -D of the library (bench/clib.py build), the build sizes too
    variants = builds()
    exes = {label: compile_driver(label, cc, fl, gen, defines) for label, (cc, fl) in variants.items()}
    best = {label: {p: float("inf") for p in PARTS} for label in exes}
    with common.pinned_cpu():   # the drivers inherit the pinning
        for _ in range(1 if quick else repeats):
            for label, exe in exes.items():
                out = json.loads(subprocess.run([str(exe), str(init)], check=True, capture_output=True,
                                                text=True).stdout)
                for p in PARTS:
                    best[label][p] = min(best[label][p], out[f"{p}_ns"])
    flags = {label: f"{Path(cc).name} {' '.join(fl)}" for label, (cc, fl) in variants.items()}
    return {"scenario": sc.name, "repeats": 1 if quick else repeats, "best_ns": best, "flags": flags,
            "loadavg": common.load_average()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--scenario", default="paper-4.1",
                    help="a scenario whose mode's task matrix is J_g (free base, every end-effector task)")
    a = ap.parse_args(argv)
    print(json.dumps(run(a.repeats, a.quick, a.scenario), indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
