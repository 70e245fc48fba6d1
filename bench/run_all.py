"""Run every benchmark and rewrite BENCHMARKS.md (`make bench`).

    .venv/bin/python bench/run_all.py              # full run (several minutes), rewrites BENCHMARKS.md
    .venv/bin/python bench/run_all.py --quick --out /tmp/B.md   # tiny configuration (smoke test)

Sections: the paper robot side by side (J_g, the step terms and one planner step: the
package's generated C and C runtime, the C planner through the Python binding, the Python
reference planner, the numpy reference model, CasADi from Python, Pinocchio C++ in two
builds), callgrind instruction counts, scaling over random robots (n = 3, 6, 9, 12;
bench/scaling.png), CasADi code-generation options, the earlier measurements of prototypes
that were removed, then verbatim the embedded-target section (target/BENCHMARKS-target.md)
and the NLP solve times (bench/nlp_times.json) when present.
Raw results go to bench/build/results.json. The page carries no date: it changes only when
the numbers (or the machine) do.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import arith_bound  # noqa: E402
import bench_compare  # noqa: E402
import bench_options  # noqa: E402
import bench_scaling  # noqa: E402
import bench_trees  # noqa: E402
import callgrind  # noqa: E402
import common  # noqa: E402
import flags_study  # noqa: E402
import latency_floor  # noqa: E402
import pinocchio_cpp  # noqa: E402
from symgen import progress  # noqa: E402
from symgen.cbind import build as cbind_build  # noqa: E402

ROOT = common.ROOT
TARGET_MD = ROOT / "target" / "BENCHMARKS-target.md"
NLP_JSON = common.BENCH / "nlp_times.json"
OUT_MD = ROOT / "BENCHMARKS.md"

# issue 13's goals
GOAL_STEP_NS = 350.0
GOAL_PIN_RATIO = 3.0
# (n = 6 and 12: the earlier issues' goals, still tracked; n = 16: issue 13's)
GOAL_GEN_S = {6: 10.0, 12: 60.0, 16: 10.0}
GOAL_M4_INSTR = 5000
# "Cortex-M7 double: same ratio": the M4 aim over the M4 count of the issue's table (8,938),
# applied to the M7 count of the same table (9,150)
ISSUE_M4, ISSUE_M7 = 8938, 9150
GOAL_M7_INSTR = GOAL_M4_INSTR * ISSUE_M7 / ISSUE_M4
# "linear, no cliff": ns per instruction of the step at every n within this factor of the
# smallest n's
GOAL_CLIFF = 1.5
SCALING_NS = (3, 6, 9, 12, 14, 16)

ENGINE_LABELS = {
    "c": "generated C / C runtime (the package's build, -O2), loop in C",
    "c_binding": "C runtime through the Python binding (whole run)",
    "python": "Python reference planner (`symgen.planning.backends.run(..., \"python\")`, whole run)",
    "numpy": "numpy reference (numpy_model: all terms)",
    "casadi_call": "CasADi Function from Python, f(q, theta)",
    "casadi_buffer": "CasADi Function from Python, buffer interface",
}
for _b, _spec in pinocchio_cpp.BUILDS.items():
    ENGINE_LABELS[f"pinocchio_{_b}"] = f"Pinocchio C++ {_spec['label']}, 2 passes (centroidal map + computeFrameJacobian)"
    ENGINE_LABELS[f"pinocchio_{_b}_1pass"] = f"Pinocchio C++ {_spec['label']}, 1 pass (centroidal map + getFrameJacobian)"
STRONGEST_PIN = f"jg/pinocchio_{pinocchio_cpp.STRONGEST}_1pass"
LIBRARY_PIN = "jg/pinocchio_library"

# The prototypes removed in issue 10 (bench/src/lean_step.c, bench/bench_lean.py, the split and
# runtime_tail expression variants): what they measured, kept as text. Numbers from the
# Measured by hand (symgen campaign; docs/campaigns.md): kept as text, not rerun here.
CAMPAIGNS = """## Monte Carlo campaigns (symgen campaign, Dask)

Measured by hand with the commands below (not rerun by `make bench`, which would take half
an hour); `engine` in each campaign's summary.json holds the timings. Scheduler overhead =
(wall time - time inside runs / workers) per run, from those timings.

| command | workers | wall | runs/s | scheduler overhead |
| --- | --- | --- | --- | --- |
| `symgen campaign --config paper-4.3-dispersion --runs 600 --workers 1 --no-figures --out DIR` | 1 | 63.9 s | 9.4 | 0.1 % (0.11 ms/run) |
| `symgen campaign --config paper-4.3-dispersion --runs 600 --workers 2 --no-figures --out DIR` | 2 | 27.9 s | 21.5 | 3.4 % (3.2 ms/run) |
| `symgen campaign --config paper-4.3-dispersion --runs 10000 --workers 2 --out DIR` | 2 | 1730.9 s | 5.8 | 0.05 % (0.18 ms/run) |

The two 600-run campaigns ran on a nearly idle 2-core machine, the 10,000-run one while the
machine was loaded (load average 5-9), hence its lower rate. All three give the same
runs.parquet bit for bit (every column but run_time_s; the 600-run ones against the first 600
rows of the 10,000-run one). Projection for 10^6 runs: about 93,000 s / N on N workers (13 h
on 2, 24 min on 64), assuming one core per worker as fast as this machine unloaded (the
1-worker rate) and the overhead measured here. The figures of the 10,000-run campaign are in
docs/campaigns.md.

"""

# BENCHMARKS.md of commit 288ed65 (make bench on the bench machine before the redesign).
# Issue 13, branch latency: before/after of the runtime changes, measured by hand with
# bench/runtime_ab.py and make -C target measure; kept as text, not rerun here.
LATENCY = """## Issue 13, branch latency: serial chains in the runtime's step

Measured by hand with the commands below (before = commit feb16e9, after = this branch; not
rerun by `make bench`). The step was 4.5x its arithmetic bound with an IPC of about 2.5, so
the question was which dependency chains of the runtime are on its critical path. Each
change was measured on its own and kept only if it paid.

| change | measure | before | after | command |
| --- | --- | --- | --- | --- |
| DLS kernels: the QR factor's column norms and dot products, its apply and the sigma bound's Frobenius norms over 2 independent accumulators (`SYMGEN_SUM_ACC`, loops and generated m = 6 alike); the QR dot products add the diagonal row's term (the one that waits for the square root) last; the entries of W = R^-1 sum k descending (the entry computed last comes last) | latency of the damped QR alone (dependent calls, best ns per call) | 186 ns | 162 ns (-13%) | `bench/runtime_ab.py --kernels` |
|  | QR + sigma bound | 244 ns | 221 ns (-9%) | same |
|  | whole DLS step, constant / adaptive / no damping | 317 / 258 / 258 ns | 295 / 239 / 247 ns (-7% / -7% / -5%) | same |
|  | x86 instructions per step (callgrind, 2000 steps of paper-4.1): `symgen_k_qr`, `symgen_k_sigma`, `symgen_k_qr_apply` | 1,491, 408, 357 | 1,509, 407, 357 | `bench/runtime_ab.py` |
|  | Cortex-M4F float / M7 double, instructions per step (mean) | 7,833 / 7,935 | 7,829 / 7,970 | `make -C target measure` |
| `symgen_k_sum` inline (internal.h) instead of a function in symgen_common.c: the finiteness sums specialised at each call site | x86 instructions per step | 9,501 | 9,154 (-3.7%) | `bench/runtime_ab.py --base HEAD~` |
|  | Cortex-M4F float / M7 double, instructions per step (mean, min-max) | 7,829 / 7,970 | **7,588 (7,276-8,531) / 7,729 (7,397-7,939)** | `make -C target measure` |
|  | M4 / M7 text of the planner, stack per step (static worst case, measured) | 41,536 / 43,152 B; 1,624, 1,188 / 2,836, 2,148 B | 42,080 / 44,016 B; 1,640, 1,204 / 2,860, 2,172 B | same |
| both, the whole step (paper-4.1, the package's build) | wall time, 41 interleaved rounds of 4 x 250 steps, median (min); paired ratio before / after | 1223 ns (1185 ns) | 1218 ns (1167 ns); 1.008 | `bench/runtime_ab.py --rounds 41` |
|  | x86 instructions per step | 9,484 | 9,154 (-3.5%) | same |

Not kept (measured, no gain):

- The finiteness sums over 4 independent accumulators (`symgen_k_sum`, entries i mod 4, the
  call's `acc` added last): wall time unchanged (paired ratio 1.004 over 31 rounds; a version
  with an indexed accumulator array 0.966) and +140 to +320 x86 instructions per step (GCC
  vectorises the four sums, with set-up costs on arrays of 3 to 36 entries). The one serial
  chain of ~100 adds is not on the step's critical path: nothing waits for it but a
  well-predicted branch, so the out-of-order core runs it beside the rest.
- 4 accumulators instead of 2 in the DLS kernels: the same latency (whole DLS, constant /
  adaptive / none: 291 / 235 / 237 ns against 290 / 238 / 232 ns) with more live registers;
  1 accumulator with only the reorderings (diagonal term last, W k descending): no gain
  (324 / 275 / 265 ns against 326 / 272 / 269 ns before; that run's calls independent).
- The sigma estimate after the solve instead of before it (constant damping): no gain
  (293 ns against 292 ns).
- `symgen_k_finite` inline too (its sum, the entry test out of line): 9,157 against 9,154
  instructions per step.

What limits the step now: the DLS kernel is about 290 ns of the 1220 ns and within a few
cycles of its own chain (per reflector: the column norm, a square root, a subtraction, a
product, a division, the update; ~60 cycles on this machine, 6 reflectors); the expression
code (`xu2008_step`, 4,556 of the 9,154 instructions, about 600 ns) is the rest's largest
part, and no runtime change touches it (compiler flags: the section below and
docs/firmware-flags.md). The double results of the C planner change in the last bits
(largest state difference after 1000 steps of paper-4.1: 4.4e-16); the golden logs and
baselines are re-recorded after the merge, not here.
"""

# Issue 13, the model's formulation and the runtime's sincos: before/after measured by hand
# with bench/runtime_ab.py, symgen.cli generate and make -C target measure; kept as text.
FORMULATION = """## Issue 13: the model's formulation and the runtime's sincos

Measured by hand with the commands below (not rerun by `make bench`): before = commit 9916220
(before both), between = commit f2fb623 (the formulation), after = the runtime sincos on top.
Wall times: `bench/runtime_ab.py` times each side as 4 fresh copies of its library file on one
pinned CPU and reports the median over copies (the 'placement' note below).

| change | measure | before | after | command |
| --- | --- | --- | --- | --- |
| cheaper formulation of the step terms (symgen/model.py: inertias rotated symmetric, Rodrigues entry by entry, exact constant directions, 1 / M as a product, J_g with eq. (6) substituted) | CasADi instructions of the step Function (`n_instructions` in manifest.json), xu2008 / dualarm / URDF small_tree | 1,998 / 4,508 / 1,484 | 1,479 / 3,458 / 1,206 (after both) | `python -m symgen.cli generate ROBOT` with each commit's symgen |
| runtime sincos: `symgen_sincos` (one Cody-Waite reduction, fdlibm kernels, within 1 ulp) for the joints (the expression's `trig` input) and the runtime's own sin/cos pairs | x86 instructions per step (callgrind, all steps of paper-4.1) | 8,258 (f2fb623) | 8,222 | `bench/runtime_ab.py --base f2fb623 --rounds 15` |
|  | wall time per step, median over copies (paired ratio before / after) | 861 ns | 864 ns (0.99) | same |
| both | x86 instructions per step; of which the expression function | 9,182; `xu2008_step` 4,556 | 8,222; `xu2008_step` 2,881 + the glue's sincos 725 | `bench/runtime_ab.py --base 9916220 --rounds 3` |
|  | wall time per step, median over copies (paired ratio) | 982 ns | 867 ns (1.13) | `bench/runtime_ab.py --base 9916220 --rounds 15 --no-callgrind` |
|  | Cortex-M4F float / M7 double, instructions per step (QEMU, mean) | 7,660 / 7,807 | 6,553 / 6,562 | `make -C target measure` (section "Embedded targets") |
|  | M4 stack per step, static worst case / measured; planner text | 1,640 / 1,204 B; 42,384 B | 936 / 856 B; 38,960 B | same |

On x86 the sincos change is neutral (glibc's `sincos` is FMA-tuned and GCC already merged
each joint's sin and cos into one call); it pays on the targets, where picolibc reduced every
argument of a separate `sinf` and `cosf` in software: M4 6,740 -> 6,553 instructions per step,
the paper-4.3 / 4.5 final orientation error in float 0.0099 / 0.0012 -> 0.0017 / 0.0018 deg,
and M7 picolibc and glibc builds now agree exactly. The double results change in the last
bits (golden logs re-recorded; largest state difference after the first round of paper-4.1:
2.8e-17 for the sincos, 4.4e-16 for both).

The package's library build now binds the library's own calls locally
(`-fno-semantic-interposition`, symgen.cbind.build LOCAL_BINDING; the table above was measured
before it, and runtime_ab builds both sides with the current builder): with it the same
`bench/runtime_ab.py --base 9916220 --rounds 9` gives 8,973 -> 8,021 x86 instructions per step
and a paired ratio of 1.17, and `--base f2fb623` 1.02 for the sincos. The flag alone, on this
runtime: 8,222 -> 8,021 instructions per step and 7% less wall time (section "Compiler flags",
`O2` against `O2_interposable`, step minima; 863 against 948 ns in a separate run).

Placement: without the copies, the same runtime_ab of the sincos gave a paired ratio of 0.77
(835 against 1,083 ns), at equal instruction counts. Byte-identical library files (the same
commit's build under two cache paths) gave 850 and 1,046 ns side by side in one process; and in
the run above the 'after' library's own file ran at 1,130 ns while its three fresh copies ran at
858-868 ns. Which pages a library's file lands on moves its time by up to 25% on this VM (the
two vCPUs also differed by ~15% for minutes), so every wall-time comparison in this file is a
median over copies on one pinned CPU, and the callgrind counts (exact) are the figure to trust
for small changes.
"""

STEP_TRIMS = """## Issue 13: less work around the expression code

Measured by hand with the commands below (not rerun by `make bench`): before = commit 0e1873a,
after = this version. The Cortex-M4F figures were found with `make -C target profile-m4`
(target/tb_profile.py: where a step's instructions go, per function and source line, from
QEMU's translation-block log). It showed the step's own bookkeeping around the expression
code and the DLS (copies, table look-ups, the path's rotation) at 28% of an M4 step: in the
LTO build, after the first change below, `stage_rates`, `symgen_planner_step` and `path_at`
ran 1,445 of 5,075 instructions per step (the first 50 steps of each scenario). Each change was measured on
its own, in this order (M4 float, instructions per step, mean over the 10,000 steps of the
five paper scenarios; -O2 / `-O3 -ffp-contract=fast -flto`):

| change | M4 -O2 | M4 O3 fma LTO |
| --- | --- | --- |
| before (0e1873a) | 6,553 | 5,369 |
| the path's rotation from Rodrigues terms formed at init: R_d = R0e + sin P + (1 - cos) Q, no Rodrigues matrix, 3x3 product or per-step test of the axis | 6,291 | 5,167 |
| the mode's row of the task table looked up once per step (a linear search, 3 times per Euler step before) | 6,244 | 5,152 |
| A assembled column by column, in runs of 3 contiguous entries | 6,164 | 5,104 |
| stage 1 writes p_d, R_d, qdot, b, A qdot straight into the caller's info (no scratch-to-info copies) | 6,037 | 4,998 |
| the joint-limit test rejects NaN itself; the finiteness pass over theta only on a failure | **5,994** | **4,953** |

| figure | before (0e1873a) | after | command |
| --- | --- | --- | --- |
| x86 instructions per step (callgrind, paper-4.1) | 8,021 | 7,539 (-6.0%) | `bench/runtime_ab.py --base 0e1873a --rounds 9` |
| wall time per step, paired ratio before / after (4 copies each, one process) | | 1.05 | same |
| state difference after the first round (paper-4.1) | | 0.0 | same |
| M7 double, instructions per step, -O2 / `-O3 -flto` | 6,562 / 6,077 | 5,998 / 5,635 | `make -C target measure`; `bench/flags_study.py` |
| M4 `symgen_model_eval` (validating, the expression code 2,724 of it) | 6,182 | 4,409 | `make -C target measure` |
| M4 stack per step, static / measured; planner bss | 936 / 856 B; 1,776 B | 976 / 896 B; 1,824 B | same |

`symgen_model_eval` zeroed and copied a whole SYMGEN_MAX-sized terms struct; it now copies
the used entries and zeroes the rest of the output (the same result). GCC turns those copies
(a local into the caller's struct, provably disjoint) into memcpy calls, which picolibc runs
byte by byte: 1,170 of the 4,409 instructions. A 4-way unrolled copy avoided that (3,549) but
cost the LTO build of the step 60 instructions, so it was not kept. The step itself makes no
memcpy call (the profile above).
"""

DLS_KERNELS = """## Issue 13: straight-line DLS kernels for every robot

Measured by hand with the commands below (not rerun by `make bench`): before = commit 4b1a81f,
after = this version. Until then only m = n = 6 (the paper robot in its modes) had
straight-line QR kernels, in the runtime; every other robot ran the loop kernels, at about
2.5x the instructions per operation. `symgen generate` now writes the QR factor of
[A^T; lambda I] and its apply for the robot's own n into `<robot>_dls.c` (symgen/codegen/
dls_kernels.py; `--dls-kernels auto|none|M1,M2`), and the loop kernels that remain for the
other m were rewritten (two named accumulators instead of an array indexed p mod 2; two
rows of A x per pass). The runtime's m-only kernels (solves, sigma) are unrolled for every task
dimension of the mode table (6, 9, 12, 15) in builds whose SYMGEN_MAX_M holds them (up to
SYMGEN_UNROLL_MAX_M). Results are bit for bit the loops' (tests/runtime/test_dls_kernels.py,
runtime_c/tests/test_linalg.c). For the dual-arm rows the third column is "faster loops, the
model's m = 6 kernels" (no kernel of these m), the fourth the default kernels with the
m-only kernels up to 15.

| robot, scenario | measure | before | faster loops only (commit 10ee6f9) | after (default kernels) | after, `--dls-kernels 6,9,12,15` | command |
| --- | --- | --- | --- | --- | --- | --- |
| random serial arm n = 3, mode 1 (m = 6 > n) | x86 instructions per step (callgrind) | 10,005 | 9,484 | 7,622 | | `bench/bench_scaling.py`'s scenario, 100 steps |
| random serial arm n = 7, mode 1 | same | 14,478 | 12,859 | 10,931 | | same |
| random serial arm n = 9, mode 1 | same | 17,482 | 15,314 | 13,383 | | same |
| random serial arm n = 12, mode 1 | same | 21,950 | 19,026 | 17,012 | | same |
| dual-arm robot (n = 14), dualarm-pose-balance (m = 9) | Cortex-M4F float, instructions per step (QEMU, mean) | 32,475 | 27,583 | 26,014 | 18,349 | `make -f target/dualarm.mk [DLS_KERNELS=6,9,12,15]` |
| dual-arm robot, dualarm-dual-pose (m = 12) | same | 45,846 | 37,288 | 34,681 | 22,596 | same |
| dual-arm robot, dualarm-dual-pose-held (m = 15) | same | 82,240 | 68,972 | 54,423 | 37,177 | same |
| dual-arm robot, dualarm-pose-balance / dual-pose / dual-pose-held | Cortex-M7 double, same | 31,319 / 43,164 / 75,508 | 26,283 / 34,364 / 61,857 | 24,827 / 31,930 / 49,845 | 19,177 / 23,529 / 38,612 | same |
| dual-arm robot, pose balance / dual pose / dual pose held, x86 host (the package's build) | step ns (minimum over 2 copies x 15 rounds of 100 steps, one process) | | | 1,574 / 1,898 / 3,052 | 1,779 / 2,276 / 3,654 (slower: 447 KB of x86 kernel code against a 32 KB L1i) | ad-hoc script over bench/bench_trees.py's planner and bench/clib.py's timing loop |
| the same, default kernels, the runtime's m-only kernels up to 15 (default) / only m = 6 (`-DSYMGEN_UNROLL_MAX_M=6`) | same, 2 copies x 21 rounds | | | 1,554 / 1,915 / 3,045 against 1,650 / 1,985 / 3,269 | | same |
| random serial arms (seed 1), mode 1, x86 host: `--dls-kernels none` against the default (m = 6), n = 7 / 9 / 12 / 14 / 16 | step ns, minimum (2 copies x 21 rounds of 100 steps, one process) | | | 918 -> 853 / 1,190 -> 1,179 / 1,475 -> 1,474 / 1,658 -> 1,684 / 1,860 -> 1,960 and 1,886 -> 1,982 (two runs) | | ad-hoc script over bench/bench_scaling.py's scenario and bench/clib.py's timing loop |
| dual-arm build (SYMGEN_MAX_M = 15) | M4 text of symgen_linalg.o | 7,048 B (m-only kernels for m = 6) | | 48,708 B (m = 6, 9, 12, 15; `-DSYMGEN_UNROLL_MAX_M=6` keeps 6,980 B) | | `arm-none-eabi-size` |
| dual-arm robot | M4 text of `dualarm_dls.o` | | | 21.8 KB (m = 6) | 219 KB | `arm-none-eabi-size` |
| paper robot (xu2008), the five paper scenarios | Cortex-M4F float -O2 / `-O3 -ffp-contract=fast -flto` | 5,994 / 4,953 | | 6,048 / 4,955 | | `make -C target measure`; `bench/flags_study.py` |
| paper robot | Cortex-M7 double -O2 | 5,998 | | 6,080 | | same |
| paper robot, paper-4.1 | x86 instructions per step (callgrind) | 7,539 | | 7,497 | | `bench/runtime_ab.py --base 4b1a81f --rounds 9` |
| paper robot, paper-4.1 | wall time per step, paired ratio before / after | | | 1.00 (582 / 577 ns median over copies; state difference after the first round 0.0) | | same |

The large model kernels pay in instructions (the QEMU counts), not everywhere in time: on the
x86 host the dual-arm robot's `--dls-kernels 6,9,12,15` build is 13-20% slower than the default
one (its kernels overflow the instruction cache), while the runtime's m-only kernels up to
m = 15 (SYMGEN_UNROLL_MAX_M's default) are 3-7% faster than the m = 6 ones alone there too.
The same holds for the default kernels at the largest n on this host: with n = 16 (the
expression code alone is 83 KB of x86 text) a step with the m = 6 kernels is 5% slower than
with the loops, at n = 9..14 the two are within noise, at n = 7 the kernels are 7% faster;
on the QEMU-counted Cortex-M targets they save instructions at every n. The default cap stays
(it is for firmware); a firmware measures on its target before asking for more.

The paper robot pays a little at -O2 on the Cortex-M targets: its kernels, the same code as
before, are now calls through the model's table (`symgen_dls_kernel_t`, the pivot constants
as arguments) instead of code inlined into the runtime (M4 +54, M7 +82 instructions per step;
nothing with LTO). The default size cap (1,000 multiply-adds per kernel, about 26 KB of M4
text) keeps the dual-arm modes on the faster loops; `--dls-kernels` writes them out for a
firmware that has the room.
"""


LOOP_QR_PAIRS = """## Issue 13: the loop QR kernel's columns in pairs (the dual-arm robot)

Measured by hand with the commands below (not rerun by `make bench`): before = commit 5cd716a,
after = c27ef42. A robot whose task dimension has no straight-line kernel (the dual-arm robot's
m = 9, 12, 15 under the default size cap) factors with symgen_k_qr_loops, which was half of
its Cortex-M7 step (17,929 of 36,515 instructions in the TB profile of 40 steps; most of it
the integer work of setting up short runs, 15 rows per reflector). The kernel now updates the
columns right of each reflector two at a time: v is loaded once for both, and each column's
operations (its dot over two accumulators, its update) are the ones it had alone, so the
results are the same bits (the M4, M7 and host harness results of the four dual-arm
scenarios compared with diff; tests/runtime/test_dls_kernels.py, which compares the loops
with the generated kernels for m = 6, 9, 12 with memcmp). The runs are pointer and count
loops, the apply's too.

| robot, scenario | measure | before | after | command |
| --- | --- | --- | --- | --- |
| dual-arm robot, dualarm-pose-balance / dual-pose / dual-pose-held (m = 9 / 12 / 15) | Cortex-M4F float, instructions per step (QEMU, mean) | 26,860 / 36,490 / 57,624 | 24,940 / 32,960 / 51,927 (-7% / -10% / -10%) | `make -f target/dualarm.mk m4 m7` |
| the same | Cortex-M7 double, same | 25,675 / 33,744 / 53,055 | 23,746 / 30,205 / 47,345 (-8% / -10% / -11%) | same |
| dual-arm robot, dualarm-dual-pose | x86 instructions per step (callgrind, the build without -mavx) | 32,227 | 33,163 (+3%) | `bench/runtime_ab.py --base 5cd716a --scenario dualarm-dual-pose` |
| the same | x86 wall time of the DLS solve chain (bench/src/latency_floor.c, the package's flags, static drivers against each runtime_c, 30 alternations) | 1,207 ns median | 1,214 ns (no change) | an ad-hoc script over bench/latency_floor.py's driver and builds |
| the same | x86 wall time per step, the package's build, paired ratio before / after | | 0.94 (3,492 / 3,747 ns median over 4 copies, the machine at 1.5x its usual times; the whole step is noise here: the same old runtime's step took 2,400 and 2,832 ns median in two runs of the driver set above, while the DLS chain stayed within 0.5%) | `bench/runtime_ab.py --base 5cd716a --scenario dualarm-dual-pose` |
| paper robot (xu2008), the five paper scenarios | Cortex-M4F float / Cortex-M7 double -O2 | 6,020 / 6,052 | 6,020 / 6,052 (its modes run the m = 6 kernels) | `make -C target measure` |
| the same | Cortex-M4F float, `-O3 -ffp-contract=fast -flto` | 4,953 | 4,982 (+0.6%: the loops are not run, but LTO inlines differently around them; still under the 5,000 goal) | `make -C target B=... OPT="-O3 -ffp-contract=fast -flto -ffunction-sections -fdata-sections" AR_ARM=arm-none-eabi-gcc-ar` with each symgen_linalg.c |

On the x86 host the change does not pay: the DLS chain takes the same time, and the step's
instructions grow by 3% (the one-column update and the apply lost their unrolling by two,
which the Cortex-M targets prefer without it).

Tried and not kept: four columns at a time (a further -0.6% on both targets, for twice the
code), the pair's update unrolled by two (+3% on both: the integer registers spill), the
one-column update unrolled by two again (M7 +0.9%, M4 +0.9%; the x86 DLS chain the same),
reflector k + 1's norm, square root and divisions moved ahead of reflector k's other
columns (x86 DLS chain 1,207 -> 1,310 ns median: slower), and the
step Function's outputs reordered for the compiler's register allocation (the best of 60
orders, R_e, p_e, Jg, Jlm_w, H, r_0, Hs, saves 100 of the paper robot's 6,031 M7 instructions
and 784 of the dual-arm robot's 33,744, -2.3% at most, for a reordered public signature).
"""

REGISTER_PRESSURE = """## Issue 13: the expression's register pressure on the Cortex-M7 (tried, not kept)

Measured by hand with ad-hoc scripts (not kept, not rerun by `make bench`) on 3337a4a. The M7
has 16 double registers; in the paper robot's step expression (`xu2008_step`, 1,479 CasADi
operations) CasADi's order keeps up to 144 values live at once, and of the 2,461 instructions
gcc makes of it (`-O3 -std=c99`, static count) 949 are stack loads and stores (spills). Four
ways to lower that were measured; none pays:

| tried | measured | how |
| --- | --- | --- |
| the step Function split in two at the kinematics (R_0, the links' rotations, positions and axes stored; the rest computed from them) | CasADi operations 1,479 -> 1,708 (the common subexpressions across the cut are lost); M7 code of the expression (`-O3`, static) 2,691 -> 3,529 (cut at the rotations only: 3,498; rotations and positions: 3,652): worse in every cut | CasADi codegen of both forms, `arm-none-eabi-gcc -O3 -mcpu=cortex-m7`, objdump counts |
| gcc's options for the expression (24 variants: scheduling, IRA, PRE, sinking, TER, reassociation, dominator optimisations, jump threading) | the one large static gain, `-fno-tree-dominator-opts` (2,568 -> 2,386), is code gcc duplicates around CasADi's `res[i] != 0` checks and never runs: dynamically (QEMU TB profile, 200 steps) 2,164 -> 2,188 instructions per call (worse); under LTO no change (2,277.5 -> 2,277.3) | objdump over the variants; a TB profile as `make -C target profile-m7` |
| the expression's statements reordered for register pressure (CasADi's code with `live_variables: False`, its statements permuted into another valid order, values bit-identical): greedy top-down (fewest values made live), reverse list scheduling, a Sethi-Ullman depth-first order | static instructions / stack loads and stores, CasADi's order 2,464 / 953; greedy 2,462 / 885; reverse 2,431 / 963; Sethi-Ullman 2,456 / 919. The spills a furthest-next-use allocator with 16 registers would need over each order: 663, 611, 712, 659: no order comes near 16 live values, so the spills stay | a Python scheduler over the Function's instruction list, the C statements permuted, `-O3 -std=c99`, objdump |
| CasADi's null checks dropped (`arg[i] ? arg[i][j] : 0` -> `arg[i][j]`, `if (res[i] != 0)` removed; this would break CasADi's calling convention for the exported functions) | static 2,461 -> 2,234 instructions, but dynamically (TB profile, `-O2`, 200 steps) `xu2008_step` 2,168.0 -> 2,230.8 instructions per call and the step 6,034.0 -> 6,101.3: worse | the generated xu2008_expr.c edited in a clone, /tmp TB-profile script |
"""

EARLIER = """## Earlier measurements (prototypes removed in issue 10)

These prototypes no longer pay and were removed from bench/ in issue 10; their findings are
kept here as text. The numbers are from the earlier measurement (`make bench`, BENCHMARKS.md
of commit 288ed65, before the redesign, on the bench machine of that time: AMD EPYC, 2 cores)
and are not re-measured.

- **Lean step** (bench/src/lean_step.c: the same mode-1 / constant damping / Euler step without
  the runtime's overheads: path once per step, no re-validation in the 6x6 helpers, one
  triangle of M, reciprocal pivots, unrolled 6x6 solves; agreement with
  `symgen_planner_step` 1.1e-15 along the whole of paper-4.1): 10,132 instructions per step
  against the runtime's 10,437 (-3%), 1569 ns median against 1748 ns. Pinocchio J_g
  (library build, 2 passes) / lean step: 1.33x in wall time, 1.84x in instructions. Removing
  those overheads saved 3% of the instructions.
- **Lean step with other expression code** (bench/bench_lean.py): with the `baseline` step
  terms 10,122 instructions per step (1398 ns median); with `cse` 9,977 (-4% against the
  runtime step, 1423 ns); with `cse` and 2 sigma sweeps instead of 8 (outside the contract of
  docs/planner.md: largest difference from the runtime 3.4e-03) 8,935 (-14%, 1045 ns): the
  serial chain of the sigma estimate is what costs (issue 13).
- **Split expression code** (f1: Hs, H, JTw, Jm, poses; f2: the H_s^-1 H tail, as two generated
  functions): +7.2% x86 instructions per evaluation of the step terms for xu2008 (5,211
  against 4,860), +3.0% for random12_1 (13,011 against 12,628).
- **runtime_tail** (f1 generated, the H_s^-1 H tail in plain C, bench/src/runtime_tail.c):
  +4.6% for xu2008 (5,084 against 4,860), +1.6% for random12_1 (12,828 against 12,628),
  although CasADi counted fewer operations (1,715 against 2,053).
- **Composite bodies** (H_s, H and J_Tw accumulated from the tip inwards, O(n), now the
  baseline of symgen.model) against the earlier per-link O(n^2) sums: -19% (n = 6) and -32%
  (n = 12) x86 instructions.
"""


def _g(x, digits=3):
    if x is None:
        return "n/a"
    if isinstance(x, float):
        return f"{x:.{digits}g}" if abs(x) < 1e4 else f"{x:,.0f}"
    return f"{x:,}" if isinstance(x, int) else str(x)


def _ok(flag) -> str:
    return "n/a" if flag is None else ("**met**" if flag else "**not met**")


def _table(header: list[str], rows: list[list]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join(" --- " for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return out


def section_compare(c: dict) -> list[str]:
    m, rng = c["median_ns"], c["range_ns"]
    L = [f"## 1. The paper's robot ({c['robot']}, n = {c['n']}), side by side", "",
         f"One process run (`bench/bench_compare.py`): {c['K']} random states (unit quaternion, "
         f"joints uniform in [-1, 1] rad), the engines interleaved over {c['rounds']} rounds in one "
         f"process pinned to CPU {c.get('pinned_cpu', '?')}; "
         "median of all samples (each sample averages a whole batch), min-max beside it. The "
         f"compiled engines (generated C, Pinocchio C++) run as {c.get('copies', 1)} fresh copies of "
         "their library file each and report the median over copies of each copy's median: on this "
         "machine byte-identical library files differ by up to 25% in time by where their pages "
         "land (bench/common.py). "
         "Every engine's J_g is checked against the C one first (max abs difference: "
         + ", ".join(f"{k} {v:.1e}" for k, v in sorted(c["jg_max_abs_diff_vs_c"].items())) + ").", ""]
    for what, title in [("jg", "J_g evaluation"), ("terms", "All step terms (Hs, H, Jg, Jlm_w, p_e, R_e, r_0)"),
                        ("step", "One planner step")]:
        keys = [k for k in m if k.startswith(what + "/")]
        base = f"{what}/c"
        if not keys:
            continue
        rows = []
        for k in sorted(keys, key=lambda k: m[k]):
            eng = k.split("/", 1)[1]
            ratio = m[k] / m[base] if base in m else None
            label = ENGINE_LABELS.get(eng, eng)
            if eng == "c_strongest" and "c_strongest" in c:
                label = (f"generated C / C runtime, the strongest build measured (`{c['c_strongest']['flags']}` "
                         "after the package's flags; bench/flags_study.py), loop in C")
            rows.append([label, common.fmt_ns(m[k]),
                         f"{common.fmt_ns(rng[k][0])} - {common.fmt_ns(rng[k][1])}",
                         "1" if k == base else (_g(ratio) + "x" if ratio else "n/a")])
        L += [f"### {title}", ""] + _table(["engine", "median", "min - max", "vs C"], rows) + [""]
    s = c["scenario"]
    L += [f"Every step row runs the planner along scenario `{s['scenario']}` (mode {s['mode']}, "
          f"{s['damping']} damping, {s['integrator']}, {s['steps']} steps) as loaded by "
          "`symgen.planning.scenario.load_scenario`: the C row is `symgen_planner_step` in a loop "
          "in C (samples of 250 steps along the path, restarted at its end), the binding and Python rows are whole runs of "
          "`symgen.planning.backends.run` divided by the number of steps. The C build is the "
          "package's own (its library builder: "
          + " ".join(f for f in cbind_build.BASE_FLAGS if f != "-shared")
          + f" {cbind_build.LOCAL_BINDING}"
          + "".join(f" {f}" for f in c.get("package_host_isa_flags", []))
          + (" on this AVX host, symgen.cbind.build HOST_ISA" if c.get("package_host_isa_flags") else "")
          + "); the "
          "Pinocchio programs are bench/src/pinocchio_bench.cpp on the model of "
          "symgen/reference/pinocchio_model.py (`bench/pinocchio_cpp.py`)."
          + (f" The timed C loop steps the same planner as the C backend: its state after the "
             f"first steps differs from the backend's run log by {c['step_c_vs_backend_max_abs_diff']:.1e}."
             if "step_c_vs_backend_max_abs_diff" in c else ""), ""]
    for note in c.get("notes", []):
        L.append(f"- {note}")
    if c.get("notes"):
        L.append("")
    return L


def section_callgrind(cg: dict) -> list[str]:
    L = ["## 2. Instruction counts (callgrind)", "",
         "`valgrind --tool=callgrind --toggle-collect=FUNC`: counts only inside FUNC (and what it "
         "calls), exact and repeatable on a noisy machine (`bench/callgrind.py`; the C functions "
         "in the package's shared library, symbols bound at load time; built without the host ISA "
         "flag -mavx where the package adds it, since valgrind 3.19 cannot decode all of its VEX "
         "forms: the same operations in the SSE2 encoding).", ""]
    if "skipped" in cg:
        return L + [f"Skipped: {cg['skipped']}", ""]
    st = cg["step_c"]
    rows = [["C planner step (`symgen_planner_step`)", f"{st['per_step']:,.0f}",
             f"{st['calls']} steps of {cg['scenario']['scenario']}"],
            [f"C J_g (`{cg['robot']}_eval_Jg`)", f"{cg['jg_c']['per_call']:,.0f}", f"{cg['jg_c']['calls']} calls"]]
    for build, forms in cg.get("jg_pinocchio", {}).items():
        if not isinstance(forms, dict):
            continue
        if "skipped" in forms:
            rows.append([f"Pinocchio C++ J_g, {pinocchio_cpp.BUILDS[build]['label']}", "n/a", forms["skipped"]])
            continue
        for form, fn, what in (("jg", "bench_pin_jg", "2 passes"), ("jg_1pass", "bench_pin_jg_1pass", "1 pass")):
            rows.append([f"Pinocchio C++ J_g, {pinocchio_cpp.BUILDS[build]['label']}, {what} (`{fn}`)",
                         f"{forms[form]['per_call']:,.0f}", f"{forms[form]['calls']} calls"])
    L += _table(["function", "instructions per call", "sample"], rows) + [""]
    if "skipped" in cg.get("jg_pinocchio", {}):
        L += [f"- Pinocchio C++ skipped: {cg['jg_pinocchio']['skipped']}", ""]
    tot = st["per_step"]
    items = sorted(((k, v) for k, v in st["inclusive_per_step"].items() if k != "symgen_planner_step"),
                   key=lambda kv: -kv[1])
    L += ["Where one C step's instructions go (inclusive: a function's count includes its "
          "callees, so rows overlap; functions below 2% left out):", ""]
    L += _table(["function", "instructions per step", "share"],
                [[f"`{k}`", f"{v:,.0f}", f"{100 * v / tot:.1f}%"] for k, v in items]) + [""]
    return L


def _mm(r: dict, key: str) -> str:
    med, mn = r.get(f"{key}_ns"), r.get(f"{key}_min_ns")
    if med is None:
        return "n/a"
    return common.fmt_ns(med) + (f" ({common.fmt_ns(mn)})" if mn is not None else "")


def section_scaling(sc: dict) -> list[str]:
    rows = sc["rows"]
    L = ["## 3. Scaling with n (random robots)", "",
         f"`symgen.random_robot.random_robot_file(n, {sc['seed']})`, all revolute; generation is "
         "`python -m symgen.cli generate` (as `make generate`, interpreter start-up included), "
         "double then float; compile is `cc -O2 -std=c99 -c` of the expression file; the planner "
         "step runs a mode-1 scenario (2 cm move, DLS 0.01, Euler, 1000 steps) "
         "(`bench/bench_scaling.py`); Pinocchio J_g is the one-pass formulation in both builds.", ""]
    hdr = ["n", "generate double + float (s)", "expr.c (KB / lines)", "compile expr.c (s)",
           "CasADi ops (step)", "C J_g", "C terms", "C step", "Pinocchio J_g (library)",
           "Pinocchio J_g (header-only)", "instr / step", "of which expr", "instr / J_g (C)",
           "instr / J_g (Pinocchio library)", "instr / J_g (Pinocchio header-only)",
           "expr x86 code (KB)", "L1i misses / step", "step ns / 1k instr (min)"]
    body = []
    for r in rows:
        body.append([r["n"], f"{r['generate_double_s']:.2f} + {r['generate_float_s']:.2f}",
                     f"{r['expr_c_bytes'] / 1024:,.0f} / {r['expr_c_lines']:,}", f"{r['compile_expr_s']:.1f}",
                     f"{r['step_n_instructions']:,}", _mm(r, "jg_c"), _mm(r, "terms_c"),
                     _mm(r, "step_c"), _mm(r, "jg_pin_library"), _mm(r, "jg_pin_header_only")]
                    + [_g(r.get(k) and round(r[k])) for k in
                       ("step_instructions", "step_expr_instructions", "jg_c_instructions",
                        "jg_pin_library_instructions", "jg_pin_header_only_instructions")]
                    + [f"{r['expr_text_bytes'] / 1024:.0f}" if r.get("expr_text_bytes") else "n/a",
                       _g(r.get("step_I1_misses") and round(r["step_I1_misses"])),
                       f"{1000 * r['step_c_min_ns'] / r['step_instructions']:.0f}" if r.get("step_instructions") else "n/a"])
    L += _table(hdr, body) + ["", "Times: median (minimum) of the samples; the minimum is the better "
                              "estimate of the intrinsic cost when the machine is busy. L1i misses: "
                              "callgrind --cache-sim=yes over 200 steps (simulated I1: "
                              f"{rows[0].get('I1_config', '?')}); expr x86 code: nm size of the "
                              "expression function in the package's -O2 build.", ""]
    if sc.get("plot"):
        L += [f"![cost against n]({sc['plot']})", ""]
    return L


def section_options(opts: list[dict]) -> list[str]:
    L = ["## 4. CasADi code-generation options (step terms)", "",
         "Each variant is the `step` Function of symgen.model generated here with CasADi's "
         "CodeGenerator (symgen/model.py and symgen/codegen/ unchanged), checked against the "
         "baseline at every state to 1e-12 (`bench/bench_options.py`). C size, compile time and "
         "x86 instructions are of the step terms alone.", ""]
    for o in opts:
        base = o["variants"]["baseline"]
        rows = []
        for name, v in o["variants"].items():
            xi = v.get("x86_instructions")
            rel = f"{100 * (xi / base['x86_instructions'] - 1):+.1f}%" if xi and base.get("x86_instructions") else "n/a"
            code = v.get("x86_code_bytes")
            rows.append([name, f"{v['casadi_instructions']:,}", f"{v['c_bytes'] / 1024:.0f}",
                         f"{code / 1024:.0f}" if code else "n/a",
                         f"{v['compile_s']:.2f}", common.fmt_ns(v["ns"]), _g(xi and round(xi)), rel])
        L += [f"### {o['robot']} (n = {o['n']})", ""]
        L += _table(["variant", "CasADi ops", "C KB", "x86 code KB", "compile (s)", "ns / eval", "x86 instr / eval",
                     "vs baseline"], rows) + [""]
    L += ["- baseline: the `step` Function as symgen.model builds it (Function option "
          "`{\"cse\": True}`); no_cse: the same outputs without that option; cse_outputs: "
          "`casadi.cse` on the outputs instead; no_live_variables: Function option "
          "`live_variables: False` (every operation its own variable); avoid_stack: CodeGenerator "
          "option `avoid_stack: True` (the work variables in the work array w instead of locals); "
          "max_declarations_per_line_1: CodeGenerator option `max_declarations_per_line: 1`; "
          "compiled_Os: the baseline's C compiled with -Os instead of -O2 (a build flag, for the "
          "code size). x86 code KB: nm size of the function in the variant's library.", ""]
    return L


def _cliff(rows: list[dict]) -> float | None:
    """Largest ratio of (step ns per step instruction) at some n to that at the smallest n."""
    pts = [(r["n"], r["step_c_min_ns"] / r["step_instructions"]) for r in rows
           if r.get("step_c_min_ns") and r.get("step_instructions")]
    if len(pts) < 2:
        return None
    pts.sort()
    return max(v for _, v in pts) / pts[0][1]


def section_goals(c: dict, cg: dict, sc: dict, fl: dict) -> list[str]:
    m, lo = c["median_ns"], {k: v[0] for k, v in c["range_ns"].items()}
    step = m.get("step/c")
    L = ["## Goals (issue 13)", "",
         "Ratios are measured side by side in one process (the Pinocchio builds are loaded into "
         "the Python process beside the C library and timed in the same rounds); the paired "
         "ratio is the median over rounds of (Pinocchio J_g median / C step median) within the "
         "round.", ""]
    rows = []
    ps = c.get("paired_strongest")
    if ps:
        rows.append(["one full planner step vs the strongest Pinocchio J_g build alone (header-only, "
                     "-O3 -march=native, 1 pass) >= 3x faster, paired ratio (ratio of minima in brackets)",
                     f"{ps['pin_over_step_median']:.2f}x ({lo[STRONGEST_PIN] / lo['step/c']:.2f}x)",
                     _ok(ps["pin_over_step_median"] >= GOAL_PIN_RATIO)])
        if "pin_over_strongest_step_median" in ps and "step/c_strongest" in lo:
            rows.append(["the same with the strongest C build measured "
                         f"(`{c['c_strongest']['flags']}`; the strongest of each, side by side)",
                         f"{ps['pin_over_strongest_step_median']:.2f}x "
                         f"({lo[STRONGEST_PIN] / lo['step/c_strongest']:.2f}x)",
                         _ok(ps["pin_over_strongest_step_median"] >= GOAL_PIN_RATIO)])
    else:
        rows.append(["one full planner step vs the strongest Pinocchio J_g build >= 3x faster", "n/a",
                     "Pinocchio not built"])
    rows.append([f"one step on the bench machine <= {GOAL_STEP_NS / 1000:.2f} us (paper-4.1, C, the package's "
                 "build; median, minimum in brackets)",
                 f"{common.fmt_ns(step)} ({common.fmt_ns(lo.get('step/c'))})",
                 _ok(None if step is None else step <= GOAL_STEP_NS)])
    strong = m.get("step/c_strongest")
    if strong is not None:
        rows.append([f"one step on the bench machine <= {GOAL_STEP_NS / 1000:.2f} us, the strongest C build "
                     f"measured (`{c['c_strongest']['flags']}`)",
                     f"{common.fmt_ns(strong)} ({common.fmt_ns(lo.get('step/c_strongest'))})",
                     _ok(strong <= GOAL_STEP_NS)])
    tg = fl.get("targets", {}).get("O2", {})
    for t, goal, what in (("m4", GOAL_M4_INSTR, "Cortex-M4F float, instructions per step (QEMU count, mean)"),
                          ("m7", GOAL_M7_INSTR, "Cortex-M7 double, instructions per step (same ratio: "
                           f"{GOAL_M4_INSTR:,} x {ISSUE_M7:,} / {ISSUE_M4:,})")):
        v = tg.get(t, {}).get("instructions_step_mean")
        rows.append([f"{what} <= {goal:,.0f}, the target build (-O2)", _g(v and round(v)),
                     _ok(None if v is None else v <= goal)])
        # the same with the fewest-instruction flags of the flags study that keep the contract
        ok = [(x[t]["instructions_step_mean"], name, x["opt"]) for name, x in fl.get("targets", {}).items()
              if x.get(t, {}).get("within_contract") and x[t].get("instructions_step_mean")]
        if ok:
            best, name, opt = min(ok)
            rows.append([f"{what} <= {goal:,.0f}, the best flags of section 'Compiler flags' within the "
                         f"contract (`{opt}`)", _g(round(best)), _ok(best <= goal)])
    cl = _cliff(sc["rows"])
    nmax = max(r["n"] for r in sc["rows"])
    rows.append([f"cost per step linear in n up to {nmax}, no cliff: step ns per step instruction within "
                 f"{GOAL_CLIFF}x of the smallest n's (minima; section 3)",
                 "n/a" if cl is None else f"{cl:.2f}x", _ok(None if cl is None else cl <= GOAL_CLIFF)])
    for n, lim in GOAL_GEN_S.items():
        r = next((r for r in sc["rows"] if r["n"] == n), None)
        if r is None and n != max(GOAL_GEN_S):
            continue
        rows.append([f"`make generate` (double + float) <= {lim:.0f} s for n = {n}",
                     f"{r['generate_total_s']:.1f} s" if r else "n/a (not run)",
                     _ok(r["generate_total_s"] <= lim) if r else "n/a"])
    for key, what in ((STRONGEST_PIN, "strongest Pinocchio J_g"), (LIBRARY_PIN, "Pinocchio J_g, library, 2 passes")):
        if key in m:
            rows.append([f"(for reference) C J_g vs {what}",
                         f"{m[key] / m['jg/c']:.2f}x faster ({lo[key] / lo['jg/c']:.2f}x)", ""])
    if LIBRARY_PIN in m and step:
        rows.append(["(for reference) C step vs Pinocchio J_g, library, 2 passes (the reference's formulation)",
                     f"{m[LIBRARY_PIN] / step:.2f}x", ""])
    for build, spec in pinocchio_cpp.BUILDS.items():
        pj = cg.get("jg_pinocchio", {}).get(build, {})
        if "per_step" in cg.get("step_c", {}) and "jg_1pass" in pj:
            r2 = pj["jg_1pass"]["per_call"] / cg["step_c"]["per_step"]
            rows.append([f"(for reference) in instructions: Pinocchio J_g {spec['label']}, 1 pass / C step",
                         f"{r2:.2f}x", ""])
    return L + _table(["goal", "measured", ""], rows) + [""]


def section_bound(ab: dict, c: dict) -> list[str]:
    """The arithmetic lower bound of each part against its measured time."""
    L = ["## Arithmetic lower bound", "",
         "bound = a part's floating-point operations / the machine's scalar FP throughput "
         "(`bench/arith_bound.py`). Operations are counted, not estimated: the runtime, the "
         "generated model and the bench drivers linked statically with the package's flags "
         "(-O2 -std=c99 -ffp-contract=off), `callgrind --dump-instr=yes --toggle-collect=FUNC` "
         "for how often each instruction ran (libm's included), objdump for which are FP "
         "arithmetic (add/sub/mul/min/max, FMA, div, sqrt; moves, sign flips, compares and "
         "conversions are not counted). Throughput is measured on this machine by "
         "bench/src/fp_throughput.c (independent dependency chains, so it is throughput, not "
         "latency; best of several runs). bound = max(N_am t_am, N_div t_div + N_sqrt t_sqrt): "
         "the adders/multipliers and the divider work in parallel.", ""]
    if "skipped" in ab:
        return L + [f"Skipped: {ab['skipped']}", ""]
    tp = ab["throughput"]
    L += [f"Measured throughput: t_am = {tp['t_am_ns']:.3f} ns per scalar add or multiply "
          f"({tp['am_per_ns']:.1f} per ns), t_div = {tp['t_div_ns']:.2f} ns per division, "
          f"t_sqrt = {tp['t_sqrt_ns']:.2f} ns per square root.", ""]
    m, lo = c["median_ns"], {k: v[0] for k, v in c["range_ns"].items()}
    measured = {"step": "step/c", "J_g": "jg/c"}
    rows = []
    for name, p in ab["parts"].items():
        key = measured.get(name)
        t = m.get(key) if key else None
        rows.append([name, f"{p['instructions']:,.0f}", f"{p['am']:,.0f}", f"{p['fma']:,.0f}",
                     f"{p['div']:,.0f}", f"{p['sqrt']:,.0f}", common.fmt_ns(p["bound_ns"]),
                     common.fmt_ns(t) if t else "", f"{t / p['bound_ns']:.1f}x ({lo[key] / p['bound_ns']:.1f}x)"
                     if t else ""])
    L += _table(["part", "x86 instructions", "add/sub/mul/min/max", "FMA", "div", "sqrt", "bound",
                 "measured (median)", "measured / bound (minimum)"], rows)
    L += ["", f"Operation counts per call over {ab['steps']} steps of {ab['scenario']} (the step and its "
          "parts) and 64 J_g calls at random states. The FMA instructions are glibc's "
          "`__sincos_fma` (its FMA variant, chosen at run time), not the package's code "
          "(-ffp-contract=off).", ""]
    return L


def section_latency(lf: dict, c: dict) -> list[str]:
    """bench/latency_floor.py: the step's data-dependent core against the whole step."""
    if not lf or "best_ns" not in lf:
        return []
    L = ["## The step's data-dependent core (latency floor)", "",
         "`bench/latency_floor.py` (bench/src/latency_floor.c, statically linked; the paper robot "
         f"along {lf['scenario']}): each part timed as a dependency chain, every call waiting for "
         "the last one's result; *terms* = the joints' sin/cos and the expression code, *dls* = "
         "the mode's DLS solve (factor, sigma, solve), *core* = terms, then the DLS on their J_g, "
         "then the next joints from its qdot (what a step cannot overlap with itself), *step* = "
         f"`symgen_planner_step`. Best ns per call over {lf['repeats']} alternating runs of each "
         "build, one process per build (load average " + lf.get("loadavg", "?") + ").", ""]
    rows = []
    for label, b in lf["best_ns"].items():
        rows.append([label, f"`{lf['flags'][label]}`", f"{b['terms']:.0f}", f"{b['dls']:.0f}", f"{b['core']:.0f}",
                     f"{b['step']:.0f}", f"{100 * b['core'] / b['step']:.0f}%", f"{b['step'] - b['core']:.0f}"])
    L += _table(["build", "flags", "terms", "dls", "core", "step", "core / step", "step - core"], rows)
    strong = lf["best_ns"].get("strongest")
    m = c.get("median_ns", {})
    pin, step_s = m.get(STRONGEST_PIN), m.get("step/c_strongest")
    if strong and pin and step_s:
        need = pin / GOAL_PIN_RATIO
        floor = step_s * strong["core"] / strong["step"]
        rest = step_s - floor
        verdict = (f"so the 3x would need the work outside the core cut from about {rest:.0f} ns to at most "
                   f"{need - floor:.0f} ns" if floor <= need else
                   "so no cut outside the core reaches the 3x: it needs a faster expression code or DLS chain")
        L += ["", f"- The 3x goal needs a step of at most {need:.0f} ns (the strongest Pinocchio J_g, "
              f"{pin:.0f} ns in section 1, over 3). The strongest C step there took {step_s:.0f} ns; its core "
              f"is {100 * strong['core'] / strong['step']:.0f}% of the step here, so with everything outside "
              f"the core free the step would take about {floor:.0f} ns ({pin / floor:.2f}x; an estimate "
              f"across the two runs, scaled by this run's core / step), {verdict}."]
    pk = lf["best_ns"].get("package")
    sse = lf["best_ns"].get("package, SSE2 encoding")
    if pk and sse:
        L += [f"- The package's `-mavx` (symgen.cbind.build HOST_ISA) against the same build in x86-64's "
              f"SSE2 encoding: core {sse['core']:.0f} -> {pk['core']:.0f} ns, step {sse['step']:.0f} -> "
              f"{pk['step']:.0f} ns, the same bits. In the SSE encodings the core costs more than its two "
              f"parts ({sse['terms']:.0f} + {sse['dls']:.0f} ns); with VEX it is about their sum."]
    return L + [""]


def section_flags(fl: dict) -> list[str]:
    L = ["## Compiler flags", "",
         "`bench/flags_study.py`: the same code under other flags, checked against the tolerance "
         "contract before its speed counts; docs/firmware-flags.md draws the conclusions.", ""]
    h = fl.get("host")
    if h:
        base = h["variants"]["O2"]
        rows = []
        for name, v in h["variants"].items():
            ct = v["contract"]
            rows.append([name, f"`{v['flags']}`", common.fmt_ns(v["step_ns_median"]),
                         common.fmt_ns(v["step_ns_min"]),
                         f"{100 * (v['step_ns_min'] / base['step_ns_min'] - 1):+.0f}%",
                         common.fmt_ns(v["jg_ns_min"]) if "jg_ns_min" in v else "n/a",
                         common.fmt_ns(v["terms_ns_min"]) if "terms_ns_min" in v else "n/a",
                         v.get("packed_fp_instructions_in_library", "n/a"),
                         _g(v.get("instructions_per_step") and round(v["instructions_per_step"])),
                         v["fma_instructions_in_library"],
                         f"{ct['worst_ratio']:.2f} ({'yes' if ct['within_contract'] else 'NO'})"])
        L += [f"### Host (x86-64, {fl['machine']['cpu']}, {fl['machine']['cc']})", "",
              f"One process, the variants interleaved over {h['rounds']} rounds along {h['scenario']}; "
              "contract: the five paper scenarios against the numpy reference planner as "
              "tests/planner/test_planner_reference.py (statuses equal, worst ratio <= K_TOL = 64).", ""]
        L += _table(["variant", "flags", "step median", "step min", "min vs O2", "J_g min", "step terms min",
                     "packed FP instructions in the library", "instructions / step",
                     "FMA instructions in the library", "worst ratio (within contract)"], rows) + [""]
    tg = fl.get("targets")
    if tg:
        rows = []
        for name, v in tg.items():
            for t in ("m4", "m7"):
                x = v.get(t, {})
                unfit = [k for k, sc in x.get("scenarios", {}).items() if not sc["fit"]]
                rows.append([name, t.upper(), f"`{v['opt']}`", _g(x.get("instructions_step_mean") and round(x["instructions_step_mean"])),
                             _g(x.get("instructions_step_max")), _g(x.get("footprint_text")),
                             _g(x.get("stack_step_bytes")),
                             {True: "yes", False: "NO", None: "n/a"}[x.get("pass")],
                             {True: "yes", False: "NO", None: "n/a"}[x.get("within_contract")]
                             + (f" (not fit for float, reported only: {', '.join(unfit)})" if unfit else "")])
        L += [f"### Cortex-M4F float / Cortex-M7 double ({fl['machine']['arm_cc']}, QEMU)", "",
              "`make -C target m4 m7 OPT=...` into bench/build/flags/, every variant compared by the "
              "harness with the same host reference (-O2 -ffp-contract=off); pass = every scenario "
              "fit for the precision within 4 cond(M_c) u with equal statuses (target/BENCHMARKS-target.md). "
              "The harness's own check of a double build is stricter (1e-12, equality with the host build up "
              "to printing), which FMA contraction cannot meet by construction: its verdict and the "
              "contract's are both shown.", ""]
        L += _table(["variant", "target", "OPT", "instructions / step (mean)", "max", "footprint text (B)",
                     "stack / step measured (B)", "harness check passes", "within the contract"], rows) + [""]
    return L


def section_findings(c: dict, cg: dict, opts: list[dict], ab: dict | None = None, sc: dict | None = None) -> list[str]:
    """Statements computed from this run's numbers (no hand-written claims)."""
    L = ["## Findings (computed from the numbers above)", ""]
    ab, sc = ab or {}, sc or {}
    if "parts" in ab and "expr_source_trig" in ab:
        e, src = ab["parts"]["expression code (inside the step)"], ab["expr_source_trig"]
        st = ab["parts"]["step"]
        L.append(f"- sin/cos once per joint: the C source of `{ab['robot']}_step` calls sin {src['sin']} and cos "
                 f"{src['cos']} times for n = {ab['n']} joints (it takes the joints' cos and sin as its input "
                 f"`trig`, filled by the generated glue with the runtime's `symgen_sincos`); one expression "
                 f"evaluation makes {e['trig_calls']:.0f} libm sin/cos calls, one whole step "
                 f"{st['trig_calls']:.0f} libm calls and {st.get('runtime_sincos_calls', float('nan')):.0f} runtime "
                 "sincos (one range reduction each: n for the joints, the rest for the runtime's own rotations; "
                 "callgrind).")
    if "parts" in ab:
        st, tp = ab["parts"]["step"], ab["throughput"]
        m = c["median_ns"]
        if "step/c" in m:
            below = st["bound_ns"] <= GOAL_STEP_NS
            verdict = (f"At the bound the step would be below the {GOAL_STEP_NS:.0f} ns goal: what separates it "
                       "from the goal is latency (dependency chains), not the operation count." if below else
                       f"Even at the bound the step would be above the {GOAL_STEP_NS:.0f} ns goal: the operation "
                       "count itself has to fall.")
            L.append(f"- One step does {st['am'] + st['fma']:,.0f} FP add/sub/mul/FMA, {st['div']:.0f} divisions and "
                     f"{st['sqrt']:.0f} square roots: {common.fmt_ns(st['bound_ns'])} at this machine's measured "
                     f"throughput; the measured step ({common.fmt_ns(m['step/c'])}) is "
                     f"{m['step/c'] / st['bound_ns']:.1f}x that bound. " + verdict)
    rows = [r for r in sc.get("rows", []) if r.get("step_instructions") and r.get("expr_text_bytes")]
    if len(rows) >= 2:
        per = ", ".join(f"n = {r['n']}: {1000 * r['step_c_min_ns'] / r['step_instructions']:.0f}" for r in rows)
        miss = ", ".join(f"{r['step_I1_misses']:,.0f} / {r['expr_text_bytes'] / 64:,.0f}" for r in rows
                         if r.get("step_I1_misses") is not None)
        L.append(f"- Instruction cache: step ns per 1,000 instructions (minima, all n timed interleaved): {per}. "
                 f"L1i misses per step / 64-byte lines of expression code, same n: {miss}: from the n where the "
                 "expression code exceeds the 32 KiB L1i, every step fetches all of it again from L2 (about one "
                 "miss per line), which grows linearly with n.")
    inc = cg.get("step_c", {}).get("inclusive_per_step", {})
    chk = {k: inc[k] for k in ("terms_all_finite", "symgen_k_finite") if k in inc}
    if chk and "per_step" in cg.get("step_c", {}):
        L.append("- Per-step finiteness checks (inclusive, callgrind): "
                 + ", ".join(f"`{k}` {v:,.0f}" for k, v in chk.items())
                 + f" instructions of {cg['step_c']['per_step']:,.0f} ("
                 + f"{100 * sum(chk.values()) / cg['step_c']['per_step']:.0f}%).")
    st = cg.get("step_c", {})
    expr = st.get("inclusive_per_step", {}).get(f"{cg.get('robot')}_step")
    if "per_step" in st and expr:
        tot = st["per_step"]
        L.append(f"- The expression code is {expr:,.0f} of the {tot:,.0f} instructions of one C step "
                 f"({100 * expr / tot:.0f}%); the runtime around it is the other {tot - expr:,.0f}.")
    m = c["median_ns"]
    pins = {k: v for k, v in m.items() if k.startswith("jg/pinocchio_")}
    if pins:
        fastest = min(pins, key=pins.get)
        L.append(f"- Fastest Pinocchio J_g measured: {ENGINE_LABELS.get(fastest[3:], fastest)}, "
                 f"{common.fmt_ns(pins[fastest])} median ({pins[fastest] / m['jg/c']:.2f}x the generated C J_g, "
                 f"{pins[fastest] / m['step/c']:.2f}x one C planner step).")
    if "step/c_binding" in m and "step/python" in m:
        L.append(f"- Per step, the C planner through the Python binding costs {m['step/c_binding'] / m['step/c']:.1f}x "
                 f"the C loop (the Python side of each step), the Python reference planner "
                 f"{m['step/python'] / m['step/c']:.0f}x.")
    for o in opts:
        v = o["variants"]
        base = v["baseline"].get("x86_instructions")
        if base:
            L.append(f"- {o['robot']} (n = {o['n']}): the step terms as symgen generates them take {base:,.0f} "
                     "x86 instructions per evaluation; "
                     + ", ".join(f"{k} {100 * (v[k]['x86_instructions'] / base - 1):+.1f}%"
                                 for k in v if k != "baseline" and v[k].get("x86_instructions")) + ".")
    return L + [""]


def section_target() -> list[str]:
    L = ["<!-- BEGIN embedded target section: included verbatim from target/BENCHMARKS-target.md "
         "by bench/run_all.py; edit that file, not this block -->"]
    if TARGET_MD.exists():
        L.append(TARGET_MD.read_text().rstrip("\n"))
    else:
        L += ["## Embedded target", "", "(target/BENCHMARKS-target.md not present yet)"]
    L.append("<!-- END embedded target section -->")
    return L + [""]


def _nlp_rows(data) -> list[str] | None:
    if isinstance(data, dict):
        for key in ("runs", "results", "solves", "problems"):
            if isinstance(data.get(key), list):
                return _nlp_rows(data[key])
        if all(not isinstance(v, (dict, list)) for v in data.values()):
            return _table(["entry", "value"], [[k, _g(v) if isinstance(v, float) else v] for k, v in data.items()])
        if all(isinstance(v, dict) for v in data.values()):
            keys = sorted({k for v in data.values() for k in v if not isinstance(v[k], (dict, list))})
            return _table(["name"] + keys, [[name] + [_g(v.get(k)) if isinstance(v.get(k), float) else v.get(k, "")
                                                    for k in keys] for name, v in data.items()])
    if isinstance(data, list) and data and all(isinstance(r, dict) for r in data):
        keys = []
        for r in data:
            keys += [k for k in r if k not in keys and not isinstance(r[k], (dict, list))]
        return _table(keys, [[_g(r.get(k)) if isinstance(r.get(k), float) else r.get(k, "") for k in keys] for r in data])
    return None


def section_nlp() -> list[str]:
    L = ["<!-- BEGIN NLP section: generated by bench/run_all.py from bench/nlp_times.json -->",
         "## NLP solve times", ""]
    if NLP_JSON.exists():
        try:
            data = json.loads(NLP_JSON.read_text())
        except json.JSONDecodeError as e:
            L.append(f"bench/nlp_times.json is not valid JSON: {e}")
        else:
            rows = _nlp_rows(data)
            L += [f"From `bench/nlp_times.json` (written by the NLP benchmarks).", ""]
            L += rows if rows else ["```json", json.dumps(data, indent=2, sort_keys=True), "```"]
    else:
        L.append("(bench/nlp_times.json not present yet)")
    L += ["", "<!-- END NLP section -->"]
    return L + [""]


def render(results: dict) -> str:
    mi = results["machine"]
    c, cg, sc, opts = results["compare"], results["callgrind"], results["scaling"], results["options"]
    ab, fl = results.get("bound", {"skipped": "not run"}), results.get("flags", {})
    L = ["# symgen benchmarks", "",
         "Written by `bench/run_all.py` (`make bench`); do not edit by hand (the embedded-target "
         "and NLP sections are included from their own files). Speed is measured here, not "
         "asserted in tests.", "",
         "Regenerate: `.venv/bin/python bench/run_all.py` (or `make bench`); single parts: "
         "`bench/bench_compare.py`, `bench/arith_bound.py`, `bench/callgrind.py`, `bench/bench_scaling.py`, "
         "`bench/bench_options.py [--random 12]`, `bench/flags_study.py`, `bench/bench_trees.py`, `bench/latency_floor.py`.", "",
         "## Machine", ""]
    L += _table(["", ""], [["CPU", mi["cpu"]], ["nproc", mi["nproc"]], ["kernel", mi["kernel"]],
                           ["C compiler", mi["cc"]], ["C++ compiler", mi["cxx"]], ["Python", mi["python"]],
                           ["CasADi", mi["casadi"]], ["numpy", mi["numpy"]], ["Pinocchio", mi["pinocchio"]],
                           ["valgrind", mi["valgrind"]], ["OpenBLAS env", mi.get("openblas_env", "?")],
                           ["load average (1 / 5 / 15 min), start and end of the run",
                            f"{mi.get('loadavg_start', '?')}; {results.get('loadavg_end', '?')}"]])
    L += ["", "Wall times are medians on a shared 2-core machine: expect tens of percent of noise "
          "between runs (more when the load average is above the core count); the minima are the "
          "better estimate of the intrinsic cost on a busy machine; the callgrind counts are exact "
          "and repeatable.", ""]
    L += section_goals(c, cg, sc, fl)
    L += section_findings(c, cg, opts, ab, sc)
    L += [LATENCY, FORMULATION, STEP_TRIMS, DLS_KERNELS, LOOP_QR_PAIRS, REGISTER_PRESSURE]
    L += section_compare(c) + section_bound(ab, c) + section_callgrind(cg) + section_scaling(sc)
    L += section_latency(results.get("latency", {}), c)
    L += section_options(opts) + section_flags(fl)
    L += bench_trees.section(results["trees"]) if "trees" in results else []
    L += [CAMPAIGNS, EARLIER]
    L += section_target() + section_nlp()
    return "\n".join(L).rstrip("\n") + "\n"


def stages(quick: bool) -> list[tuple[str, object]]:
    """The benchmarks in the order they run: (result key, a function giving its result)."""
    def options():
        opts = [bench_options.run("xu2008", quick=quick, more=not quick)]
        if not quick:
            opts += [bench_options.run(None, random_n=12, more=True), bench_options.run(None, random_n=16, more=True)]
        return opts

    def nlp():
        import bench_nlp

        bench_nlp.main()  # writes bench/nlp_times.json, rendered in the NLP section
        return None

    out = [("compare", lambda: bench_compare.run("paper-4.1", quick=quick)),
           ("callgrind", lambda: callgrind.run("paper-4.1", quick=quick)),
           ("bound", lambda: arith_bound.run("paper-4.1", quick=quick)),
           ("latency", lambda: latency_floor.run(quick=quick)),
           ("scaling", lambda: bench_scaling.run((3, 6) if quick else SCALING_NS, quick=quick, make_plot=not quick)),
           ("flags", lambda: flags_study.run(quick=quick)),
           ("trees", lambda: bench_trees.run(quick=quick)),
           ("options", options)]
    return out if quick else out + [("nlp", nlp)]


def run(quick: bool = False, save=None) -> dict:
    """Every benchmark; `save(res)` is called after each one (the partial results survive a
    failure in a later one). A progress bar (symgen.progress: on a terminal only) names the
    benchmark that is running."""
    t0 = time.perf_counter()
    save = save or (lambda r: None)
    res = {"machine": common.machine_info()}
    todo = stages(quick)
    with progress.bar(total=len(todo), desc="bench", unit="benchmark") as b:
        for key, fn in todo:
            b.update(0, running=key)
            value = fn()
            if value is not None:
                res[key] = value
            save(res)
            b.update(1)
    res["elapsed_s"] = time.perf_counter() - t0
    res["loadavg_end"] = common.load_average()
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="tiny configuration (for the smoke test)")
    ap.add_argument("--out", type=Path, default=OUT_MD, help="Markdown output (default BENCHMARKS.md)")
    ap.add_argument("--from-json", type=Path, help="re-render from saved results instead of running")
    a = ap.parse_args(argv)
    if a.from_json:
        res = json.loads(a.from_json.read_text())
    else:
        out = common.BUILD / ("results-quick.json" if a.quick else "results.json")
        out.parent.mkdir(parents=True, exist_ok=True)

        def save(r):
            out.write_text(json.dumps(r, indent=2, sort_keys=True) + "\n")

        res = run(a.quick, save)
        save(res)
    a.out.write_text(render(res))
    print(f"bench: wrote {a.out} ({res.get('elapsed_s', 0):.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
