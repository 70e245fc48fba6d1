"""Distributions a campaign draws from (docs/campaigns.md "Distributions").

A distribution is an inline table of the config, e.g.
`{ dist = "uniform", low = -2.0, high = 2.0 }`. Parameters are a number (every entry of the
dispersed quantity) or a list with one number per entry. `parse` checks a table and returns a
Distribution; `Distribution.sample(rng)` draws `size` values from a numpy Generator.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

DISTS = {
    "uniform": ({"low", "high"}, set()),
    "normal": ({"mean", "std"}, set()),
    "truncnormal": ({"mean", "std", "low", "high"}, set()),
    "choice": ({"values"}, {"weights"}),
}
SHAPES = {"box": {"half_width"}, "ball": {"radius"}}
# a truncated normal is drawn by rejection; the config is refused when the accepted fraction
# would be below this (the draw loop is bounded: MAX_REJECTION_ROUNDS rounds of `size` draws)
MIN_TRUNC_MASS = 1e-3
MAX_REJECTION_ROUNDS = 100_000


def _phi(x: float) -> float:
    return 0.5 * (1.0 + math.erf(x / math.sqrt(2.0)))


@dataclass(frozen=True)
class Distribution:
    kind: str                      # uniform, normal, truncnormal, choice, box, ball
    size: int                      # entries drawn per run
    params: dict                   # name -> np.ndarray (size,) or the choice values/weights

    @property
    def support(self) -> tuple[float, float]:
        """(lowest, highest) value a draw can take (inf for a normal)."""
        p = self.params
        if self.kind in ("uniform", "truncnormal"):
            return float(np.min(p["low"])), float(np.max(p["high"]))
        if self.kind == "choice":
            return float(np.min(p["values"])), float(np.max(p["values"]))
        if self.kind == "box":
            return float(-np.max(p["half_width"])), float(np.max(p["half_width"]))
        if self.kind == "ball":
            return -float(p["radius"]), float(p["radius"])
        return -math.inf, math.inf

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        p, n = self.params, self.size
        if self.kind == "uniform":
            return rng.uniform(p["low"], p["high"], n)
        if self.kind == "normal":
            return rng.normal(p["mean"], p["std"], n)
        if self.kind == "truncnormal":
            out = np.empty(n)
            todo = np.ones(n, dtype=bool)
            for _ in range(MAX_REJECTION_ROUNDS):
                x = rng.normal(p["mean"], p["std"], n)
                ok = todo & (x >= p["low"]) & (x <= p["high"])
                out[ok] = x[ok]
                todo &= ~ok
                if not todo.any():
                    return out
            raise RuntimeError("truncated normal: rejection sampling did not finish")
        if self.kind == "choice":
            return np.array([p["values"][rng.choice(len(p["values"]), p=p["weights"])]], dtype=float)
        if self.kind == "box":
            return rng.uniform(-p["half_width"], p["half_width"], n)
        if self.kind == "ball":   # uniform in the ball of radius r in R^n
            d = rng.normal(size=n)
            d /= np.linalg.norm(d) or 1.0
            return d * float(p["radius"]) * rng.uniform() ** (1.0 / n)
        raise AssertionError(self.kind)


def _numbers(c, v, fld: str, size: int, entries: str = ""):
    """A number or a list of `size` numbers -> array (size,), or None after c.fail.
    `entries`: what the entries are, for the message (" (one per body: ...)")."""
    if isinstance(v, list):
        if len(v) != size:
            return c.fail(fld, f"must be a number or a list of {size} numbers{entries}, got {len(v)} entries")
        vals = [c.number(x, f"{fld}[{i}]") for i, x in enumerate(v)]
        return None if any(x is None for x in vals) else np.array(vals, dtype=float)
    x = c.number(v, fld)
    return None if x is None else np.full(size, x)


def parse(c, v, fld: str, size: int, *, shapes: bool = False, choice: bool = True,
          entries: str = "") -> Distribution | None:
    """Check the inline table `v` at field `fld` (problems go to checker c) for a quantity of
    `size` entries. shapes: the table is a region {shape = "box"|"ball"} instead of a dist."""
    if not isinstance(v, dict):
        what = "{ shape = \"box\", half_width = ... } or { shape = \"ball\", radius = ... }" if shapes \
            else "{ dist = \"uniform\", low = ..., high = ... } (or normal, truncnormal, choice)"
        return c.fail(fld, f"must be an inline table like {what}, got {v!r}")
    if shapes:
        kind = v.get("shape")
        if not isinstance(kind, str) or kind not in SHAPES:
            return c.fail(f"{fld}.shape", f"must be one of {', '.join(map(repr, SHAPES))}, got {kind!r}")
        need, allowed = SHAPES[kind], SHAPES[kind] | {"shape"}
    else:
        kind = v.get("dist")
        kinds = [k for k in DISTS if choice or k != "choice"]
        if not isinstance(kind, str) or kind not in kinds:
            return c.fail(f"{fld}.dist", f"must be one of {', '.join(map(repr, kinds))}, got {kind!r}")
        need, opt = DISTS[kind]
        allowed = need | opt | {"dist"}
    bad = False
    for k in sorted(set(v) - allowed):
        c.fail(f"{fld}.{k}", f"unknown parameter for {kind!r} (allowed: {', '.join(sorted(allowed))})")
        bad = True
    for k in sorted(need - set(v)):
        c.fail(f"{fld}.{k}", f"{kind!r} needs {k}")
        bad = True
    if bad:
        return None
    if kind == "choice":
        vals = v["values"]
        if not isinstance(vals, list) or not vals:
            return c.fail(f"{fld}.values", f"must be a non-empty list of numbers, got {vals!r}")
        nums = [c.number(x, f"{fld}.values[{i}]") for i, x in enumerate(vals)]
        if any(x is None for x in nums):
            return None
        w = np.full(len(nums), 1.0 / len(nums))
        if "weights" in v:
            w = _numbers(c, v["weights"], f"{fld}.weights", len(nums))
            if w is None:
                return None
            if (w < 0).any() or w.sum() <= 0:
                return c.fail(f"{fld}.weights", "must be >= 0 with a positive sum")
            w = w / w.sum()
        if size != 1:
            return c.fail(fld, f"'choice' draws one value; this quantity has {size} entries")
        return Distribution(kind, 1, {"values": np.array(nums, dtype=float), "weights": w})
    if kind == "ball":
        r = c.number(v["radius"], f"{fld}.radius")
        if r is None:
            return None
        if r <= 0:
            return c.fail(f"{fld}.radius", f"must be > 0, got {r!r}")
        return Distribution(kind, size, {"radius": r})
    p = {k: _numbers(c, v[k], f"{fld}.{k}", size, entries) for k in sorted(need)}
    if any(x is None for x in p.values()):
        return None
    if kind == "box" and (p["half_width"] < 0).any():
        return c.fail(f"{fld}.half_width", "must be >= 0")
    if "std" in p and (p["std"] <= 0).any():
        return c.fail(f"{fld}.std", f"must be > 0, got {v['std']!r}")
    if "low" in p and (p["low"] >= p["high"]).any():
        return c.fail(f"{fld}.low", f"must be below high ({v['low']!r} vs {v['high']!r})")
    if kind == "truncnormal":
        for i in range(size):
            mass = _phi((p["high"][i] - p["mean"][i]) / p["std"][i]) - _phi((p["low"][i] - p["mean"][i]) / p["std"][i])
            if mass < MIN_TRUNC_MASS:
                return c.fail(fld, f"entry {i}: [low, high] holds only {mass:.2g} of the normal's mass "
                                   f"(at least {MIN_TRUNC_MASS:g} needed); move mean or widen the bounds")
    return Distribution(kind, size, p)
