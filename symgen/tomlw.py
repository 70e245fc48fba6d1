"""A small TOML writer for the files symgen writes out (a campaign's worst runs' scenario and robot
files): strings, booleans, numbers, lists of those, inline tables of those, tables and arrays
of tables. Floats are written with repr (round-trip exact)."""
from __future__ import annotations

import json
import math


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)            # a JSON string is a valid TOML basic string
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_value(x)}" for k, x in v.items()) + " }"
    if hasattr(v, "item"):              # numpy scalar
        return _value(v.item())
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def dumps(data: dict, header: str = "") -> str:
    """TOML text of `data`: scalars first, then [tables] (dict values), then [[arrays]] (lists
    of dicts). Dict values inside tables are written inline."""
    lines = [f"# {h}" if h else "#" for h in header.splitlines()] if header else []
    tables, arrays = [], []
    for k, v in data.items():
        if isinstance(v, dict):
            tables.append((k, v))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            arrays.append((k, v))
        else:
            lines.append(f"{k} = {_value(v)}")
    for k, t in tables:
        lines += ["", f"[{k}]"] + [f"{kk} = {_value(vv)}" for kk, vv in t.items()]
    for k, rows in arrays:
        for row in rows:
            lines += ["", f"[[{k}]]"] + [f"{kk} = {_value(vv)}" for kk, vv in row.items()]
    return "\n".join(lines) + "\n"
