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

OUT = Path(__file__).resolve().parent / "src" / "kernels_unrolled.h"
SIZES = (6,)          # the DLS kernels (m x m factor, solves, sigma)
AV_SIZES = (3, 6)     # y = A x for an r x n matrix: the task rows (m = 6) and w_0 = J_lm_w qdot (3)
QR_SIZES = ((6, 6),)  # (m, n) of the QR factor of [A^T; lambda I] and its apply: the paper robot
                      # (n = 6) in the paper modes; the loops serve every other size
SUM_ACC = 2           # independent accumulators of the long sums (internal.h SYMGEN_SUM_ACC, issue 13)
QR_DAMPED = (False, True)  # both variants written out: lambda = 0 (adaptive damping outside the
                      # singular region, damping none) and lambda > 0 (constant damping, the
                      # damped refactorisation). Measured on the M4 (target/BENCHMARKS-target.md):
                      # the damped variant alone (it serves lambda = 0 too, bit for bit) is 3.4 KB
                      # less text and 204 more instructions per step; the undamped alone 4.4 KB
                      # less text and 537 more (the constant-damping steps then run loops)


# cppcheck 2.10's whole-program pass (ctuArrayIndex) takes a caller's buffer size from the
# float build and the offset from the double build when it checks all configurations: a
# false positive; the indices are constants below m and m * m.
CTU_SUPPRESS = "    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */"


def _sum(terms: list[str]) -> str:
    """0 + t_0 + t_1 + ... (left to right), as the loop `s = 0; s += t_k` computes it."""
    return "(Z" + "".join(f" + {t}" for t in terms) + ")"


def _combine(accs: list) -> str:
    """The accumulators' pairwise combination, in place as symgen_linalg.c's acc_combine does
    it (K = 4: ((a0 + a1) + (a2 + a3))); None (an accumulator with no term) is left out."""
    a = list(accs)
    w = 1
    while w < len(a):
        for j in range(0, len(a) - w, 2 * w):
            x, y = a[j], a[j + w]
            a[j] = x if y is None else (y if x is None else f"({x} + {y})")
        w *= 2
    return a[0]


def _acc_sum(terms: list) -> str:
    """The sum of `terms` (loop order; None for a structural zero) as symgen_linalg.c's
    loops compute it with SUM_ACC independent accumulators: the term at position p goes to
    accumulator p mod SUM_ACC, accumulator 0 starts from 0 (Z), the others from their first
    term, then _combine. Leaving out a structural zero (a +-0 product) or an accumulator of
    them changes at most the sign of a zero accumulator other than the first, and adding
    such a zero to the first (never -0: it starts from +0) or to a combination with it is
    exact: the result is bit for bit that of the loops."""
    accs = []
    for j in range(SUM_ACC):
        ts = [t for p, t in enumerate(terms) if p % SUM_ACC == j and t is not None]
        if j == 0:
            accs.append(_sum(ts))
        else:
            accs.append(None if not ts else (ts[0] if len(ts) == 1 else "(" + " + ".join(ts) + ")"))
    return _combine(accs)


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
    """symgen_k_sigma_loops written out (same operations): W = R^-1 from L and rd, then the
    sweeps y = W (W^T x) as independent sums (no substitution chain), x = y * (1 / |y|)."""
    L = [f"static inline symgen_status_t symgen_k_sigma_{m}(const symgen_real *L, const symgen_real *rd, symgen_real lambda_c2,",
         f"{' ' * 46}symgen_real eps, symgen_real *sigma)", "{", "    symgen_real x_init;", "    symgen_real r;",
         "    symgen_real mu;", "    int it;"]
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
    L += [f"    x_init = SYMGEN_R(1.0) / SYMGEN_SQRT(SYMGEN_R({m}.0));"] + [f"    x{i} = x_init;" for i in range(m)]
    L += ["    for (it = 0; it < SYMGEN_SIGMA_ITERATIONS; ++it) {"]
    L += [f"        const symgen_real z{j} = {_sum([f'w{i}_{j} * x{i}' for i in range(j + 1)])};" for j in range(m)]
    L += [f"        const symgen_real y{i} = {_sum([f'w{i}_{j} * z{j}' for j in range(i, m)])};" for i in range(m)]
    L += [f"        const symgen_real ny = SYMGEN_SQRT({_sum([f'y{i} * y{i}' for i in range(m)])});",
          "        symgen_real rn;",
          "        if (!SYMGEN_IS_FINITE(ny) || !(ny > SYMGEN_R(0.0))) {", "            return SYMGEN_ERR_FACTOR;", "        }",
          "        rn = SYMGEN_R(1.0) / ny;"]
    L += [f"        x{i} = y{i} * rn;" for i in range(m)]
    L += ["    }", "    mu = SYMGEN_R(0.0);"]
    for i in range(m):
        L.append(f"    r = {_sum([f'L[{k + m * i}] * x{k}' for k in range(i, m)])};")
        L.append("    mu += r * r;")
    L += ["    return symgen_k_sigma_finish(mu, lambda_c2, sigma);", "}"]
    return "\n".join(L)


def _qr_pattern(m: int, n: int, damped: bool):
    """The reflectors' rows: per k the support rows (k..hi_k) and which of them can be
    nonzero in each column as the factorisation proceeds (structural zeros of the damping
    block are skipped: adding a product with an exact zero does not change a sum that starts
    from +0 in round-to-nearest, so the result is bit for bit that of the loops)."""
    nz = [set(range(n)) | ({n + j} if damped else set()) for j in range(m)]
    steps = []
    for k in range(m):
        hi = n + k if damped else n - 1
        S = [i for i in range(k, hi + 1)]
        vrows = [i for i in S if i in nz[k]]
        cols = []
        for j in range(k + 1, m):
            dot = [i for i in vrows if i in nz[j]]
            new = [i for i in vrows if i not in nz[j]]
            cols.append((j, dot, new))
            nz[j] |= set(vrows)
        steps.append((k, S, vrows, cols))
    return steps


def _qr(m: int, n: int, damped: bool) -> str:
    """symgen_k_qr_loops for fixed m, n (damped: lam > 0) written out (same operations)."""
    sfx = "d" if damped else "u"
    ld = n + m
    head = f"static inline symgen_status_t symgen_k_qr_{m}x{n}{sfx}("
    L = [f"{head}const symgen_real *A, symgen_real lam, symgen_dls_work_t *w)", "{",
         "    symgen_real s;", "    symgen_real t;", "    symgen_real x0;", "    symgen_real alpha;",
         "    symgen_real tau;", f"    symgen_real thr[{m}];"]
    L += [f"    symgen_real b{i}_{j} = A[{j + m * i}];" for j in range(m) for i in range(n)]
    if damped:
        L += [f"    symgen_real b{n + j}_{j} = lam;" for j in range(m)]
    else:
        L.append("    (void)lam;")
    for j in range(m):
        start = "lam * lam" if damped else "SYMGEN_R(0.0) * SYMGEN_R(0.0)"
        terms = "".join(f" + b{i}_{j} * b{i}_{j}" for i in range(n))
        L += ["    {", f"        symgen_real nb = ({start}{terms});",
              "        if (!SYMGEN_IS_FINITE(nb)) {", "            return SYMGEN_ERR_NONFINITE;", "        }",
              "        if (!(nb > SYMGEN_REAL_TINY)) {", "            nb = SYMGEN_REAL_TINY;", "        }",
              f"        thr[{j}] = SYMGEN_R(SYMGEN_PIVOT_REL) * nb;", "    }"]
    declared = {(i, j) for j in range(m) for i in range(n)} | ({(n + j, j) for j in range(m)} if damped else set())
    for k, S, vrows, cols in _qr_pattern(m, n, damped):
        v = [f"b{i}_{k} * b{i}_{k}" if i in vrows else None for i in S]
        L += [f"    x0 = b{k}_{k};", f"    s = {_acc_sum(v)};",
              f"    if (!symgen_k_pivot_ok(s, thr[{k}])) {{", "        return SYMGEN_ERR_FACTOR;", "    }",
              "    alpha = SYMGEN_SQRT(s);", "    if (x0 >= SYMGEN_R(0.0)) {", "        alpha = -alpha;", "    }",
              f"    b{k}_{k} = x0 - alpha;", f"    tau = SYMGEN_R(-1.0) / (alpha * b{k}_{k});",
              f"    w->tau[{k}] = tau;", f"    w->L[{k + m * k}] = alpha;", f"    w->rd[{k}] = SYMGEN_R(1.0) / alpha;"]
        for j, dot, new in cols:
            part = _acc_sum([f"b{i}_{k} * b{i}_{j}" if i in dot else None for i in S if i > k])
            L.append(f"    t = {part + f' + b{k}_{k} * b{k}_{j}' if k in dot else part};")
            L.append("    t = t * tau;")
            for i in vrows:
                if i in dot:
                    L.append(f"    b{i}_{j} = b{i}_{j} - t * b{i}_{k};")
                else:
                    decl = "" if (i, j) in declared else "symgen_real "
                    declared.add((i, j))
                    L.append(f"    {decl}b{i}_{j} = Z - t * b{i}_{k};")
            L.append(f"    w->L[{j + m * k}] = b{k}_{j};")
        L += [CTU_SUPPRESS.replace("    ", "    ", 1) if False else "",]
        L.pop()
        for i in S:
            L.append(f"    w->V[{i + ld * k}] = {f'b{i}_{k}' if i in vrows else 'Z'};")
    L += ["    return SYMGEN_OK;", "}"]
    return "\n".join(L)


def _qr_apply(m: int, n: int, damped: bool) -> str:
    """symgen_k_qr_apply_loops for fixed m, n written out (same operations)."""
    sfx = "d" if damped else "u"
    ld = n + m
    steps = _qr_pattern(m, n, damped)
    head = f"static inline void symgen_k_qr_apply_{m}x{n}{sfx}("
    L = [f"{head}symgen_dls_work_t *w, const symgen_real *z, symgen_real *qdot)", "{",
         "    symgen_real t;", f"    symgen_real *y = w->y;"]
    L += [f"    symgen_real y{i} = z[{i}];" for i in range(m)]
    ynz = set(range(m))
    declared = set(range(m))
    for k, S, vrows, _cols in reversed(steps):
        dot = [i for i in vrows if i in ynz]
        L.append(f"    t = {_acc_sum([f'w->V[{i + ld * k}] * y{i}' if i in dot else None for i in S])};")
        L.append(f"    t = t * w->tau[{k}];")
        for i in vrows:
            if i in ynz:
                L.append(f"    y{i} = y{i} - t * w->V[{i + ld * k}];")
            else:
                L.append(f"    {'' if i in declared else 'symgen_real '}y{i} = Z - t * w->V[{i + ld * k}];")
                declared.add(i)
                ynz.add(i)
    for i in range(ld):
        L.append(f"    y[{i}] = {f'y{i}' if i in ynz else 'Z'};")
    L += [f"    qdot[{i}] = y[{i}];" for i in range(n)]
    L.append("}")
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
        lines += [f"    if (m == {m}) {{", "        " + body.format(m=m, args=args), "    }"]
    lines += ["#else", "    (void)m;"] + [f"    (void){a.strip()};" for a in params_names(params)] + ["#endif", "    return 0;", "}"]
    return "\n".join(lines)


def _qr_dispatch() -> str:
    """symgen_k_qr_fixed / symgen_k_qr_apply_fixed: 1 when an unrolled kernel ran for (m, n)."""
    out = []
    for name, params, args, ret in (
            ("qr", "int m, int n, const symgen_real *A, symgen_real lam, symgen_dls_work_t *w, symgen_status_t *st",
             "A, lam, w", "*st = "),
            ("qr_apply", "int m, int n, symgen_real lam, symgen_dls_work_t *w, const symgen_real *z, symgen_real *qdot",
             "w, z, qdot", "")):
        lines = [f"static inline int symgen_k_{name}_fixed({params})", "{", "#ifndef SYMGEN_KERNELS_LOOPS_ONLY"]
        # (the arguments a build without a written-out size does not use)
        lines += [f"    (void){a.strip()};" for a in params_names(params)]
        for m, n in QR_SIZES:
            lines.append(f"#if (SYMGEN_MAX_N >= {n}) && (SYMGEN_MAX_M >= {m})")
            for damped in QR_DAMPED:
                cond = "(lam > SYMGEN_R(0.0))" if damped else "!(lam > SYMGEN_R(0.0))"
                lines += [f"    if ((m == {m}) && (n == {n}) && {cond}) {{",
                          f"        {ret}symgen_k_{name}_{m}x{n}{'d' if damped else 'u'}({args});",
                          "        return 1;", "    }"]
            lines.append("#endif")
        lines += ["#else"] + [f"    (void){a.strip()};" for a in params_names(params)] + ["#endif", "    return 0;", "}"]
        out.append("\n".join(lines))
    return "\n\n".join(out)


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
        for fn in (_forward, _backward, _dot, _sigma):
            parts += [fn(m), ""]
    for m in AV_SIZES:
        parts += [_av(m), ""]
    for m, n in QR_SIZES:
        # only where the workspace can hold it (a build for fewer joints never calls it)
        parts += [f"#if (SYMGEN_MAX_N >= {n}) && (SYMGEN_MAX_M >= {m})"]
        for damped in QR_DAMPED:
            parts += [_qr(m, n, damped), "", _qr_apply(m, n, damped), ""]
        parts += [f"#endif", ""]
    parts += ["/* Dispatch: 1 when an unrolled kernel ran for this m, 0 otherwise. */", ""]
    for name in DISPATCH:
        parts += [_dispatch(name, sizes), ""]
    parts += [_qr_dispatch(), ""]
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
