"""The options symgen gives CasADi's CodeGenerator: one table, used by the generator
(symgen.codegen.generator) and by the benchmark of the alternatives (bench/bench_options.py).

What the alternatives measured (issue 13; BENCHMARKS.md section 4, `bench/bench_options.py
--more`, x86 instructions per evaluation of the step terms under callgrind, exact):

- `avoid_stack: True` (work variables in the work array instead of C locals): +18% for
  xu2008 (5,394 against 4,587) and more machine code (29 KB against 25 KB): not used.
- Function option `live_variables: False` (every operation its own variable): +1%: not used
  (the default, True, reuses variables).
- `max_declarations_per_line`: only the layout of the declarations; the machine code is
  identical: left at CasADi's default.
- The Function option `cse` (symgen.model.function) stays: -3.7% against no cse.

None of CasADi's options splits or loops the straight-line expression code, so none changes
its size much; what the size does to the instruction cache is measured in BENCHMARKS.md
section 3 (scaling).
"""
from __future__ import annotations


def codegen_options(precision: str) -> dict:
    """CodeGenerator options for `precision` ("double" or "float"): a header, casadi_real the
    precision's C type, casadi_int plain int, no verbose comments."""
    return {"with_header": True, "casadi_real": precision, "casadi_int": "int", "verbose": False}
