"""Text passes over CasADi's emitted C, each small and checked.

CasADi writes the expressions; these passes only make its output fit the runtime's build
rules: (1) single precision: with casadi_real = float CasADi still writes double literals
and double math calls (sin, sqrt, ...), so every literal gets an `f` suffix and every libm
call its float variant; (2) parameters CasADi never reads are marked `(void)` so the code
builds with -Wall -Wextra -Werror.
"""
from __future__ import annotations

import re

# Floating literals: digits with a point and/or an exponent, not part of an identifier.
_FLOAT_LITERAL = re.compile(
    r"(?<![\w.])((?:\d+\.\d*|\.\d+)(?:[eE][-+]?\d+)?|\d+[eE][-+]?\d+)(?![\w.])"
)
LIBM = ("sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh",
        "asinh", "acosh", "atanh", "exp", "log", "log10", "sqrt", "pow", "fabs", "floor",
        "ceil", "fmod", "fmin", "fmax", "copysign", "erf", "round", "trunc", "hypot", "cbrt")
_LIBM_CALL = re.compile(r"(?<![\w.])(" + "|".join(LIBM) + r")\s*\(")
_DOUBLE_LITERAL_LEFT = re.compile(
    r"(?<![\w.])((?:\d+\.\d*|\.\d+)(?:[eE][-+]?\d+)?|\d+[eE][-+]?\d+)(?![\w.fF])"
)
_F_SIGNATURE = re.compile(
    r"(static int casadi_f\d+\(const casadi_real\*\* arg, casadi_real\*\* res, "
    r"casadi_int\* iw, casadi_real\* w, int mem\) \{\n)"
)
_RELEASE = re.compile(r"(void \w+_release\(int mem\) \{\n)")


class PostprocessError(RuntimeError):
    pass


def _strip_comments(code: str) -> str:
    code = re.sub(r"/\*.*?\*/", lambda m: " " * len(m.group(0)), code, flags=re.S)
    return re.sub(r"//[^\n]*", "", code)


def to_single_precision(code: str) -> str:
    """Rewrite double literals and libm calls as float ones (outside comments and strings)."""
    out, pos = [], 0
    # Work only on code outside comments and string literals.
    for m in re.finditer(r"/\*.*?\*/|//[^\n]*|\"(?:\\.|[^\"\\])*\"", code, flags=re.S):
        out.append(_to_float_fragment(code[pos:m.start()]))
        out.append(m.group(0))
        pos = m.end()
    out.append(_to_float_fragment(code[pos:]))
    return "".join(out)


def _to_float_fragment(code: str) -> str:
    code = _FLOAT_LITERAL.sub(lambda m: m.group(1) + "f", code)
    return _LIBM_CALL.sub(lambda m: m.group(1) + "f(", code)


def double_precision_leftovers(code: str) -> list[str]:
    """What in `code` would compute in double: unsuffixed floating literals, double libm
    calls, the word `double`. Empty for a correct float build."""
    body = re.sub(r"\"(?:\\.|[^\"\\])*\"", "\"\"", _strip_comments(code))
    found = [f"literal {m.group(1)}" for m in _DOUBLE_LITERAL_LEFT.finditer(body)]
    found += [f"call {m.group(1)}(" for m in _LIBM_CALL.finditer(body)]
    found += ["type double" for _ in re.finditer(r"\bdouble\b", body)]
    return found


def mark_unused_parameters(code: str) -> str:
    code, n = _F_SIGNATURE.subn(lambda m: m.group(1) + "  (void)iw; (void)w; (void)mem;\n", code)
    if n == 0:
        raise PostprocessError("no CasADi function body found: did the CasADi output format change?")
    return _RELEASE.sub(lambda m: m.group(1) + "  (void)mem;\n", code)


def declared_helpers(code: str, header: str) -> str:
    """CasADi's expression file made warning-free under -Wmissing-prototypes (which flight
    builds use): it includes its own header (the prototypes of the exported functions), and
    CasADi's one-line helpers it defines without `static` (casadi_sq, ...) become static (they
    are its internals, under its CASADI_PREFIX names). Operations unchanged."""
    lines = code.split("\n")
    at = next(i for i, line in enumerate(lines) if line.startswith("#ifdef __cplusplus"))
    lines.insert(at, f'#include "{header}"\n')
    out = "\n".join(lines)
    return re.sub(r"^casadi_real (casadi_[a-z0-9_]+)\(", r"static casadi_real \1(", out, flags=re.M)
