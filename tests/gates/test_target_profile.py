"""target/tb_profile.py: instructions per function inside the calls of one function, from QEMU's
translation-block log. A synthetic log in QEMU 7.2's format (`-d in_asm,exec,nochain`) with
known counts; the `make -C target profile-m4` run itself is a developer tool, not run here."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "target"))
import tb_profile as target_profile  # noqa: E402


def _tb(host: str, pc: int, fn: str, n: int | None) -> str:
    """One TB execution; with n, its translation (n instructions) first, as QEMU prints it."""
    out = ""
    if n is not None:
        out += "----------------\nIN: " + fn + "\n"
        out += "".join(f"0x{pc + 2 * i:08x}:  bf00       nop      \n" for i in range(n)) + "\n"
    return out + f"Trace 0: {host} [00800408/{pc:08x}/00000110/ff020200] {fn}\n"


def test_counts_only_inside_the_calls_and_reuses_cached_blocks(tmp_path):
    log = tmp_path / "qemu.log"
    text = _tb("0x1000", 0x100, "run_scenario", 5)             # harness: not counted
    text += _tb("0x1100", 0x200, "symgen_planner_step", 3)     # call 1
    text += _tb("0x1200", 0x300, "stage_rates", 4)
    text += _tb("0x1200", 0x300, "stage_rates", None)          # cached TB, run again
    text += _tb("0x1300", 0x208, "symgen_planner_step", 2)
    text += _tb("0x1400", 0x110, "run_scenario", 7)            # back in the caller
    text += _tb("0x1500", 0x400, "memset", 9)                  # harness's own call: not counted
    text += _tb("0x1000", 0x100, "run_scenario", None)
    text += _tb("0x1100", 0x200, "symgen_planner_step", None)  # call 2, all cached
    text += _tb("0x1200", 0x300, "stage_rates", None)
    text += _tb("0x1400", 0x110, "run_scenario", None)
    log.write_text("cpu_io_recompile: rewound execution of TB to 00000100\n" + text)
    calls, per_fn, per_pc = target_profile.read_log(log, "symgen_planner_step")
    assert calls == 2
    assert dict(per_fn) == {"symgen_planner_step": 3 + 2 + 3, "stage_rates": 4 + 4 + 4}
    assert per_pc[0x300] == 3 and per_pc[0x200] == 2 and per_pc[0x208] == 1 and 0x400 not in per_pc
    md = target_profile.table(per_fn, calls, 10, "function")
    assert "| `stage_rates` | 6.0 | 60.0% |" in md and "| all | 10.0 | 100% |" in md


def test_no_call_is_an_error(tmp_path, capsys):
    log = tmp_path / "qemu.log"
    log.write_text(_tb("0x1000", 0x100, "run_scenario", 5))
    elf = tmp_path / "harness.elf"
    elf.write_bytes(b"")
    assert target_profile.main([str(log), str(elf)]) == 1
    assert "no call of symgen_planner_step" in capsys.readouterr().err
    assert target_profile.main([str(tmp_path / "missing.log"), str(elf)]) == 2
