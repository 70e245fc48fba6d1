"""Where a float run's end-effector error comes from (issue 12): the model terms' rounding.

    PYTHONPATH=. python target/float_terms_study.py [--runtime DIR] [--scenarios paper-4.3 ...]

Runs each scenario through the C planner (host builds, symgen.cbind) four ways and compares
each with the double run, with the metrics of target/float_study.py (compare_runs):

  float       the shipped float build (the float generated code, float runtime);
  libm+-1ulp  the same with every sine and cosine of the model moved by one ulp, up or
              down by a hash of the argument (what a libm within 1 ulp may do; picolibc's
              sinf/cosf on the M4F are within 1.18 ulp with 8% not correctly rounded): the
              joints' symgen_sincos in the glue, and any sinf/cosf left in the expression;
  rounded     the model terms computed in DOUBLE and rounded once to float (the most
              accurate terms a float planner can be given), the rest of the planner float;
  double, float inputs
              the DOUBLE build, given the scenario's inputs rounded to float (theta0, quat0,
              the targets: what a float build is given; dt, t_f, t_s kept), against the
              double build: the problem's own sensitivity at float input precision.

If `rounded` is no better than `float`, the error is the float representation of the model
terms, amplified by the conditioning of the task matrix and integrated open loop where the
mode leaves the orientation free; no float expression, libm or solve can remove it. If the
last column is as large, no planner that holds its inputs in float can get closer.
--runtime DIR runs with another runtime_c folder (e.g. `git archive <commit> runtime_c`).
"""
from __future__ import annotations

import argparse
import re
import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "target"))

import numpy as np  # noqa: E402
from float_study import compare_runs, run_c  # noqa: E402
from symgen.cbind import planner as cplanner  # noqa: E402
from symgen.cbind.build import build_library  # noqa: E402
from symgen.planning import backends  # noqa: E402
from symgen.planning.scenario import load_scenario  # noqa: E402

PERTURBED_LIBM_C = r"""
#include <math.h>
#include <stdint.h>
#include <string.h>
/* sinf / cosf moved by one ulp, up or down by a hash of the argument */
static float one_ulp(float x, float y)
{
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    u *= 2654435761u;
    u ^= u >> 15;
    return nextafterf(y, (u & 1u) ? INFINITY : -INFINITY);
}
float study_sinf(float x) { return one_ulp(x, sinf(x)); }
float study_cosf(float x) { return one_ulp(x + 1.0f, cosf(x)); }
/* the glue's symgen_sincos, moved the same way */
#include "symgen.h"
symgen_status_t study_sincos(float x, float *s, float *c)
{
    symgen_status_t st = symgen_sincos(x, s, c);
    if (st == SYMGEN_OK) {
        *s = one_ulp(x, *s);
        *c = one_ulp(x + 1.0f, *c);
    }
    return st;
}
"""

ROUNDED_TERMS_C = r"""
/* NAME_step with the DOUBLE expression: the inputs widened, the outputs rounded once */
#include <math.h>
#include "NAME_expr.h"
#define MAXW 4096
int NAME_d_step(const double **arg, double **res, int *iw, double *w, int mem);
const int *NAME_d_step_sparsity_in(int i);
const int *NAME_d_step_sparsity_out(int i);
int NAME_d_step_n_in(void);
int NAME_d_step_n_out(void);
int study_rounded_step(const float **arg, float **res)
{
    double in[MAXW], out[MAXW];
    const double *a[8];
    double *r[16];
    int i, j, off = 0, sz[16];
    for (i = 0; i < NAME_d_step_n_in(); ++i) {
        const int *sp = NAME_d_step_sparsity_in(i);
        a[i] = in + off;
        for (j = 0; j < sp[0] * sp[1]; ++j) {
            in[off + j] = (double)arg[i][j];
        }
        off += sp[0] * sp[1];
    }
    off = 0;
    for (i = 0; i < NAME_d_step_n_out(); ++i) {
        const int *sp = NAME_d_step_sparsity_out(i);
        sz[i] = sp[0] * sp[1];
        r[i] = out + off;
        off += sz[i];
    }
    if (NAME_d_step_n_in() > 2) {
        /* the third input, trig: cos and sin of every joint, in double (as the float glue
           computes them for the joints that rotate; the expression reads no others) */
        const int *sq = NAME_d_step_sparsity_in(0), *st = NAME_d_step_sparsity_in(1);
        double *t = in + sq[0] * sq[1] + st[0] * st[1];
        for (j = 0; j < st[0] * st[1]; ++j) {
            t[2 * j] = cos((double)arg[1][j]);
            t[2 * j + 1] = sin((double)arg[1][j]);
        }
    }
    if (NAME_d_step(a, r, 0, 0, 0) != 0) {
        return 1;
    }
    for (i = 0; i < NAME_d_step_n_out(); ++i) {
        for (j = 0; j < sz[i]; ++j) {
            res[i][j] = (float)r[i][j];
        }
    }
    return 0;
}
"""


def variant_folder(kind: str, name: str, gen_d: Path, gen_f: Path, tmp: Path) -> tuple[Path, list[Path]]:
    """A copy of the float generated folder for `kind`, and the extra sources it needs."""
    out = tmp / kind / name
    shutil.copytree(gen_f, out)
    expr = out / f"{name}_expr.c"
    if kind == "libm+-1ulp":
        code = re.sub(r"\bsinf\(", "study_sinf(", re.sub(r"\bcosf\(", "study_cosf(", expr.read_text()))
        expr.write_text(code.replace("#include <math.h>", "#include <math.h>\nfloat study_sinf(float);\n"
                                     "float study_cosf(float);", 1))
        glue = out / f"{name}_model.c"
        gcode = glue.read_text()
        if gcode.count("symgen_sincos(") < 1 and not re.search(r"\b(sin|cos)f\(", code):
            raise SystemExit(f"{glue}: neither symgen_sincos nor sinf/cosf found to perturb")
        glue.write_text(gcode.replace("symgen_sincos(", "study_sincos(").replace(
            f'#include "{name}_expr.h"', f'#include "{name}_expr.h"\n'
            'symgen_status_t study_sincos(float x, float *s, float *c);', 1))
        extra = tmp / kind / "libm.c"
        extra.write_text(PERTURBED_LIBM_C)
        return out, [extra]
    # rounded: the double expression under a d_ prefix, called from the float glue
    # renamed copy: without its own header's include (the generated file includes
    # <name>_expr.h for its prototypes; the copy's functions are declared where it is used)
    dcode = (gen_d / f"{name}_expr.c").read_text().replace(f'#include "{name}_expr.h"\n', "")
    dcode = dcode.replace(f"{name}_", f"{name}_d_")
    dcode = re.sub(r"\bcasadi_real\b", "double", dcode).replace("#define double double", "")
    (tmp / kind / f"{name}_d_expr.c").write_text(dcode)
    glue = out / f"{name}_model.c"
    call = f"({name}_step(arg, res, 0, 0, 0) == 0)"
    text = glue.read_text()
    if text.count(call) < 1:
        raise SystemExit(f"{glue}: the step call {call} was not found")
    glue.write_text(text.replace(call, "(study_rounded_step(arg, res) == 0)").replace(
        f'#include "{name}_expr.h"', f'#include "{name}_expr.h"\nint study_rounded_step(const float **arg, float **res);', 1))
    wrapper = tmp / kind / "rounded.c"
    wrapper.write_text(ROUNDED_TERMS_C.replace("NAME", name))
    return out, [tmp / kind / f"{name}_d_expr.c", wrapper]


def run_double_float_inputs(sc, gen_d: Path, runtime: Path | None, cache: Path) -> dict:
    """The double build from the scenario's inputs rounded to float (not the timing: the
    float build checks t_f / dt in its own precision)."""
    def f32(v):
        return np.asarray(v, dtype=np.float32).astype(float)
    cfg = {k: (f32(v) if isinstance(v, (float, np.ndarray)) and k not in ("dt", "t_f", "t_s") else v)
           for k, v in backends.c_config(sc).items()}
    lib = build_library(gen_d, precision="double", cache_dir=cache, runtime_dir=runtime)
    return cplanner.run(lib, f"{sc.robot.name}_model", cfg, f32(sc.theta0), f32(sc.quat0),
                        limits=(sc.robot.lower_limits, sc.robot.upper_limits))


KINDS = ("float", "libm+-1ulp", "rounded", "double, float inputs")


def study(scenarios, runtime: Path | None = None, kinds=KINDS) -> dict:
    """{scenario: {kind: compare_runs(...) of that variant against the double run}}."""
    out = {}
    with tempfile.TemporaryDirectory(prefix="float_terms-") as tmp:
        tmp = Path(tmp)
        cache = tmp / "cache"
        for sname in scenarios:
            sc = load_scenario(sname)
            name = sc.robot.name
            gen_d, gen_f = ROOT / "generated" / name, ROOT / "generated" / f"{name}_float"
            d = run_c(sc, gen_d, "double", runtime, cache)
            out[sname] = {}
            for kind in kinds:
                if kind == "float":
                    f = run_c(sc, gen_f, "float", runtime, cache)
                elif kind == "double, float inputs":
                    f = run_double_float_inputs(sc, gen_d, runtime, cache)
                else:
                    folder, extra = variant_folder(kind, name, gen_d, gen_f, tmp / sname)
                    f = run_c(sc, folder, "float", runtime, cache, extra_sources=extra)
                out[sname][kind] = compare_runs(sc, d, f)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenarios", nargs="+", default=[f"paper-4.{i}" for i in range(1, 6)])
    ap.add_argument("--runtime", type=Path, help="runtime_c folder (default: this checkout's)")
    args = ap.parse_args(argv)
    print("| scenario | " + " | ".join(f"{k}: qdot / final mm / final deg" for k in KINDS) + " |")
    print("| --- |" + " --- |" * len(KINDS))
    for sname in args.scenarios:
        res = study([sname], args.runtime)[sname]
        cells = [f"{c['qdot_err']:.2g} / {c.get('pos_err_mm', float('nan')):.2g} / "
                 f"{c.get('ori_err_deg', float('nan')):.2g}" for c in (res[k] for k in KINDS)]
        print(f"| {sname} | " + " | ".join(cells) + " |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
