"""What a worker runs is the campaign's: a worker that outlives one campaign re-reads an
edited base scenario for the next (its parsed config was cached by the config text alone, so
a rerun planned the old scenario while the folder recorded the new one), a worker reading
files other than the campaign's fails its task instead of writing rows of another setup, a
worker whose machine cannot build the planner fails its task (its runs were recorded as
EXCEPTION rows and never run again on resume), and a uniform range wider than a double
holds is refused before anything runs."""
from __future__ import annotations

import pytest

from conftest import write_config
from symgen.campaign import engine, runner
from symgen.campaign.config import load_config
from symgen.cli import main


def _short(config_dir):
    return write_config(config_dir, "", runs=2, seed=3)


def test_a_worker_reads_the_campaigns_files_or_fails(config_dir):
    path = _short(config_dir)
    spec = engine.spec_of(load_config(path))
    first = runner.run_batch(spec, [0])["rows"][0]
    scen = config_dir / "short-4.3.toml"
    text = scen.read_text()
    assert "\nt_f = 2.0\n" in text
    scen.write_text(text.replace("\nt_f = 2.0\n", "\nt_f = 1.5\n"))
    edited = load_config(path)
    assert engine.spec_of(edited)[5] != spec[5]
    runner.run_batch(spec, [1])      # a worker that read the files before the edit keeps the campaign's
    runner._config.cache_clear()     # a worker that joins after the edit
    with pytest.raises(runner.InputsChanged, match="not the one the campaign started with"):
        runner.run_batch(spec, [1])
    again = runner.run_batch(engine.spec_of(edited), [0])["rows"][0]   # the next campaign: the edit counts
    assert again["t_end_s"] != first["t_end_s"] or again["steps"] != first["steps"]


def test_a_machine_that_cannot_build_fails_the_task_not_the_run(config_dir, tmp_path, capsys, monkeypatch):
    from symgen.cbind.build import BuildError

    path = _short(config_dir)

    def broken(*a, **k):
        raise BuildError("/nowhere/cache: cannot write the library cache (Not a directory)")

    monkeypatch.setattr(runner, "planner_library", broken)
    with pytest.raises(BuildError):
        runner.run_one(load_config(path), 0)
    out = tmp_path / "out"
    rc = main(["campaign", "--config", str(path), "--out", str(out), "--workers", "0", "--no-progress",
               "--no-figures"])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "cannot write the library cache" in err and "resume" in err, err
    assert not list((out / "parts").glob("*.parquet"))   # no EXCEPTION rows a resume would take as done
    monkeypatch.undo()
    assert main(["campaign", "--config", str(path), "--out", str(out), "--workers", "0", "--no-progress",
                 "--no-figures"]) == 0


def test_a_uniform_range_wider_than_a_double_is_refused(config_dir, tmp_path, capsys):
    path = write_config(config_dir, '\n[dispersion.initial]\ntheta_deg = { dist = "uniform", low = -1e308, high = 1e308 }\n',
                        runs=2)
    rc = main(["campaign", "--config", str(path), "--out", str(tmp_path / "o"), "--workers", "0"])
    err = capsys.readouterr().err
    # each bound beyond +-1e100 (errors.MAX_MAGNITUDE), so high - low is a double
    assert rc == 2 and err.count("\n") == 2 and "dispersion.initial.theta_deg.high: must be within +-1e+100" in err \
        and "dispersion.initial.theta_deg.low: must be within" in err, err
    assert not (tmp_path / "o").exists()


def test_a_broken_link_as_the_campaign_folder_is_named_so(config_dir, tmp_path, capsys):
    link = tmp_path / "link"
    link.symlink_to(tmp_path / "not-yet")
    rc = main(["campaign", "--config", str(_short(config_dir)), "--out", str(link), "--workers", "0"])
    err = capsys.readouterr().err
    assert rc == 2 and err == f"symgen campaign: --out {link}: is a broken symbolic link\n", err


def test_a_worker_that_does_not_see_the_files_says_so(config_dir, tmp_path):
    """A worker on a machine without the client's files failed its tasks with "scenario file
    ... does not exist (paths are relative to the campaign file)", which the client's files
    contradict: it names the worker and what every worker must see."""
    import shutil
    import socket

    path = _short(config_dir)
    spec = engine.spec_of(load_config(path))
    moved = tmp_path / "elsewhere"
    shutil.move(str(config_dir), moved)   # the files are not where the client saw them
    runner._config.cache_clear()
    with pytest.raises(runner.InputsChanged, match=f"worker {socket.gethostname()}: cannot read the campaign's "
                                                   "inputs .* every worker must see"):
        runner.run_batch(spec, [0])


def test_a_worker_of_another_symgen_fails_its_task(config_dir):
    """A worker that imports another symgen (an audit: a copy with another version, on
    PYTHONPATH) ran the campaign's tasks with rc 0 and no word: its rows came from other
    code. The task compares the client's code sha256 (symgen.campaign.runner.code_sha256)."""
    import socket

    from symgen import __version__

    spec = engine.spec_of(load_config(_short(config_dir)))
    assert spec[6] == runner.code_sha256() and len(spec[6]) == 64
    assert runner.run_batch(spec, [0])["rows"]
    other = spec[:6] + ("0" * 64,)
    with pytest.raises(runner.InputsChanged, match=f"worker {socket.gethostname()}: imports another symgen than the "
                                                   f"campaign's \\(version {__version__} from .* every worker must import "
                                                   "the same symgen"):
        runner.run_batch(other, [0])
    # inside a worker the line names it (an audit: the host alone, with several workers on it)
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0") as cluster, \
            Client(cluster) as client:
        address = next(iter(client.scheduler_info()["workers"]))
        with pytest.raises(runner.InputsChanged, match=f"worker .*at {address} on {socket.gethostname()}: imports "
                                                       "another symgen"):
            client.submit(runner.run_batch, other, [0], pure=False).result()


def test_the_code_sha256_is_a_wheels_files_by_relative_path(tmp_path):
    """A checkout and a wheel of one commit give one code sha256: the package's Python and
    its package data (the patterns pyproject.toml ships), the C runtime's build inputs by
    path relative to the runtime folder; a stray file in the checkout is not code."""
    import shutil
    import subprocess
    import sys
    import tomllib
    from pathlib import Path

    root = Path(runner.__file__).resolve().parents[2]
    shipped = tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["symgen"]
    assert tuple(shipped) == runner.CODE_DATA
    wheel = tmp_path / "wheel"   # the layout of an installed wheel: the runtime inside the package
    shutil.copytree(root / "symgen", wheel / "symgen", ignore=shutil.ignore_patterns("__pycache__"))
    for pattern in ("include/*.h", "src/*.c", "src/*.h", "sources.mk"):
        for f in (root / "runtime_c").glob(pattern):
            dest = wheel / "symgen" / "_runtime_c" / f.relative_to(root / "runtime_c")
            dest.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(f, dest)
    (wheel / "symgen" / "notes.txt.orig").write_text("a stray file\n")

    def sha(where):
        return subprocess.run([sys.executable, "-c", "from symgen.campaign.runner import code_sha256; "
                               "import symgen.cbind.build as b; print(code_sha256(), b.RUNTIME_DIR)"],
                              cwd=tmp_path, env={**__import__("os").environ, "PYTHONPATH": str(where)},
                              capture_output=True, text=True, check=True).stdout.split()

    in_wheel = sha(wheel)
    assert in_wheel[1] == str(wheel / "symgen" / "_runtime_c"), in_wheel
    assert in_wheel[0] == runner.code_sha256()
    (wheel / "symgen" / "_runtime_c" / "src" / "symgen_dls.c").write_text("/* edited */\n")
    assert sha(wheel)[0] != runner.code_sha256()
