"""Generate runtime_c/src/kernels_unrolled.h: the DLS kernels of src/symgen_linalg.c
unrolled for fixed task dimensions (default m = 6, the paper modes).

The loop kernels (symgen_k_forward, _backward, _dot, _sigma, _av) are the definition; these
are the same floating-point operations in the same order (every sum from 0, terms in
ascending index order unless the loop kernel says otherwise, the long sums over SUM_ACC
independent accumulators as the loops split them, multiplications by the reciprocal pivots
in the solves), written out so that the compiler keeps everything in registers.
They exist because a measurement showed that this pays (runtime_c/README.md "Kernels"):
the loop kernels cost about 5,000 more x86 instructions per paper step.

    python runtime_c/gen_kernels.py            rewrite src/kernels_unrolled.h
    python runtime_c/gen_kernels.py --check    exit 1 if the file is not what this writes

runtime_c/tests/test_linalg.c checks the unrolled kernels against the loop kernels bit for bit.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # the symgen package of this checkout
from symgen.codegen.dls_kernels import SUM_ACC, acc_sum_expr as _acc_sum, sum_expr as _sum  # noqa: E402

OUT = Path(__file__).resolve().parent / "src" / "kernels_unrolled.h"
SIZES = (6, 9, 12, 15)  # the m-only DLS kernels (solves, sigma, dot): every task dimension of the
                        # mode table; those above 6 only in builds whose SYMGEN_MAX_M holds them
                        # (several end effectors), so a serial arm's firmware carries m = 6 only,
                        # and up to SYMGEN_UNROLL_MAX_M (internal.h; default SYMGEN_MAX_M)
AV_SIZES = (3, 6)     # y = A x for an r x n matrix: the task rows (m = 6) and w_0 = J_lm_w qdot (3)
# The QR factor of [A^T; lambda I] and its apply depend on n as well: symgen generate writes
# them for each robot's n (symgen/codegen/dls_kernels.py, the model's `dls` table).


# cppcheck 2.10's whole-program pass (ctuArrayIndex) takes a caller's buffer size from the
# float build and the offset from the double build when it checks all configurations: a
# false positive; the indices are constants below m and m * m.
CTU_SUPPRESS = "    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */"


def _substitute(m: int, name: str, rhs: str, var: str, rows, cols, l_index) -> str:
    """One triangular substitution (forward or backward): var_i = (rhs[i] - sum L * var_k) * rd[i]."""
    head = f"static inline void symgen_k_{name}_{m}("
    lines = [f"{head}const symgen_real *L, const symgen_real *rd, const symgen_real *{rhs},",
             f"{' ' * len(head)}symgen_real *{var})", "{"]
    for i in rows:
        s = _sum([f"L[{l_index(i, k)}] * {var}{k}" for k in cols(i)])
        lines.append(CTU_SUPPRESS)
        lines.append(f"    const symgen_real {var}{i} = ({rhs}[{i}] - {s}) * rd[{i}];")
    lines += [f"    {var}[{i}] = {var}{i};" for i in range(m)]
    lines.append("}")
    return "\n".join(lines)


def _forward(m: int) -> str:
    return _substitute(m, "forward", "b", "y", range(m), range, lambda i, k: i + m * k)


def _backward(m: int) -> str:
    return _substitute(m, "backward", "y", "x", reversed(range(m)), lambda i: range(i + 1, m),
                       lambda i, k: k + m * i)


def _sigma(m: int) -> str:
    """symgen_k_sigma_loops written out (same operations): W = R^-1 from L and rd, the start
    e_k0 (k0 the first row of W of the largest norm), then the sweeps y = W (W^T x) as
    independent sums (no substitution chain), x = y * (1 / |y|); mu = 1 / |y| of the last."""
    L = [f"static inline symgen_status_t symgen_k_sigma_{m}(const symgen_real *L, const symgen_real *rd, symgen_real lambda_c2,",
         f"{' ' * 46}symgen_real eps, symgen_real *sigma)", "{", "    symgen_real best;", "    symgen_real s;",
         "    symgen_real ny;", "    int k0;", "    int it;"]
    for j in range(m):
        L.append(f"    const symgen_real w{j}_{j} = rd[{j}];")
        for i in range(j - 1, -1, -1):
            L.append(f"    const symgen_real w{i}_{j} = -(rd[{i}] * {_sum([f'L[{k + m * i}] * w{k}_{j}' for k in range(j, i, -1)])});")
    L += ["    {", "        /* the bound (symgen_k_sigma_bound): when it shows sigma >= eps, no sweeps */",
          f"        const symgen_real wf2 = {_acc_sum([f'w{i}_{j} * w{i}_{j}' for j in range(m) for i in range(j + 1)])};",
          f"        const symgen_real rf2 = {_acc_sum([f'L[{k + m * i}] * L[{k + m * i}]' for i in range(m) for k in range(i, m)])};",
          f"        if (symgen_k_sigma_bound({m}, wf2, rf2, lambda_c2, eps, sigma)) {{",
          "            return SYMGEN_OK;", "        }", "    }"]
    L += [f"    symgen_real x{i};" for i in range(m)]
    L += ["    /* the start x = e_k0, k0 the first row of W with the largest norm */",
          "    best = -SYMGEN_R(1.0);", "    k0 = 0;"]
    for i in range(m):
        L += [f"    s = {_sum([f'w{i}_{j} * w{i}_{j}' for j in range(i, m)])};", "    if (s > best) {"]
        L += ["        best = s;"] if i < m - 1 else []   # the last row's is not compared again
        L += [f"        k0 = {i};", "    }"]
    L += [f"    x{i} = (k0 == {i}) ? SYMGEN_R(1.0) : SYMGEN_R(0.0);" for i in range(m)]
    L += ["    ny = SYMGEN_R(0.0);", "    for (it = 0; it < SYMGEN_SIGMA_ITERATIONS; ++it) {"]
    L += [f"        const symgen_real z{j} = {_sum([f'w{i}_{j} * x{i}' for i in range(j + 1)])};" for j in range(m)]
    L += [f"        const symgen_real y{i} = {_sum([f'w{i}_{j} * z{j}' for j in range(i, m)])};" for i in range(m)]
    L += ["        symgen_real rn;",
          f"        ny = SYMGEN_SQRT({_sum([f'y{i} * y{i}' for i in range(m)])});",
          "        if (!SYMGEN_IS_FINITE(ny) || !(ny > SYMGEN_R(0.0))) {", "            return SYMGEN_ERR_FACTOR;", "        }",
          "        rn = SYMGEN_R(1.0) / ny;"]
    L += [f"        x{i} = y{i} * rn;" for i in range(m)]
    L += ["    }", "    return symgen_k_sigma_finish(SYMGEN_R(1.0) / ny, lambda_c2, sigma);", "}"]
    return "\n".join(L)


def _av(m: int) -> str:
    """y = A x, A m x n (leading dimension m): the m sums accumulate together over the
    columns, each still from 0 in column order."""
    lines = [f"static inline void symgen_k_av_{m}(int n, const symgen_real *A, const symgen_real *x, symgen_real *y)", "{"]
    lines += [f"    symgen_real y{i} = Z;" for i in range(m)]
    lines += ["    int j;", "    for (j = 0; j < n; ++j) {", "        const symgen_real q = x[j];",
              f"        const symgen_real *a = &A[{m} * j];"]
    lines += [f"        y{i} += a[{i}] * q;" for i in range(m)]
    lines += ["    }"] + [f"    y[{i}] = y{i};" for i in range(m)] + ["}"]
    return "\n".join(lines)


def _dot(m: int) -> str:
    return "\n".join([f"static inline symgen_real symgen_k_dot_{m}(const symgen_real *a, const symgen_real *x)", "{",
                      f"    return {_sum([f'a[{i}] * x[{i}]' for i in range(m)])};", "}"])


DISPATCH = {
    # name: (return type, parameters without m, arguments, body on a hit)
    "forward": ("int", "const symgen_real *L, const symgen_real *rd, const symgen_real *b, symgen_real *y",
                "L, rd, b, y", "symgen_k_forward_{m}({args});\n        return 1;"),
    "backward": ("int", "const symgen_real *L, const symgen_real *rd, const symgen_real *y, symgen_real *x",
                 "L, rd, y, x", "symgen_k_backward_{m}({args});\n        return 1;"),
    "dot": ("int", "const symgen_real *a, const symgen_real *x, symgen_real *out", "a, x",
            "*out = symgen_k_dot_{m}({args});\n        return 1;"),
    "sigma": ("int", "const symgen_real *L, const symgen_real *rd, symgen_real lambda_c2, "
              "symgen_real eps, symgen_real *sigma, symgen_status_t *st", "L, rd, lambda_c2, eps, sigma",
              "*st = symgen_k_sigma_{m}({args});\n        return 1;"),
    "av": ("int", "int n, const symgen_real *A, const symgen_real *x, symgen_real *y", "n, A, x, y",
           "symgen_k_av_{m}({args});\n        return 1;"),
}


def params_names(params: str) -> list[str]:
    """The parameter names of a C parameter list."""
    return [p.split()[-1].lstrip("*") for p in params.split(",")]


def _dispatch(name: str, sizes) -> str:
    """symgen_k_<name>_fixed(m, ...): run the unrolled kernel when there is one for m (1),
    else 0 (the caller runs its loops). -DSYMGEN_KERNELS_LOOPS_ONLY turns them off (to
    measure what the unrolling saves: runtime_c/README.md "Kernels")."""
    ret, params, args, body = DISPATCH[name]
    lines = [f"static inline {ret} symgen_k_{name}_fixed(int m, {params})", "{",
             "#ifndef SYMGEN_KERNELS_LOOPS_ONLY"]
    for m in (AV_SIZES if name == "av" else sizes):
        guard = m > 6 and name != "av"
        lines += ([f"#if (SYMGEN_MAX_M >= {m}) && (SYMGEN_UNROLL_MAX_M >= {m})"] if guard else []) + [
            f"    if (m == {m}) {{", "        " + body.format(m=m, args=args), "    }"] + (["#endif"] if guard else [])
    lines += ["#else", "    (void)m;"] + [f"    (void){a.strip()};" for a in params_names(params)] + ["#endif", "    return 0;", "}"]
    return "\n".join(lines)


def render(sizes=SIZES) -> str:
    parts = ["/* Generated by runtime_c/gen_kernels.py; do not edit (regenerate instead).",
             " * The DLS kernels of symgen_linalg.c unrolled for m = " + ", ".join(map(str, sizes))
             + " (and A x for " + ", ".join(map(str, AV_SIZES)) + " rows): the same operations",
             " * in the same order as the loop kernels (see gen_kernels.py). Included by symgen_linalg.c only. */",
             "#ifndef SYMGEN_KERNELS_UNROLLED_H", "#define SYMGEN_KERNELS_UNROLLED_H", "",
             '#include "internal.h"', "",
             f"#if SYMGEN_SUM_ACC != {SUM_ACC}",
             f"#error \"kernels_unrolled.h is written for SYMGEN_SUM_ACC {SUM_ACC} (runtime_c/gen_kernels.py)\"",
             "#endif", "",
             "#define Z SYMGEN_R(0.0)", ""]
    for m in sizes:
        parts += [f"#if (SYMGEN_MAX_M >= {m}) && (SYMGEN_UNROLL_MAX_M >= {m})"] if m > 6 else []
        for fn in (_forward, _backward, _dot, _sigma):
            parts += [fn(m), ""]
        parts += ["#endif", ""] if m > 6 else []
    for m in AV_SIZES:
        parts += [_av(m), ""]
    parts += ["/* Dispatch: 1 when an unrolled kernel ran for this m, 0 otherwise. */", ""]
    for name in DISPATCH:
        parts += [_dispatch(name, sizes), ""]
    parts += ["#undef Z", "", "#endif /* SYMGEN_KERNELS_UNROLLED_H */", ""]
    return "\n".join(parts)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="fail if the file differs")
    args = ap.parse_args(argv)
    text = render()
    if args.check:
        if not OUT.is_file() or OUT.read_text() != text:
            print(f"{OUT}: out of date (run python runtime_c/gen_kernels.py)", file=sys.stderr)
            return 1
        return 0
    OUT.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
