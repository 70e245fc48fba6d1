"""Where a planner step's instructions go on an ARM target: per function (or per source line),
from QEMU's own log of the translation blocks it ran.

    make -C target profile-m4 [OPT=...]      # or profile-m7; H_STEPS=50 steps per scenario
    python target/tb_profile.py LOG ELF [--lines] [--within symgen_planner_step] [--top 30]

LOG is `qemu-system-arm ... -d in_asm,exec,nochain -D LOG` of the harness: `in_asm` prints
each translation block (TB) once, with its instructions; `exec` with `nochain` prints every
execution of a TB (its host address, guest PC and the function it starts in). A TB's
instructions are counted once per execution. Counting stops at an exception or an icount
rewind inside a TB, so the figures are upper bounds by at most one TB per such event (the
harness's timed region has none). Only the instructions executed from a call of `--within`
(the harness calls it from run_scenario) until control is back in its caller are counted,
so the harness's own work is left out; with -flto the runtime's functions are inlined into
fewer, larger ones, whose names the table shows. --lines attributes each instruction to its
source line (arm-none-eabi-addr2line on ELF, built with -g).
"""
from __future__ import annotations

import argparse
import collections
import re
import subprocess
import sys
from pathlib import Path

TRACE = re.compile(r"Trace \d+: (0x[0-9a-f]+) \[[0-9a-f]+/([0-9a-f]+)/[0-9a-f]+/[0-9a-f]+\] ?(\S*)")


def read_log(path: Path, within: str):
    """(calls, counts): the number of calls of `within`, and the instructions executed inside
    them per function and per guest address."""
    tb: dict[str, list[int]] = {}   # host address of a TB -> its guest instruction addresses
    pending: list[int] | None = None
    inside = False
    caller = None
    calls = 0
    per_fn: collections.Counter = collections.Counter()
    per_pc: collections.Counter = collections.Counter()
    last_fn = None
    with path.open(errors="replace") as f:
        for line in f:
            if line.startswith("IN:"):
                pending = []
            elif pending is not None and line.startswith("0x"):
                pending.append(int(line.split(":", 1)[0], 16))
            elif line.startswith("Trace"):
                m = TRACE.match(line)
                if not m:
                    continue
                host, _pc, fn = m.groups()
                if pending is not None:
                    tb[host] = pending   # a TB's first execution follows its translation
                    pending = None
                if not inside and fn.startswith(within) and last_fn is not None and not last_fn.startswith(within):
                    inside, caller, calls = True, last_fn, calls + 1
                elif inside and fn == caller:
                    inside = False
                if inside:
                    ins = tb.get(host, [])
                    per_fn[fn] += len(ins)
                    per_pc.update(ins)
                last_fn = fn
    return calls, per_fn, per_pc


def source_lines(elf: Path, per_pc: collections.Counter) -> collections.Counter:
    addrs = sorted(per_pc)
    try:
        proc = subprocess.run(["arm-none-eabi-addr2line", "-e", str(elf), *[hex(a) for a in addrs]],
                              capture_output=True, text=True)
    except OSError as e:
        raise SystemExit(f"profile: arm-none-eabi-addr2line: {e.strerror}")
    if proc.returncode != 0:
        raise SystemExit(f"profile: {elf}: {(proc.stderr.strip().splitlines() or ['arm-none-eabi-addr2line failed'])[-1]}")
    out = proc.stdout.splitlines()
    lines: collections.Counter = collections.Counter()
    for a, loc in zip(addrs, out):
        path, _, rest = loc.rpartition(":")
        lines[f"{Path(path).name}:{rest.split()[0] if rest else '?'}"] += per_pc[a]
    return lines


def table(counts: collections.Counter, calls: int, top: int, what: str) -> str:
    total = sum(counts.values())
    rows = [f"| {what} | instructions per call | share |", "| --- | --- | --- |"]
    for name, c in counts.most_common(top):
        rows.append(f"| `{name}` | {c / calls:,.1f} | {100 * c / total:.1f}% |")
    rows.append(f"| all | {total / calls:,.1f} | 100% |")
    return "\n".join(rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("log", type=Path)
    ap.add_argument("elf", type=Path)
    ap.add_argument("--within", default="symgen_planner_step")
    ap.add_argument("--lines", action="store_true")
    ap.add_argument("--top", type=int, default=30)
    a = ap.parse_args(argv)
    for p in (a.log, a.elf):
        if not p.is_file():
            print(f"profile: {p}: no such file", file=sys.stderr)
            return 2
    calls, per_fn, per_pc = read_log(a.log, a.within)
    if calls == 0:
        print(f"profile: {a.log}: no call of {a.within} in the log (was it run with -d in_asm,exec,nochain?)",
              file=sys.stderr)
        return 1
    print(f"{calls} calls of `{a.within}`\n")
    print(table(per_fn, calls, a.top, "function"))
    if a.lines:
        print()
        print(table(source_lines(a.elf, per_pc), calls, a.top, "source line"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
