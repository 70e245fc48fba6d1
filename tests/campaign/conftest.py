"""Shared pieces of the campaign tests: a short base scenario (tests/campaign/data), config
files written next to it in tmp_path, and table comparison without the timing column."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

pytest.importorskip("dask.distributed")
pytest.importorskip("pyarrow")

DATA = Path(__file__).resolve().parent / "data"

BASE = """
name = "{name}"
scenario = "short-4.3.toml"
runs = {runs}
seed = {seed}
"""

# start errors and a payload the planner's model carries, in two quantised levels (0 and
# 0.02 kg: two compiled models)
DISPERSED = """
[payload]
mass = 0.0
mass_quantum = 0.02

[dispersion.initial]
theta_deg = { dist = "uniform", low = -2.0, high = 2.0 }
base_euler_zyx_deg = { dist = "truncnormal", mean = 0.0, std = 0.5, low = -1.0, high = 1.0 }

[dispersion.target]
position_m = { shape = "ball", radius = 0.01 }

[dispersion.payload]
mass_kg = { dist = "uniform", low = 0.0, high = 0.03 }
"""


def write_config(folder: Path, body: str = DISPERSED, *, name: str = "t", runs: int = 40, seed: int = 7) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(DATA / "short-4.3.toml", folder / "short-4.3.toml")
    path = folder / f"{name}.toml"
    path.write_text(BASE.format(name=name, runs=runs, seed=seed) + body)
    return path


def rows(path: Path) -> dict:
    """runs.parquet as {column: list}, without the timing column (not a result)."""
    from symgen.campaign.store import read_part

    t = read_part(Path(path))   # (a path of any name: pyarrow's own opening needs UTF-8)
    return {c: t.column(c).to_pylist() for c in t.column_names if c != "run_time_s"}


@pytest.fixture
def config_dir(tmp_path):
    return tmp_path / "cfg"
