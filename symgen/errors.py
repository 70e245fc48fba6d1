"""The error every symgen input file raises when it is invalid: all problems found, each
as `FILE: FIELD: REASON`."""
from __future__ import annotations


class InputFileError(ValueError):
    """An input file is invalid. `problems` lists (field, reason) pairs."""

    kind = "input file"

    def __init__(self, source: str, problems: list[tuple[str, str]]):
        self.source = source
        self.problems = problems
        lines = [f"{source}: {fld}: {why}" for fld, why in problems]
        super().__init__(f"invalid {self.kind}\n  " + "\n  ".join(lines))
