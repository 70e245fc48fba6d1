"""The planner's modes as data (docs/planner.md "Modes"): which task rows a mode stacks and
what the base does.

The C runtime holds the one table (runtime_c/src: symgen_mode_info); a binding reads it
with `symgen.cbind.planner.mode_table(lib)`. `DESCRIBED_MODES` below is the same table
written out for when no C library is at hand (the Python reference planner, scenario
validation); tests/planner checks that it equals the C table row for row.

A mode's task matrix A (m x n) and right-hand side b stack, in this order:
  base rows (when the base is held or steered):  H qdot = 0  or  H qdot = -H_s w_0d
  then for each end effector e = 0, 1, ... (row-block order of robot.end_effectors):
    its position rows (J_g rows 6e..6e+2):       v_d,e + K e_p,e
    its orientation rows (J_g rows 6e+3..6e+5):  w_d,e + K e_o,e
`ee_tasks` holds two bits per end effector: TASK_EE_POSITION << 2e, TASK_EE_ORIENTATION << 2e
(the single-end-effector bits are those of e = 0).
"""
from __future__ import annotations

from dataclasses import dataclass

# bits of Mode.ee_tasks (SYMGEN_TASK_* of symgen.h), end effector 0; end effector e's are
# shifted by 2 e (SYMGEN_TASK_EE(e, bits))
TASK_EE_POSITION = 1
TASK_EE_ORIENTATION = 2
MAX_EE_BITS = 8          # end effectors a row can name (two bits each, SYMGEN_TASK_EE)


def task_ee(e: int, bits: int) -> int:
    """SYMGEN_TASK_EE(e, bits): end effector e's task bits."""
    return bits << (2 * e)
# Mode.base (SYMGEN_BASE_* of symgen.h)
BASE_FREE = 0
BASE_HELD = 1
BASE_STEERED = 2
BASE_NAMES = {BASE_FREE: "floats", BASE_HELD: "attitude undisturbed", BASE_STEERED: "attitude steered"}


@dataclass(frozen=True)
class Mode:
    id: int          # the config / scenario `mode` value
    name: str
    ee_tasks: int    # TASK_* bits
    base: int        # BASE_*
    m: int           # task dimension

    def __post_init__(self):
        if self.ee_tasks < 0 or self.ee_tasks >> (2 * MAX_EE_BITS) or self.base not in BASE_NAMES:
            raise ValueError(f"mode {self.id} ({self.name}): ee_tasks {self.ee_tasks} / base {self.base} "
                             "outside the known bits and base kinds")
        rows = 3 * bin(self.ee_tasks).count("1") + (3 if self.base != BASE_FREE else 0)
        if rows != self.m:
            raise ValueError(f"mode {self.id} ({self.name}): m = {self.m}, but its rows give {rows}")

    def ee_bits(self, e: int) -> int:
        """End effector e's task bits (TASK_EE_POSITION, TASK_EE_ORIENTATION)."""
        return (self.ee_tasks >> (2 * e)) & (TASK_EE_POSITION | TASK_EE_ORIENTATION)

    def tracks_position_of(self, e: int) -> bool:
        return bool(self.ee_bits(e) & TASK_EE_POSITION)

    def tracks_orientation_of(self, e: int) -> bool:
        return bool(self.ee_bits(e) & TASK_EE_ORIENTATION)

    @property
    def ee_count(self) -> int:
        """How many end effectors the row needs (1 + the highest one with a task; 1 if none)."""
        return max([e + 1 for e in range(MAX_EE_BITS) if self.ee_bits(e)] or [1])

    @property
    def tracks_position(self) -> bool:
        """End effector 0 (the only one of a serial arm) tracks its position."""
        return self.tracks_position_of(0)

    @property
    def tracks_orientation(self) -> bool:
        return self.tracks_orientation_of(0)

    @property
    def steers_base(self) -> bool:
        return self.base == BASE_STEERED

    @property
    def blocks(self) -> tuple[tuple[str, int], ...]:
        """The row blocks of A and b in order: ("base", -1), then ("position", e),
        ("orientation", e) per end effector e with that task."""
        out = [("base", -1)] if self.base != BASE_FREE else []
        for e in range(self.ee_count):
            out += [("position", e)] if self.tracks_position_of(e) else []
            out += [("orientation", e)] if self.tracks_orientation_of(e) else []
        return tuple(out)

    @property
    def description(self) -> str:
        names = {TASK_EE_POSITION: "position", TASK_EE_ORIENTATION: "orientation",
                 TASK_EE_POSITION | TASK_EE_ORIENTATION: "pose (position and orientation)"}
        if self.ee_count == 1:
            what = names.get(self.ee_bits(0), "no EE task")
        else:
            what = "; ".join(f"end effector {e + 1} {names[self.ee_bits(e)]}" for e in range(self.ee_count)
                             if self.ee_bits(e))
            if self.base == BASE_HELD and any(not self.ee_bits(e) for e in range(2)):
                what += " (the other arm balances)"
        return f"{what}, base {BASE_NAMES[self.base]}"


DESCRIBED_MODES: tuple[Mode, ...] = (
    Mode(1, "pose", TASK_EE_POSITION | TASK_EE_ORIENTATION, BASE_FREE, 6),
    Mode(2, "position", TASK_EE_POSITION, BASE_HELD, 6),
    Mode(3, "orientation", TASK_EE_ORIENTATION, BASE_HELD, 6),
    Mode(4, "position_base", TASK_EE_POSITION, BASE_STEERED, 6),
    Mode(5, "orientation_base", TASK_EE_ORIENTATION, BASE_STEERED, 6),
    # two end effectors (robots with k >= 2; builds with SYMGEN_MAX_M >= m)
    Mode(7, "pose_balance", task_ee(0, 3), BASE_HELD, 9),
    Mode(8, "dual_pose", task_ee(0, 3) | task_ee(1, 3), BASE_FREE, 12),
    Mode(9, "dual_pose_held", task_ee(0, 3) | task_ee(1, 3), BASE_HELD, 15),
)
PAPER_MODES = {m.id: m for m in DESCRIBED_MODES}


def mode_of(mode_id: int, table=None) -> Mode:
    """The row of `table` (iterable of Mode; default the described paper modes) with this id."""
    rows = {m.id: m for m in (DESCRIBED_MODES if table is None else table)}
    if mode_id not in rows:
        raise ValueError(f"unknown mode {mode_id!r} (known: {', '.join(str(k) for k in sorted(rows))})")
    return rows[mode_id]
