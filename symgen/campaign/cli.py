"""`symgen campaign`: run (or resume) a Monte Carlo campaign on Dask (docs/campaigns.md)."""
from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

from ..errors import InputFileError, report, shown


DEFAULT_WORKERS = 2


def add_arguments(p):
    p.add_argument("--config", required=True, metavar="NAME_OR_FILE",
                   help="a shipped campaign (symgen/campaigns/NAME.toml) or a campaign TOML file")
    p.add_argument("--out", required=True, type=Path,
                   help="output folder: new, empty, or one this campaign wrote (then it resumes)")
    p.add_argument("--runs", type=int, default=None, help="number of runs (default: the config's `runs`)")
    p.add_argument("--seed", type=int, default=None, help="campaign seed (default: the config's `seed`)")
    g = p.add_mutually_exclusive_group()
    # default None (2 below): argparse takes a given value equal to the default as not given,
    # so "--workers 2 --scheduler ADDR" passed the mutual exclusion
    g.add_argument("--workers", type=int, default=None,
                   help="worker processes of the LocalCluster started here (default 2; 0: run serially, no Dask)")
    g.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                   help="run on an existing Dask cluster (its workers need symgen importable)")
    g.add_argument("--scheduler-file", default=None, metavar="FILE",
                   help="the same, the address read from the file `dask scheduler --scheduler-file FILE` "
                        "writes (waited for, as the workers do)")
    p.add_argument("--batch-size", type=int, default=None,
                   help="runs per Dask task (default: the config's batch_size, else automatic)")
    p.add_argument("--no-figures", action="store_true", help="write runs.parquet and summary.json only")
    p.add_argument("--run-files", type=_indices, default=None, metavar="INDEX[,INDEX...]",
                   help="run nothing: write these runs' scenario files (any runs of --out, as runs.parquet's "
                        "index column numbers them) into OUT/run-files/run-NNNNNNN and print their rerun commands")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def _indices(text: str) -> list[int]:
    """--run-files' value: run indices, comma-separated."""
    try:
        got = [int(w) for w in text.split(",")]
    except ValueError:
        got = []
    if not got or min(got) < 0:
        raise argparse.ArgumentTypeError(f"{text!r}: give run indices >= 0, comma-separated (e.g. 17,4096)")
    return got


def _fail(msg: str) -> int:
    print(f"symgen campaign: {msg}", file=sys.stderr)
    return 2


def _resume_note(out, before: str, after: str) -> str:
    """Where the finished batches go, once the campaign made its folder (nothing is said of
    a folder that a stop before it, e.g. while connecting, never made)."""
    parts = Path(out) / "parts"
    try:
        if parts.is_dir():
            return f"{before}finished batches are in {parts}: run the same command again to resume{after}"
    except OSError:
        pass
    return ""


def run(args) -> int:
    from .config import MAX_RUNS, load_config, warnings

    try:
        import dask.distributed  # noqa: F401
        import pyarrow  # noqa: F401
    except ModuleNotFoundError as e:
        return _fail(f"needs {e.name} (the campaign extra: pip install 'symgen[campaign]')")
    from ..cbind.build import BuildError
    from ..planning.generated import GeneratedError
    from .engine import SchedulerError, address_from_file, run_campaign, write_chosen_runs
    from .runner import InputsChanged
    from ..fileio import NotRegularFile
    from .store import OutputError

    try:
        cfg = load_config(args.config)
    except FileNotFoundError as e:
        return _fail(str(e))
    except InputFileError as e:
        return report(e, "symgen campaign", 2)
    for field, why in warnings(cfg):
        print(f"symgen campaign: warning: {cfg.source}: {field}: {why}", file=sys.stderr)
    if args.runs is not None:
        if not 1 <= args.runs <= MAX_RUNS:
            return _fail(f"--runs must be 1..{MAX_RUNS}, got {args.runs}")
        cfg = dataclasses.replace(cfg, runs=args.runs)
    if args.seed is not None:
        if not 0 <= args.seed < 2**63:
            return _fail(f"--seed must be 0..2^63-1, got {args.seed}")
        cfg = dataclasses.replace(cfg, seed=args.seed)
    if args.workers is None:
        args.workers = DEFAULT_WORKERS
    if args.workers < 0:
        return _fail(f"--workers must be >= 0, got {args.workers}")
    if args.batch_size is not None and args.batch_size < 1:
        return _fail(f"--batch-size must be >= 1, got {args.batch_size}")
    if args.run_files is not None:
        try:
            written = write_chosen_runs(cfg, args.out, args.run_files)
        except (OutputError, NotRegularFile) as e:
            return _fail(str(e))
        for w in written:
            print(f"run {w['index']}: {w['rerun']}")
        return 0
    try:
        if args.scheduler_file is not None:
            args.scheduler = address_from_file(args.scheduler_file)
        s = run_campaign(cfg, args.out, workers=args.workers, scheduler=args.scheduler,
                         batch_size=args.batch_size, progress=not args.no_progress,
                         figures=not args.no_figures)
    except SchedulerError as e:
        return _fail(f"{e} (the address of --scheduler-file {shown(args.scheduler_file)}: a scheduler that "
                     "exited leaves its file behind)" if args.scheduler_file is not None and args.scheduler
                     else str(e))
    except (OutputError, NotRegularFile) as e:
        return _fail(str(e))
    except (InputsChanged, BuildError, GeneratedError) as e:   # the serial run: the machine, not a run
        return _fail(" ".join(f"{e} (finished batches are in {args.out}/parts: run the same command again "
                              "to resume)".split()))
    except KeyboardInterrupt as e:   # Ctrl-C, or SIGTERM (symgen.interrupts.Terminated): as every command says them
        from ..interrupts import stop_words

        how, code = stop_words(e)
        print(f"symgen campaign: {how}{_resume_note(args.out, '; ', '')}", file=sys.stderr)
        return code
    e = s["engine"]
    counts = ", ".join(f"{k} {v}" for k, v in s["status_counts"].items())
    print(f"{s['campaign']}: {s['runs_completed']} of {s['runs_requested']} runs{f' ({counts})' if counts else ''}; "
          f"this session ran {e['runs_run']} runs in {e['wall_s']:.1f} s "
          + ("in this process (--workers 0)" if args.workers == 0 and not args.scheduler
             else f"on {e['workers']} worker{'' if e['workers'] == 1 else 's'}") + ": "
          f"{e['runs_per_s'] or 0:.1f} runs/s, scheduler overhead "
          + (f"{e['scheduler_overhead_pct']}%" if e['scheduler_overhead_pct'] is not None else "n/a"))
    print(f"wrote {shown(f'{args.out}/runs.parquet')}, {shown(f'{args.out}/summary.json')}"
          + (f", {len(s['figures'])} figures" if s["figures"] else "")
          + (f", {len(s['worst_runs'])} worst runs in {shown(f'{args.out}/worst')}" if s["worst_runs"] else ""))
    if e["tasks_failed"]:
        print(f"symgen campaign: {len(e['tasks_failed'])} task(s) failed for good (first: {e['tasks_failed'][0]}); "
              "their runs are missing: run the same command again to resume", file=sys.stderr)
        return 1
    return 0
