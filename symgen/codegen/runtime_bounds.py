"""What the C runtime allows a generated model, read from the runtime's own header
(runtime_c/include/symgen.h), never copied here:

    #ifndef SYMGEN_MAX_N
    #define SYMGEN_MAX_N 12                       -> the default bound
    #endif
    #if (SYMGEN_MAX_N < 1) || (SYMGEN_MAX_N > 64) -> the largest bound a build may set

A robot with more joints than the default is generated with build files that set
SYMGEN_MAX_N to its n (every file that includes symgen.h must then be compiled with it);
one above the largest bound is refused.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from ..cbind.build import RUNTIME_DIR  # the checkout's runtime_c/, or the copy an installed wheel carries

HEADER = RUNTIME_DIR / "include" / "symgen.h"

_DEFAULT = re.compile(r"#\s*ifndef\s+SYMGEN_MAX_N\s*\n\s*#\s*define\s+SYMGEN_MAX_N\s+(\d+)")
_RANGE = re.compile(r"#\s*if\s*\(\s*SYMGEN_MAX_N\s*<\s*(\d+)\s*\)\s*\|\|\s*\(\s*SYMGEN_MAX_N\s*>\s*(\d+)\s*\)")


@dataclass(frozen=True)
class MaxN:
    default: int   # SYMGEN_MAX_N when a build does not set it
    largest: int   # the largest SYMGEN_MAX_N the runtime accepts
    header: str    # where both were read


class RuntimeHeaderError(RuntimeError):
    pass


def max_n(header: Path = HEADER) -> MaxN:
    """SYMGEN_MAX_N's default and largest value, read from the runtime header."""
    try:
        text = Path(header).read_text(encoding="utf-8")
    except OSError as e:
        raise RuntimeHeaderError(f"cannot read the runtime header {header}: {e.strerror or e}") from None
    d, r = _DEFAULT.search(text), _RANGE.search(text)
    if d is None or r is None:
        raise RuntimeHeaderError(f"{header}: no SYMGEN_MAX_N default and range found "
                                 "(expected '#define SYMGEN_MAX_N <n>' and '#if (SYMGEN_MAX_N < 1) || (SYMGEN_MAX_N > <max>)')")
    return MaxN(int(d.group(1)), int(r.group(2)), str(header))


def bounds_of(macro: str, header: Path = HEADER) -> MaxN:
    """The default and largest value of a build-size macro of symgen.h (SYMGEN_MAX_N,
    SYMGEN_MAX_M, SYMGEN_MAX_EE), read the same way as max_n."""
    try:
        text = Path(header).read_text(encoding="utf-8")
    except OSError as e:
        raise RuntimeHeaderError(f"cannot read the runtime header {header}: {e.strerror or e}") from None
    d = re.search(rf"#\s*ifndef\s+{macro}\s*\n\s*#\s*define\s+{macro}\s+(\d+)", text)
    r = re.search(rf"#\s*if\s*\(\s*{macro}\s*<\s*(\d+)\s*\)\s*\|\|\s*\(\s*{macro}\s*>\s*(\d+)\s*\)", text)
    if d is None or r is None:
        raise RuntimeHeaderError(f"{header}: no {macro} default and range found")
    return MaxN(int(d.group(1)), int(r.group(2)), str(header))


def needed_max_n(n: int, bounds: MaxN) -> int | None:
    """The SYMGEN_MAX_N a build of an n-joint model must set: None when the default serves."""
    return n if n > bounds.default else None
