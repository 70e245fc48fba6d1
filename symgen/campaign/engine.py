"""Running a campaign: batches of runs as Dask tasks (dask.distributed), results written per
batch as they complete, resumable.

`run_campaign(cfg, out, ...)`:
- the runs not yet in DIR/parts are cut into batches of consecutive indices (batch_size, or
  automatic: about 4 batches per worker, at most AUTO_BATCH_MAX runs each);
- workers = 0 (and no scheduler/client): the batches run here, one after the other (the
  serial reference); otherwise each batch is one task on a Dask cluster: a LocalCluster of
  `workers` single-threaded worker processes by default, the cluster of `scheduler`
  (tcp://HOST:PORT) or an existing `client`. A worker that dies takes its task with it and
  the scheduler runs it again elsewhere (Dask's allowed-failures, 3 by default);
- each finished batch is written at once (symgen.campaign.store.write_part, atomic), so an
  interrupted campaign loses at most the batches in flight and resumes without them;
- the engine timing: busy_s (time inside the tasks, summed), wall_s (first submit to last
  result), overhead = 1 - busy_s / (wall_s * workers).
"""
from __future__ import annotations

import contextlib
import logging
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

from .. import interrupts, progress
from . import report, store
from ..errors import read_input_text
from .config import CampaignConfig
from .runner import INT_COLUMNS, code_sha256, columns, inputs_sha256, run_batch

AUTO_BATCH_MAX = 250
BATCHES_PER_WORKER = 4


@dataclass
class EngineStats:
    workers: int
    batch_size: int
    batches: int = 0
    runs: int = 0
    busy_s: float = 0.0
    wall_s: float = 0.0
    startup_s: float = 0.0
    lost: list = field(default_factory=list)      # tasks that failed for good (their runs are not in parts)
    capacity_s: float | None = None   # worker-thread seconds over the run (a cluster's count can change)

    def as_dict(self) -> dict:
        cap = self.capacity_s if self.capacity_s is not None else self.wall_s * self.workers
        return {
            "workers": self.workers, "batch_size": self.batch_size, "batches_run": self.batches,
            "runs_run": self.runs, "cluster_startup_s": round(self.startup_s, 3),
            "wall_s": round(self.wall_s, 3), "busy_s": round(self.busy_s, 3),
            "runs_per_s": round(self.runs / self.wall_s, 3) if self.wall_s > 0 else None,
            "scheduler_overhead_pct": round(100.0 * (1.0 - self.busy_s / cap), 2) if cap > 0 else None,
            "overhead_per_run_ms": round(1e3 * (cap - self.busy_s) / self.runs, 3) if self.runs else None,
            "tasks_failed": self.lost,
        }


def auto_batch_size(pending: int, workers: int) -> int:
    return max(1, min(AUTO_BATCH_MAX, math.ceil(pending / (BATCHES_PER_WORKER * max(1, workers)))))


def batches_of(pending: list[int], size: int) -> list[list[int]]:
    return [pending[i:i + size] for i in range(0, len(pending), size)]


class Progress:
    """A bar on a terminal, nothing otherwise (symgen.progress)."""

    def __init__(self, total: int, done: int, enabled: bool):
        self._bar = progress.bar(total=total, initial=done, unit="run", show=enabled)
        self.bar = self._bar.__enter__()

    def update(self, n: int):
        self.bar.update(n)

    def close(self):
        self._bar.__exit__(None, None, None)


def spec_of(cfg: CampaignConfig) -> tuple:
    """What a worker needs to rebuild the config: (text, source, base_dir, runs, seed,
    inputs_sha256, code_sha256): the worker checks that the files it reads are the campaign's
    and that it imports the same symgen."""
    path = Path(cfg.source)
    # the text as the config was read (a byte-order mark dropped, CRLF as LF): the worker
    # parses the same text
    return (read_input_text(path), cfg.source, str(path.resolve().parent), cfg.runs, cfg.seed, inputs_sha256(cfg),
            code_sha256())


def _serial(spec, batches, on_result):
    for b in batches:
        on_result(run_batch(spec, b))


@contextlib.contextmanager
def _quiet_distributed():
    """distributed's own log lines off while the campaign runs: a scheduler that goes away
    printed some 30 lines of client errors before the campaign's one line, which says what
    failed (the lost tasks) itself."""
    names = ["distributed"] + [n for n in logging.root.manager.loggerDict if n.startswith("distributed.")]
    loggers = [logging.getLogger(n) for n in names]   # the children too: dask's config sets their levels
    old = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        for lg, level in zip(loggers, old):
            lg.setLevel(level)


def _dask(spec, batches, on_result, *, workers, scheduler, client, stats, log=None):
    import dask.distributed  # noqa: F401 - its loggers exist before they are quietened

    with _quiet_distributed():
        _dask_run(spec, batches, on_result, workers=workers, scheduler=scheduler, client=client, stats=stats, log=log)


def _dask_run(spec, batches, on_result, *, workers, scheduler, client, stats, log=None):
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    t0 = time.perf_counter()
    own = client is None
    try:
        if own:
            if scheduler:
                client = connect(scheduler)
            else:
                # the workers ignore a terminal's Ctrl-C (symgen.campaign.worker_setup): this process
                # gets it and closes them. Their log lines are off (CRITICAL, as this process's:
                # _quiet_distributed): a worker caught mid-heartbeat by that close printed a
                # 30-line "Failed to communicate with scheduler" traceback before the campaign's
                # one line on a loaded machine; what fails is said by the campaign (lost tasks)
                cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                       dashboard_address=":0", silence_logs=logging.CRITICAL,
                                       preload=["symgen.campaign.worker_setup"])
                client = Client(cluster)
        have = len(client.scheduler_info().get("workers", {}))
        if have == 0 and cluster is None and log:   # a scheduler of its own: the tasks wait for workers
            log(f"--scheduler {scheduler}: no workers yet; the runs wait for them (`dask worker {scheduler}` on each "
                "machine)" if scheduler else "the scheduler has no workers yet; the runs wait for them")
        stats.workers = have or (workers if cluster is not None else 0)   # a bare scheduler's: as they join
        stats.startup_s = time.perf_counter() - t0
        token = f"{spec[3]}-{spec[4]}-{time.time_ns()}"
        futures = [client.submit(run_batch, spec, b, key=f"symgen-campaign-{b[0]}-{b[-1]}-{token}",
                                 pure=False) for b in batches]
        t1 = time.perf_counter()
        # the cluster's threads, sampled at most once a second as results come in: workers
        # that join or leave during the run (a scaled cluster, a nanny's restart) count for
        # the time they were there
        threads = _threads(client, stats.workers or workers)   # none yet: --workers, not 0 (the wait counts)
        stats.capacity_s, t_sample = 0.0, t1
        try:
            for fut in as_completed(futures):
                now = time.perf_counter()
                if now - t_sample >= 1.0:
                    stats.capacity_s += (now - t_sample) * threads
                    threads, t_sample = _threads(client, threads), now
                    stats.workers = max(stats.workers, _workers(client))
                try:
                    res = fut.result()
                except Exception as e:   # the task itself failed (e.g. KilledWorker after retries)
                    stats.lost.append(" ".join(f"{fut.key}: {type(e).__name__}: {e}".split()))
                    continue
                on_result(res)
                fut.release()
        finally:
            stats.wall_s = time.perf_counter() - t1
            stats.capacity_s += (t1 + stats.wall_s - t_sample) * threads
            stats.workers = max(stats.workers, _workers(client))
            for f in futures:
                f.cancel()
    finally:
        if own:
            if client is not None:
                client.close()
            if cluster is not None:
                cluster.close()


def _workers(client) -> int:
    """The workers the scheduler has now (0 when it does not answer)."""
    try:
        return len(client.scheduler_info().get("workers", {}))
    except Exception:   # noqa: BLE001 - a scheduler going away
        return 0


def _threads(client, default: int) -> int:
    """The worker threads the cluster has now (`default` when the scheduler does not say, or
    has no workers: the capacity is sampled only as results come in, so a 0 there would
    count a worker that joined and ran since the last sample for none of that time)."""
    try:
        return int(sum(client.nthreads().values())) or default
    except Exception:   # noqa: BLE001 - a scheduler going away: keep the last count
        return default


class SchedulerError(RuntimeError):
    """--scheduler names no reachable Dask scheduler (one line)."""


CONNECT_TIMEOUT_S = 30.0


def connect(address: str):
    """A dask.distributed Client of the scheduler at `address` (CONNECT_TIMEOUT_S to
    connect); SchedulerError when the address is empty or malformed, nothing answers there,
    or what answers is no Dask scheduler (an HTTP server, the dashboard's port: Client's own
    timeout never fired there, the command hung), within a few seconds more."""
    import threading

    from dask.distributed import Client

    if not str(address).strip():
        raise SchedulerError("--scheduler: the address is empty (an unset variable?); give tcp://HOST:PORT, or "
                             "--workers N for a local cluster")
    _resolve(address)
    got: dict = {}

    def attempt():
        try:
            got["client"] = Client(address, timeout=f"{CONNECT_TIMEOUT_S:g}s")
        except BaseException as e:   # noqa: BLE001 - handed to the caller's thread
            got["error"] = e

    thread = threading.Thread(target=attempt, name="symgen-campaign-connect", daemon=True)
    thread.start()
    thread.join(CONNECT_TIMEOUT_S + 5.0)
    if thread.is_alive():
        raise SchedulerError(f"--scheduler {address}: no Dask scheduler answered within {CONNECT_TIMEOUT_S + 5.0:g} s "
                             "(is it another service's port, e.g. the dashboard's? `dask scheduler` prints "
                             "\"Scheduler at: tcp://...\")")
    e = got.get("error")
    if isinstance(e, MemoryError):   # a service that speaks first (an SSH banner): read as a frame length
        raise SchedulerError(f"--scheduler {address}: what answers there is no Dask scheduler (it sent another "
                             "protocol's bytes; `dask scheduler` prints \"Scheduler at: tcp://...\")") from None
    if isinstance(e, (OSError, ValueError, TimeoutError, TypeError)):
        hint = (" (nothing accepted the connection: is the scheduler running, and is this its port? Dask retries a "
                "refused port until the timeout)" if "Timed out trying to connect" in str(e) else "")
        raise SchedulerError(" ".join(f"--scheduler {address}: cannot connect: {type(e).__name__}: {e}{hint}".split())) \
            from None
    if e is not None:
        raise e
    return got["client"]


def _resolve(address: str) -> None:
    """SchedulerError at once when a tcp:// or tls:// address names a host that does not
    resolve (a typo, a cluster's node name off the cluster): Client tried it for
    CONNECT_TIMEOUT_S and said "timed out". Other schemes, and malformed addresses, are
    Client's to judge."""
    import socket

    from distributed.comm import parse_address
    from distributed.comm.addressing import parse_host_port

    try:
        scheme, loc = parse_address(address)
        if scheme not in ("tcp", "tls"):
            return
        host, port = parse_host_port(loc)
    except (ValueError, TypeError):
        return
    try:
        socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except socket.gaierror as e:
        raise SchedulerError(f"--scheduler {address}: cannot connect: the host {host!r} is not known here "
                             f"({e.strerror})") from None
    except (OSError, UnicodeError):
        return


def address_from_file(path) -> str:
    """The scheduler address in a Dask scheduler file (`dask scheduler --scheduler-file F`
    writes it: a JSON object whose "address" is tcp://HOST:PORT). A job script that starts
    the scheduler and the campaign together may find no file yet, or a half-written one: it
    is read again until it holds an address, for CONNECT_TIMEOUT_S (as Dask's own Client
    does). SchedulerError (one line: the file and why) when it never does, or when it is a
    folder, a FIFO or unreadable (said at once)."""
    import json

    from ..errors import shown
    from ..fileio import NotRegularFile, read_regular_bytes

    name = f"--scheduler-file {shown(path)}"
    if not str(path).strip():
        raise SchedulerError("--scheduler-file: the file name is empty (an unset variable?); give the file "
                             "`dask scheduler --scheduler-file FILE` writes")
    deadline = time.monotonic() + CONNECT_TIMEOUT_S
    while True:
        try:
            obj = json.loads(read_regular_bytes(path).decode("utf-8"))
            why = ("holds no \"address\" (is it a Dask scheduler file?)" if not isinstance(obj, dict)
                   or "address" not in obj else None)
        except FileNotFoundError:
            why = "does not exist (is the scheduler started with --scheduler-file on this path?)"
        except (IsADirectoryError, NotRegularFile):
            raise SchedulerError(f"{name}: is not a regular file; give the file `dask scheduler "
                                 "--scheduler-file FILE` writes") from None
        except OSError as e:
            raise SchedulerError(f"{name}: cannot read it: {e.strerror or e}") from None
        except ValueError:   # not UTF-8 JSON: perhaps being written
            why = "is not JSON (is it a Dask scheduler file?)"
        if why is None:
            address = obj["address"]
            if not isinstance(address, str) or not address.strip():
                raise SchedulerError(f"{name}: \"address\" is {json.dumps(address)}, not tcp://HOST:PORT")
            return address
        if time.monotonic() >= deadline:
            raise SchedulerError(f"{name}: {why}; waited {CONNECT_TIMEOUT_S:g} s")
        time.sleep(0.1)


def _manifest(cfg: CampaignConfig) -> dict:
    return {"config": cfg.name, "config_source": cfg.source, "config_sha256": cfg.text_sha256,
            "inputs_sha256": inputs_sha256(cfg), "seed": cfg.seed, "runs_requested": cfg.runs}


RUN_FILES = "run-files"


def write_chosen_runs(cfg: CampaignConfig, out, indices) -> list[dict]:
    """The scenario files of runs `indices` of the campaign in folder `out` (any runs it
    holds, not only the worst: `--run-files`), each in out/run-files/run-NNNNNNN as the worst
    runs' are (report.write_run_files: scenario.toml, and robot.toml and its generated model
    when the planner's robot is not the base robot); runs nothing. Everything is checked
    before anything is written: the folder holds this config's campaign (seed and inputs),
    every index is one of its runs, and no file there was changed since the campaign wrote
    it (OutputError, one line). Returns [{"index", "scenario", "rerun"}] in the order given."""
    out = Path(out)
    store.same_campaign(out, _manifest(cfg))
    done = store.done_indices(out)
    missing = [i for i in indices if i not in done]
    if missing:
        have = f"runs 0 to {max(done)}, {len(done)} of them done" if done else "no finished runs yet"
        raise store.OutputError(f"--run-files: run {', '.join(map(str, missing))} is not in {out} ({have})")
    top = out / RUN_FILES
    if top.is_symlink() or (top.exists() and not top.is_dir()):
        raise store.OutputError(f"--out {out}: {top} is not a folder, where --run-files writes its folder "
                                f"{RUN_FILES}; move it away")
    indices = list(dict.fromkeys(indices))
    for i in indices:   # the user's changed files are refused before any run's files are written
        try:
            report.check_run_files(cfg, i, top / f"run-{i:07d}")
        except report.KeptUserFile as e:
            raise store.OutputError(f"--run-files: {e}") from None
        except (ValueError, RuntimeError) as e:   # as finish says it: e.g. the run's robot itself is invalid
            raise store.OutputError(" ".join(f"--run-files: run {i}: no scenario file: {type(e).__name__}: "
                                             f"{e}".split())) from None
    return [{"index": i, **report.write_run_files(cfg, i, top / f"run-{i:07d}")} for i in indices]


def run_campaign(cfg: CampaignConfig, out, *, workers: int = 2, scheduler: str | None = None,
                 client=None, batch_size: int | None = None, progress: bool = True,
                 figures: bool = True, on_part=None, log=print) -> dict:
    """Run (or resume) the campaign into folder `out`; returns summary.json's content.
    on_part(path, done, total) is called after every part file written (tests use it)."""
    manifest = _manifest(cfg)
    own_client = None
    if scheduler is not None and client is None:   # connected before the folder is made: a bad address writes nothing
        client = own_client = connect(scheduler)
    if client is None:
        return _run(cfg, out, manifest, workers=workers, scheduler=scheduler, client=client, batch_size=batch_size,
                    progress=progress, figures=figures, on_part=on_part, log=log)
    with _quiet_distributed():   # to the end: closing a client whose scheduler went away logs errors too
        try:
            return _run(cfg, out, manifest, workers=workers, scheduler=scheduler, client=client,
                        batch_size=batch_size, progress=progress, figures=figures, on_part=on_part, log=log)
        finally:
            if own_client is not None:
                own_client.close()


def _run(cfg, out, manifest, *, workers, scheduler, client, batch_size, progress, figures, on_part, log) -> dict:
    sch = store.schema(columns(cfg), INT_COLUMNS)
    out, resumed, lock = store.prepare(out, manifest, sch)
    with lock:
        return _run_locked(cfg, out, resumed, sch, workers=workers, scheduler=scheduler, client=client,
                           batch_size=batch_size, progress=progress, figures=figures, on_part=on_part, log=log)


def _run_locked(cfg, out, resumed, sch, *, workers, scheduler, client, batch_size, progress, figures, on_part,
                log) -> dict:
    store.atomic_write_text(out / "config.toml", read_input_text(cfg.source))
    done = {i for i in store.done_indices(out) if i < cfg.runs}
    pending = [i for i in range(cfg.runs) if i not in done]
    distributed = bool(scheduler) or client is not None or workers > 0
    nworkers = workers if distributed else 1
    if client is not None:   # a cluster's own size (--scheduler): its worker threads, not --workers' default
        nworkers = _threads(client, nworkers) or nworkers
    size = batch_size or cfg.batch_size or auto_batch_size(len(pending), nworkers)
    batches = batches_of(pending, size)
    stats = EngineStats(workers=nworkers, batch_size=size)
    if resumed and log:
        log(f"resuming {out}: {len(done)} of {cfg.runs} runs already done, {len(pending)} to run")
    bar = Progress(cfg.runs, len(done), progress)
    count = [len(done)]

    def on_result(res):
        path = store.write_part(out, res["rows"], sch)
        stats.batches += 1
        stats.runs += len(res["rows"])
        stats.busy_s += res["busy_s"]
        count[0] += len(res["rows"])
        bar.update(len(res["rows"]))
        if on_part is not None:
            on_part(path, count[0], cfg.runs)

    spec = spec_of(cfg)
    try:
        if batches:
            if distributed:
                _dask(spec, batches, on_result, workers=workers, scheduler=scheduler, client=client, stats=stats,
                      log=log)
            else:
                t1 = time.perf_counter()
                try:
                    _serial(spec, batches, on_result)
                finally:
                    stats.wall_s = time.perf_counter() - t1
    finally:
        bar.close()
    # the tables, figures and worst runs' folders (CasADi builds their models): a Ctrl-C or
    # SIGTERM there ended with exit 0 and no word now and then (an audit), as if the code
    # in between swallowed it; it is remembered and raised when finish returns
    with interrupts.remembered(raise_inside=True):
        return report.finish(cfg, out, sch, stats.as_dict(), figures=figures)
