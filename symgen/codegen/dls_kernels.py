"""The straight-line DLS kernels of one robot: `<robot>_dls.c` of the generated folder.

The runtime factorises B = [A^T; lambda I] (A the m x n task matrix) by Householder QR in
every planner step and applies the reflectors to the solve (runtime_c/src/symgen_linalg.c,
symgen_k_qr_loops and symgen_k_qr_apply_loops: the definition). Their loops run for any
(m, n); written out for the robot's own n and the task dimensions m of the modes it can
run, the same operations in the same order keep the whole factor in registers: the results
are the loops' bit for bit (tests/runtime/test_dls_kernels.py checks that for several
robots and precisions), at a fraction of the instructions (runtime_c/README.md "Kernels").

The model's symgen_model_t lists them (`dls`, `n_dls`); the runtime runs the loops for
every other m, and for a model without kernels. Sums follow the loops: from 0 in ascending
index order, the long ones over 2 independent accumulators (term p into accumulator p mod
2, then a0 + a1; runtime_c/src/internal.h SYMGEN_SUM_ACC), structural zeros of the damping
block left out (adding an exact zero product to a sum that starts from +0 changes nothing
in round-to-nearest). `sum_expr` and `acc_sum_expr` are also what runtime_c/gen_kernels.py
writes the runtime's own fixed-size kernels with.

Only the pivot rule's shape is written here; its constants (SYMGEN_PIVOT_REL and the
smallest normal number) come from the runtime at every call.
"""
from __future__ import annotations

SUM_ACC = 2   # runtime_c/src/internal.h SYMGEN_SUM_ACC (the loops are written for 2)
Z = "Z"       # the file's own zero constant


def sum_expr(terms: list[str]) -> str:
    """0 + t_0 + t_1 + ... (left to right), as the loop `s = 0; s += t_k` computes it."""
    return "(" + Z + "".join(f" + {t}" for t in terms) + ")"


def _combine(accs: list) -> str:
    """The accumulators' pairwise combination ((a0 + a1) + (a2 + a3)); None (an accumulator
    with no term) is left out."""
    a = list(accs)
    w = 1
    while w < len(a):
        for j in range(0, len(a) - w, 2 * w):
            x, y = a[j], a[j + w]
            a[j] = x if y is None else (y if x is None else f"({x} + {y})")
        w *= 2
    return a[0]


def acc_sum_expr(terms: list) -> str:
    """The sum of `terms` (loop order; None for a structural zero) as the runtime's loops
    compute it with SUM_ACC independent accumulators: the term at position p goes to
    accumulator p mod SUM_ACC, accumulator 0 starts from 0 (Z), the others from their first
    term, then _combine. Leaving out a structural zero (a +-0 product) or an accumulator of
    them changes at most the sign of a zero accumulator other than the first, and adding
    such a zero to the first (never -0: it starts from +0) or to a combination with it is
    exact: the result is bit for bit that of the loops."""
    accs = []
    for j in range(SUM_ACC):
        ts = [t for p, t in enumerate(terms) if p % SUM_ACC == j and t is not None]
        if j == 0:
            accs.append(sum_expr(ts))
        else:
            accs.append(None if not ts else (ts[0] if len(ts) == 1 else "(" + " + ".join(ts) + ")"))
    return _combine(accs)


def qr_pattern(m: int, n: int, damped: bool):
    """The reflectors' rows: per k the support rows (k..hi_k) and which of them can be
    nonzero in each column as the factorisation proceeds (structural zeros of the damping
    block are skipped)."""
    nz = [set(range(n)) | ({n + j} if damped else set()) for j in range(m)]
    steps = []
    for k in range(m):
        hi = n + k if damped else n - 1
        S = list(range(k, hi + 1))
        vrows = [i for i in S if i in nz[k]]
        cols = []
        for j in range(k + 1, m):
            dot = [i for i in vrows if i in nz[j]]
            new = [i for i in vrows if i not in nz[j]]
            cols.append((j, dot, new))
            nz[j] |= set(vrows)
        steps.append((k, S, vrows, cols))
    return steps


def muladds(m: int, n: int) -> int:
    """Multiply-adds of the damped factor and its apply written out (the larger variant):
    the size measure of the cap below."""
    total = 0
    for k, S, vrows, cols in qr_pattern(m, n, True):
        total += len(vrows) + sum(len(dot) + len(vrows) for _j, dot, _new in cols) + 2 * len(vrows)
    return total


def _qr(prefix: str, m: int, n: int, damped: bool, sqrt: str) -> str:
    """symgen_k_qr_loops for fixed m, n (damped: lam > 0) written out (same operations)."""
    sfx = "d" if damped else "u"
    ld = n + m
    head = f"static symgen_status_t {prefix}_qr_{m}{sfx}("
    L = [f"{head}const symgen_real *A, symgen_real lam, symgen_real pivot_rel,",
         f"{' ' * len(head)}symgen_real tiny, symgen_dls_work_t *w)", "{",
         "    symgen_real s;", "    symgen_real t;", "    symgen_real x0;", "    symgen_real alpha;",
         "    symgen_real tau;", f"    symgen_real thr[{m}];"]
    L += [f"    symgen_real b{i}_{j} = A[{j + m * i}];" for j in range(m) for i in range(n)]
    if damped:
        L += [f"    symgen_real b{n + j}_{j} = lam;" for j in range(m)]
    else:
        L.append("    (void)lam;")
    for j in range(m):
        start = "lam * lam" if damped else f"{Z} * {Z}"
        terms = "".join(f" + b{i}_{j} * b{i}_{j}" for i in range(n))
        L += ["    {", f"        symgen_real nb = ({start}{terms});",
              f"        if (!((nb - nb) == {Z})) {{", "            return SYMGEN_ERR_NONFINITE;", "        }",
              "        if (!(nb > tiny)) {", "            nb = tiny;", "        }",
              f"        thr[{j}] = pivot_rel * nb;", "    }"]
    declared = {(i, j) for j in range(m) for i in range(n)} | ({(n + j, j) for j in range(m)} if damped else set())
    status = "SYMGEN_OK"
    for k, S, vrows, cols in qr_pattern(m, n, damped):
        if not S:
            # lam = 0 and m > n: no row left below the diagonal of column k (R_kk = 0), as
            # the loops find at this k (a partial factor is left)
            status = "SYMGEN_ERR_FACTOR"
            break
        v = [f"b{i}_{k} * b{i}_{k}" if i in vrows else None for i in S]
        L += [f"    x0 = b{k}_{k};", f"    s = {acc_sum_expr(v)};",
              f"    if (!{prefix}_pivot_ok(s, thr[{k}])) {{", "        return SYMGEN_ERR_FACTOR;", "    }",
              f"    alpha = {sqrt}(s);", f"    if (x0 >= {Z}) {{", "        alpha = -alpha;", "    }",
              f"    b{k}_{k} = x0 - alpha;", f"    tau = ((symgen_real)-1.0) / (alpha * b{k}_{k});",
              f"    w->tau[{k}] = tau;", f"    w->L[{k + m * k}] = alpha;", f"    w->rd[{k}] = ((symgen_real)1.0) / alpha;"]
        for j, dot, _new in cols:
            part = acc_sum_expr([f"b{i}_{k} * b{i}_{j}" if i in dot else None for i in S if i > k])
            L.append(f"    t = {part + f' + b{k}_{k} * b{k}_{j}' if k in dot else part};")
            L.append("    t = t * tau;")
            for i in vrows:
                if i in dot:
                    L.append(f"    b{i}_{j} = b{i}_{j} - t * b{i}_{k};")
                else:
                    decl = "" if (i, j) in declared else "symgen_real "
                    declared.add((i, j))
                    L.append(f"    {decl}b{i}_{j} = {Z} - t * b{i}_{k};")
            L.append(f"    w->L[{j + m * k}] = b{k}_{j};")
        for i in S:
            L.append(f"    w->V[{i + ld * k}] = {f'b{i}_{k}' if i in vrows else Z};")
    L += [f"    return {status};", "}"]
    return "\n".join(L)


def _qr_apply(prefix: str, m: int, n: int, damped: bool) -> str:
    """symgen_k_qr_apply_loops for fixed m, n written out (same operations)."""
    sfx = "d" if damped else "u"
    ld = n + m
    steps = qr_pattern(m, n, damped)
    L = [f"static void {prefix}_qr_apply_{m}{sfx}(symgen_dls_work_t *w, const symgen_real *z, symgen_real *qdot)", "{",
         "    symgen_real t;", "    symgen_real *y = w->y;"]
    L += [f"    symgen_real y{i} = z[{i}];" for i in range(m)]
    ynz = set(range(m))
    declared = set(range(m))
    for k, S, vrows, _cols in reversed(steps):
        dot = [i for i in vrows if i in ynz]
        L.append(f"    t = {acc_sum_expr([f'w->V[{i + ld * k}] * y{i}' if i in dot else None for i in S])};")
        L.append(f"    t = t * w->tau[{k}];")
        for i in vrows:
            if i in ynz:
                L.append(f"    y{i} = y{i} - t * w->V[{i + ld * k}];")
            else:
                L.append(f"    {'' if i in declared else 'symgen_real '}y{i} = {Z} - t * w->V[{i + ld * k}];")
                declared.add(i)
                ynz.add(i)
    for i in range(ld):
        L.append(f"    y[{i}] = {f'y{i}' if i in ynz else Z};")
    L += [f"    qdot[{i}] = y[{i}];" for i in range(n)]
    L.append("}")
    return "\n".join(L)


def render(prefix: str, n: int, ms: list[int], precision: str, header: str, banner: list[str]) -> str:
    """`<robot>_dls.c`: the kernels for n joints and the task dimensions `ms` (ascending),
    each compiled only where the build's SYMGEN_MAX_M holds it, and the table
    `<prefix>_dls_kernels` the model lists (`header` declares it and its length)."""
    sqrt = "sqrtf" if precision == "float" else "sqrt"
    out = ["/* " + banner[0]] + [" * " + b for b in banner[1:]]
    out[-1] += " */"
    out += [f'#include "{header}"', "", "#include <math.h>", "#include <stddef.h>", "",
            f"#define {Z} ((symgen_real)0.0)", ""]
    if ms:
        out += [f"#if SYMGEN_MAX_M >= {ms[0]}",
                "/* The pivot rule of the runtime's factor (docs/planner.md step 6): d finite and above",
                " * the column's threshold. */",
                f"static int {prefix}_pivot_ok(symgen_real d, symgen_real thr)", "{",
                f"    return ((d - d) == {Z}) && (d > thr);", "}", "#endif", ""]
    for m in ms:
        out += [f"#if SYMGEN_MAX_M >= {m}"]
        for damped in (False, True):
            out += [_qr(prefix, m, n, damped, sqrt), "", _qr_apply(prefix, m, n, damped), ""]
        out += ["#endif", ""]
    out += [f"/* One entry per m the build holds, then an end marker (m = 0) that no lookup reaches: the",
            f" * model's n_dls counts the entries before it. */",
            f"const symgen_dls_kernel_t {prefix}_dls_kernels[{prefix.upper()}_N_DLS + 1] = {{"]
    for m in ms:
        out += [f"#if SYMGEN_MAX_M >= {m}",
                f"    {{ {m}, {n}, {prefix}_qr_{m}u, {prefix}_qr_{m}d, {prefix}_qr_apply_{m}u, {prefix}_qr_apply_{m}d }},",
                "#endif"]
    out += ["    { 0, 0, NULL, NULL, NULL, NULL }", "};", "", f"#undef {Z}", ""]
    return "\n".join(out)


# By default (symgen generate --dls-kernels auto) kernels are written out for the task
# dimensions m of the modes a robot can run whose damped factor and apply take at most this
# many multiply-adds: the code grows with them, at about 26 bytes of Cortex-M4 text each
# (measured: m = n = 6, 321 multiply-adds, 8,432 B for both variants and their applies), so
# the cap keeps one m within about 26 KB; larger ones run the loops unless asked for.
MAX_MULADDS = 1000


def mode_dimensions(k: int) -> list[int]:
    """The task dimensions m of the task table's modes that k end effectors can run, ascending."""
    from ..planning.modes import DESCRIBED_MODES
    return sorted({md.m for md in DESCRIBED_MODES if md.ee_count <= k})


def task_dimensions(n: int, k: int, max_m: int) -> list[int]:
    """The m of mode_dimensions(k) that a build with SYMGEN_MAX_M = max_m holds and whose
    kernels stay within MAX_MULADDS, ascending."""
    return [m for m in mode_dimensions(k) if m <= max_m and muladds(m, n) <= MAX_MULADDS]
