"""The engine: per-run results bit-identical for any number of workers and batch size, a
resumed campaign equal to an uninterrupted one, a killed worker loses nothing, failed runs
are recorded and the campaign goes on, --out never harms user files."""
from __future__ import annotations

import json
import os
import signal

import pytest

from symgen.campaign import OutputError, load_config, run_campaign

from conftest import rows, write_config

RUNS = 200


@pytest.fixture(scope="module")
def cfg_path(tmp_path_factory):
    return write_config(tmp_path_factory.mktemp("cfg"), runs=RUNS)


@pytest.fixture(scope="module")
def serial(cfg_path, tmp_path_factory):
    """The reference: every run in this process, one batch after the other."""
    out = tmp_path_factory.mktemp("serial") / "out"
    s = run_campaign(load_config(cfg_path), out, workers=0, batch_size=23, progress=False, figures=False)
    return out, s


@pytest.fixture(scope="module")
def client():
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
            Client(cluster) as c:
        yield c


def test_serial_campaign_is_complete(serial):
    out, s = serial
    assert s["runs_requested"] == s["runs_completed"] == RUNS
    assert sum(s["status_counts"].values()) == RUNS
    r = rows(out / "runs.parquet")
    assert r["index"] == list(range(RUNS))
    assert s["status_counts"].get("OK", 0) > RUNS // 2
    # the payload draws reach both quantised planner models
    assert set(r["payload.planner_mass_kg"]) == {0.0, 0.02}
    # summary quantiles over the runs' own values
    q = s["quantiles"]["ee_final_position_error_m"]
    vals = sorted(v for v in r["ee_final_position_error_m"] if v is not None)
    assert q["count"] == len(vals) and q["min"] == vals[0] and q["max"] == vals[-1]


@pytest.mark.parametrize("batch, how", [(17, "client"), (64, "scheduler")])
def test_two_workers_equal_serial_bit_for_bit(serial, cfg_path, client, tmp_path, batch, how):
    # "scheduler": as `--scheduler tcp://HOST:PORT` does, on the loopback cluster
    where = {"client": client} if how == "client" else {"scheduler": client.scheduler.address}
    s = run_campaign(load_config(cfg_path), tmp_path / "out", batch_size=batch, progress=False,
                     figures=False, **where)
    assert s["engine"]["workers"] == 2 and s["engine"]["batches_run"] == -(-RUNS // batch)
    assert rows(tmp_path / "out" / "runs.parquet") == rows(serial[0] / "runs.parquet")


def test_scheduler_file_runs_on_that_cluster(serial, cfg_path, tmp_path, capsys):
    """`symgen campaign --scheduler-file F` as a cluster job script runs it: `dask scheduler
    --scheduler-file F` and `dask worker --scheduler-file F` started alongside, the campaign
    started before the scheduler has written F (it waits for it). The rows equal the serial
    run's."""
    import argparse
    import subprocess
    import sys
    import threading

    from symgen.campaign import cli

    f = tmp_path / "scheduler.json"
    p = argparse.ArgumentParser()
    cli.add_arguments(p)
    out = tmp_path / "out"
    procs = []

    def start():   # after the campaign began waiting
        procs.append(subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host",
                                       "127.0.0.1", "--port", "0", "--dashboard-address", ":0",
                                       "--scheduler-file", str(f)], stderr=subprocess.DEVNULL))
        procs.append(subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", "--nworkers", "1",
                                       "--nthreads", "1", "--no-dashboard", "--scheduler-file", str(f)],
                                      stderr=subprocess.DEVNULL))

    timer = threading.Timer(1.0, start)
    timer.start()
    try:
        assert cli.run(p.parse_args(["--config", str(cfg_path), "--out", str(out), "--scheduler-file", str(f),
                                     "--batch-size", "50", "--no-figures", "--no-progress"])) == 0
    finally:
        timer.join()
        for proc in reversed(procs):
            proc.terminate()
            proc.wait(timeout=60)
    said = capsys.readouterr().out
    assert "on 1 worker:" in said, said
    assert rows(out / "runs.parquet") == rows(serial[0] / "runs.parquet")


def test_resumed_campaign_equals_uninterrupted(serial, cfg_path, tmp_path):
    out = tmp_path / "out"

    class Stop(Exception):
        pass

    def stop_after_three(path, done, total):
        if done >= 3 * 29:
            raise Stop

    with pytest.raises(Stop):
        run_campaign(load_config(cfg_path), out, workers=0, batch_size=29, progress=False,
                     figures=False, on_part=stop_after_three)
    assert len(list((out / "parts").glob("*.parquet"))) == 3 and not (out / "runs.parquet").exists()
    # resumed with another batch size: only the missing runs run
    s = run_campaign(load_config(cfg_path), out, workers=0, batch_size=50, progress=False, figures=False)
    assert s["engine"]["runs_run"] == RUNS - 3 * 29
    assert rows(out / "runs.parquet") == rows(serial[0] / "runs.parquet")
    # a third call finds everything done
    s = run_campaign(load_config(cfg_path), out, workers=0, progress=False, figures=False)
    assert s["engine"]["runs_run"] == 0 and s["runs_completed"] == RUNS


def test_killed_worker_loses_no_results(serial, cfg_path, tmp_path):
    from dask.distributed import Client, LocalCluster

    killed = []
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
            Client(cluster) as c:
        def kill_one(path, done, total):
            if not killed:
                pids = c.run(os.getpid)       # loopback cluster: worker address -> its process id
                busy = c.processing()         # worker address -> the task keys it holds
                addr = next(a for a in sorted(pids) if busy.get(a))
                os.kill(pids[addr], signal.SIGKILL)
                killed.append((addr, len(busy[addr]), done))

        s = run_campaign(load_config(cfg_path), tmp_path / "out", client=c, batch_size=10,
                         progress=False, figures=False, on_part=kill_one)
    # killed while it held tasks and most batches were pending
    assert killed and killed[0][1] >= 1 and killed[0][2] < RUNS // 2
    assert s["runs_completed"] == RUNS
    assert rows(tmp_path / "out" / "runs.parquet") == rows(serial[0] / "runs.parquet")


def test_failed_runs_are_recorded_and_the_campaign_goes_on(tmp_path):
    # joint 1 far off, and payloads that make the last link's mass negative (an exception
    # while building the robot) or too light to plan with: an unbounded draw, which the
    # config check cannot make at its bounds (a bounded one is refused before any run:
    # tests/campaign/test_urdf_campaign.py)
    path = write_config(tmp_path / "cfg", """
[payload]
mass = 0.0
mass_quantum = 0.5

[dispersion.payload]
mass_kg = { dist = "normal", mean = -1.5, std = 1.0 }
""", runs=20)
    s = run_campaign(load_config(path), tmp_path / "out", workers=0, progress=False, figures=True)
    r = rows(tmp_path / "out" / "runs.parquet")
    assert s["runs_completed"] == 20 and len(r["index"]) == 20
    failed = [i for i, st in enumerate(r["status"]) if st != "OK"]
    assert "EXCEPTION" in s["status_counts"] and failed
    for i in failed:
        assert r["reason"][i], r["status"][i]
    exc = [i for i, st in enumerate(r["status"]) if st == "EXCEPTION"]
    assert all(r["reason"][i].startswith(("ValueError: payload", "RobotError: invalid robot file")) for i in exc)
    leaves = [i for i in exc if "leaves the end effector's link B6" in r["reason"][i]]
    assert leaves and all(r["payload.planner_mass_kg"][i] <= -2.0 for i in leaves)
    assert all(r["payload.true_mass_kg"][i] is not None for i in exc)      # the draws are kept
    assert any(w["why"] == "failed" for w in s["worst_runs"])
    assert (tmp_path / "out" / "figures" / "success_vs_parameters.png").is_file()


def test_out_safety(tmp_path, cfg_path):
    cfg = load_config(cfg_path)
    f = tmp_path / "a-file"
    f.write_text("mine")
    for out, why in ((f, "is a file"), (f / "sub", "is a file"), (tmp_path, "not empty")):
        with pytest.raises(OutputError, match=why) as e:
            run_campaign(cfg, out, workers=0, progress=False)
        assert "\n" not in str(e.value)
    assert f.read_text() == "mine"
    # a folder of another campaign (other seed) is refused, not overwritten
    out = tmp_path / "c"
    run_campaign(load_config(write_config(tmp_path / "small", runs=3)), out, workers=0, progress=False, figures=False)
    before = (out / "runs.parquet").read_bytes()
    with pytest.raises(OutputError, match="another config sha256|another seed"):
        run_campaign(load_config(write_config(tmp_path / "small2", runs=3, seed=99)), out, workers=0, progress=False)
    assert (out / "runs.parquet").read_bytes() == before
    assert json.loads((out / "campaign.json").read_text())["seed"] == 7


def test_a_worker_joining_mid_run_counts_for_its_time(cfg_path, tmp_path):
    """With the worker count taken once at the start, a worker that joined later made the
    scheduler overhead negative (-83% measured); the capacity is integrated over the run."""
    from dask.distributed import Client, LocalCluster

    grown = []
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
            Client(cluster) as c:
        def grow(path, done, total):
            if not grown:
                cluster.scale(2)
                c.wait_for_workers(2, timeout=60)
                grown.append(done)

        s = run_campaign(load_config(cfg_path), tmp_path / "out", client=c, batch_size=2,
                         progress=False, figures=False, on_part=grow)
    e = s["engine"]
    assert grown and e["workers"] == 2, e
    assert 0.0 <= e["scheduler_overhead_pct"] <= 100.0, e
    assert e["busy_s"] <= e["wall_s"] * 2


def test_a_robot_file_with_a_byte_order_mark_runs_its_payload_campaign(tmp_path):
    """A robot file saved with a UTF-8 BOM (and CRLF), which check and plan read, made every
    run that builds a payload variant EXCEPTION (TOMLDecodeError at line 1, column 1): the
    campaign read the file without the input reader's BOM handling."""
    from pathlib import Path

    import symgen

    cfg = tmp_path / "cfg"
    path = write_config(cfg, runs=4)
    robot = Path(symgen.__file__).parent / "robots" / "xu2008.toml"
    (cfg / "bom.toml").write_bytes(b"\xef\xbb\xbf" + robot.read_text().replace("\n", "\r\n").encode())
    scen = cfg / "short-4.3.toml"
    scen.write_text(scen.read_text().replace('robot = "xu2008"', 'robot = "bom.toml"'))
    s = run_campaign(load_config(path), tmp_path / "out", workers=0, progress=False, figures=False)
    r = rows(tmp_path / "out" / "runs.parquet")
    assert s["status_counts"] == {"OK": 4}, (s["status_counts"], r["reason"])
    assert (tmp_path / "out" / "config.toml").read_text() == path.read_text()


def test_a_stop_is_explained_with_the_planner_robot_of_its_run(tmp_path):
    """The run's scenario kept the base robot's symbolic model, with which the stop's joint
    and rate are re-evaluated: every RATE_LIMIT run whose planner carries a payload named a
    rate on the wrong side of its limit (paper-4.3-dispersion: "rate +355.248 deg/s beyond
    its limit 360 deg/s", its own rerun +360.128). The model is the planner robot's."""
    from symgen.campaign.runner import setup

    path = write_config(tmp_path / "cfg", """
[payload]
mass = 0.0
mass_quantum = 0.01

[dispersion.payload]
mass_kg = { dist = "uniform", low = 0.05, high = 0.3 }
""", runs=6)
    cfg = load_config(path)
    for index in range(6):
        rs = setup(cfg, index)
        assert rs.planner_robot is not cfg.scenario.robot
        assert rs.scenario.model.robot is rs.planner_robot


def test_parts_of_another_symgens_columns_are_refused_not_dropped(tmp_path):
    """A campaign started by an older symgen (its parts without a column added since, e.g.
    max_joint_rate_m_s) was resumed: its runs counted as done, but the table skipped parts of
    another schema, so they were missing from runs.parquet for good, exit 0. Such a folder is
    refused, in one line, before anything is written."""
    import pyarrow.parquet as pq

    path = write_config(tmp_path / "cfg", runs=6)
    out = tmp_path / "out"
    run_campaign(load_config(path), out, workers=0, batch_size=3, progress=False, figures=False)
    part = sorted((out / "parts").glob("part-*.parquet"))[0]
    pq.write_table(pq.read_table(part).drop(["max_joint_rate_m_s"]), part)
    before = {p.name: p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()}
    cfg = load_config(path)
    with pytest.raises(OutputError, match=r"another symgen's result columns \(without max_joint_rate_m_s\)"):
        run_campaign(__import__("dataclasses").replace(cfg, runs=8), out, workers=0, progress=False, figures=False)
    assert {p.name: p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()} == before


def test_the_automatic_batch_size_counts_the_clusters_workers(tmp_path):
    """With --scheduler the automatic batch size took --workers' default (2) for the cluster's
    size: 48 runs on 6 workers were 8 batches of 6, where "about 4 batches per worker" is 24
    of 2, and a 64-worker cluster left most of its workers idle."""
    from dask.distributed import Client, LocalCluster

    path = write_config(tmp_path / "cfg", runs=24)
    with LocalCluster(n_workers=3, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
            Client(cluster) as c:
        c.wait_for_workers(3, timeout=60)
        s = run_campaign(load_config(path), tmp_path / "out", client=c, progress=False, figures=False)
    assert s["runs_completed"] == 24
    assert s["engine"]["batch_size"] == 2 and s["engine"]["batches_run"] == 12, s["engine"]


def test_the_local_workers_ignore_sigint_and_the_campaign_does_not():
    """The local cluster's workers ignore SIGINT (symgen.campaign.worker_setup, a Dask
    preload); the campaign process's own handler is never touched (a first version ignored
    SIGINT in it while the cluster started, and a Ctrl-C then was lost: the campaign ran on)."""
    from dask.distributed import Client, LocalCluster

    from symgen.campaign import worker_setup

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0",
                      preload=["symgen.campaign.worker_setup"]) as cluster, Client(cluster) as c:
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
        ignored = c.run(lambda: signal.getsignal(signal.SIGINT) == signal.SIG_IGN)
        assert list(ignored.values()) == [True], ignored
    worker_setup.dask_setup(None)   # and in this process, the main thread's, as a preload does
    try:
        assert signal.getsignal(signal.SIGINT) == signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)


def test_ctrl_c_in_a_terminal_is_one_line_with_local_workers(tmp_path):
    """A terminal's Ctrl-C reaches the whole process group: each local Dask worker printed
    its KeyboardInterrupt traceback (67 lines in all) before the campaign's one line. The
    workers ignore SIGINT (a preload); the campaign closes them."""
    import subprocess
    import sys
    import time

    path = write_config(tmp_path / "cfg", runs=4000)
    out = tmp_path / "out"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    proc = subprocess.Popen([sys.executable, "-m", "symgen", "campaign", "--config", str(path), "--out", str(out),
                             "--workers", "2", "--batch-size", "5", "--no-figures", "--no-progress"],
                            start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not list((out / "parts").glob("part-*.parquet")) and proc.poll() is None:
        time.sleep(0.2)
    time.sleep(1.0)   # batches running on both workers
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130 and err.count("\n") == 1 and "interrupted" in err, err


def test_a_scheduler_without_workers_says_the_runs_wait(tmp_path):
    """A campaign on a scheduler with no workers (an audit: its workers had exited with the
    previous scheduler) waited ten minutes without a word. It now says that the runs wait
    for workers, and runs once one joins."""
    import threading

    from dask.distributed import Client, LocalCluster

    said = []
    path = write_config(tmp_path / "cfg", runs=4)
    with LocalCluster(n_workers=0, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
            Client(cluster) as c:
        joins = threading.Timer(2.0, lambda: cluster.scale(1))
        joins.start()
        try:
            s = run_campaign(load_config(path), tmp_path / "out", client=c, progress=False, figures=False,
                             log=said.append)
        finally:
            joins.cancel()
    assert said == ["the scheduler has no workers yet; the runs wait for them"], said
    assert s["runs_completed"] == 4


def test_an_interrupt_swallowed_while_the_report_is_written_still_stops(tmp_path, monkeypatch):
    """A Ctrl-C just after runs.parquet was written ended the campaign with exit 0 and no
    word now and then (an audit; the worst runs' folders build their models with CasADi).
    The interrupt is remembered there and raised when the report is done."""
    from symgen.campaign import report

    real = report.write_run_files
    calls = []

    def swallowing(*a, **k):
        calls.append(1)
        try:                          # what a library that catches the interrupt does
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(100000):
                pass
        except KeyboardInterrupt:
            pass
        return real(*a, **k)

    monkeypatch.setattr(report, "write_run_files", swallowing)
    with pytest.raises(KeyboardInterrupt):
        run_campaign(load_config(write_config(tmp_path / "cfg", runs=3)), tmp_path / "out", workers=0,
                     progress=False, figures=False)
    assert calls
