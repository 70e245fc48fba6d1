"""The planner's modes as data (docs/planner.md "Modes"): which task rows a mode stacks and
what the base does.

The C runtime holds the one table (runtime_c/src: symgen_mode_info); a binding reads it
with `symgen.cbind.planner.mode_table(lib)`. `DESCRIBED_MODES` below is the same table
written out for when no C library is at hand (the Python reference planner, scenario
validation); tests/planner checks that it equals the C table row for row.

A mode's task matrix A (m x n) and right-hand side b stack, in this order:
  base rows (when the base is held or steered):  H qdot = 0  or  H qdot = -H_s w_0d
  end-effector position rows (J_g rows 0-2):     v_d + K e_p
  end-effector orientation rows (J_g rows 3-5):  w_d + K e_o
"""
from __future__ import annotations

from dataclasses import dataclass

# bits of Mode.ee_tasks (SYMGEN_TASK_* of symgen.h)
TASK_EE_POSITION = 1
TASK_EE_ORIENTATION = 2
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
        if self.ee_tasks & ~(TASK_EE_POSITION | TASK_EE_ORIENTATION) or self.base not in BASE_NAMES:
            raise ValueError(f"mode {self.id} ({self.name}): ee_tasks {self.ee_tasks} / base {self.base} "
                             "outside the known bits and base kinds")
        rows = 3 * (self.tracks_position + self.tracks_orientation) + (3 if self.base != BASE_FREE else 0)
        if rows != self.m:
            raise ValueError(f"mode {self.id} ({self.name}): m = {self.m}, but its rows give {rows}")

    @property
    def tracks_position(self) -> bool:
        return bool(self.ee_tasks & TASK_EE_POSITION)

    @property
    def tracks_orientation(self) -> bool:
        return bool(self.ee_tasks & TASK_EE_ORIENTATION)

    @property
    def steers_base(self) -> bool:
        return self.base == BASE_STEERED

    @property
    def blocks(self) -> tuple[str, ...]:
        """The row blocks of A and b in order: "base", "position", "orientation"."""
        return ((("base",) if self.base != BASE_FREE else ())
                + (("position",) if self.tracks_position else ())
                + (("orientation",) if self.tracks_orientation else ()))

    @property
    def description(self) -> str:
        what = {TASK_EE_POSITION: "position", TASK_EE_ORIENTATION: "orientation",
                TASK_EE_POSITION | TASK_EE_ORIENTATION: "pose (position and orientation)"}.get(self.ee_tasks, "no EE task")
        return f"{what}, base {BASE_NAMES[self.base]}"


DESCRIBED_MODES: tuple[Mode, ...] = (
    Mode(1, "pose", TASK_EE_POSITION | TASK_EE_ORIENTATION, BASE_FREE, 6),
    Mode(2, "position", TASK_EE_POSITION, BASE_HELD, 6),
    Mode(3, "orientation", TASK_EE_ORIENTATION, BASE_HELD, 6),
    Mode(4, "position_base", TASK_EE_POSITION, BASE_STEERED, 6),
    Mode(5, "orientation_base", TASK_EE_ORIENTATION, BASE_STEERED, 6),
)
PAPER_MODES = {m.id: m for m in DESCRIBED_MODES}


def mode_of(mode_id: int, table=None) -> Mode:
    """The row of `table` (iterable of Mode; default the described paper modes) with this id."""
    rows = {m.id: m for m in (DESCRIBED_MODES if table is None else table)}
    if mode_id not in rows:
        raise ValueError(f"unknown mode {mode_id!r} (known: {', '.join(str(k) for k in sorted(rows))})")
    return rows[mode_id]
