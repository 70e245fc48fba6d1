"""docs/nlp.md lists every [nlp] key the loader accepts (symgen.nlp.config.NLP_KEYS), no
other, with the problems that may use it (ONLY_FOR) and the defaults of NLPOptions."""
from __future__ import annotations

import math
import re
from pathlib import Path

from symgen.nlp import config

DOC = Path(__file__).resolve().parents[2] / "docs" / "nlp.md"
# keys whose NLPOptions field has another name or unit
FIELD = {"orientation_tolerance_deg": ("orientation_tolerance", math.degrees), "accel_limit_deg_s2": None,
         "base_target_euler_zyx_deg": None, "problem": None}


def _rows() -> dict[str, list[str]]:
    text = DOC.read_text()
    section = text.split("## The `[nlp]` keys", 1)[1].split("\n## ", 1)[0]
    rows = {}
    for line in section.splitlines():
        m = re.match(r"\| `(\w+)` \|(.*)\|\s*$", line)
        if m:
            assert m.group(1) not in rows, f"{m.group(1)} listed twice"
            rows[m.group(1)] = [c.strip() for c in re.split(r"(?<!\\)\|", m.group(2))]   # not at "\|"
    return rows


def test_documented_keys_are_the_accepted_keys():
    documented = set(_rows())
    assert documented == config.NLP_KEYS, (f"undocumented: {sorted(config.NLP_KEYS - documented)}, "
                                           f"not accepted: {sorted(documented - config.NLP_KEYS)}")


def test_used_by_column_matches_the_loader():
    for key, (_, used_by, _) in _rows().items():
        users = config.ONLY_FOR.get(key, config.PROBLEMS)
        if key == "problem" or key not in config.ONLY_FOR:
            assert used_by == "all", (key, used_by)
        else:
            assert used_by == ", ".join(users), (key, used_by, users)


def test_defaults_match_nlp_options():
    defaults = {f: v.default for f, v in config.NLPOptions.__dataclass_fields__.items()}
    for key, (default, _, _) in _rows().items():
        if key in FIELD and FIELD[key] is None:
            continue
        field, convert = FIELD.get(key, (key, None))
        want = defaults[field] if convert is None else convert(defaults[field])
        got = default.strip("`")
        if isinstance(want, str):
            assert got == want, (key, got, want)
        else:
            assert math.isclose(float(got), float(want), rel_tol=1e-12), (key, got, want)
