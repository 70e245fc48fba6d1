"""The campaign folder and its inputs as a user meets them: a folder is resumed only with the
same inputs (the base scenario and the robot as well as the config and seed), a user's file
where the campaign writes one of its own names is refused before any run, a manifest that is
valid JSON but not an object, a config that is not UTF-8, a dispersed dt beyond the steps a
run may have, and a --scheduler that names no scheduler: each one line, exit status 2,
nothing written."""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import pytest

from symgen.campaign import cli

from conftest import DISPERSED, rows, write_config

ONE = """
[dispersion.initial]
theta_deg = { dist = "uniform", low = -0.5, high = 0.5 }
"""


def _cli(argv) -> int:
    p = argparse.ArgumentParser()
    cli.add_arguments(p)
    return cli.run(p.parse_args(argv))


def _one_line(capsys) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


def test_resume_refused_when_the_base_scenario_changed(tmp_path, capsys):
    cfg = write_config(tmp_path / "cfg", ONE, runs=2)
    out = tmp_path / "o"
    args = ["--config", str(cfg), "--out", str(out), "--workers", "0", "--no-figures"]
    assert _cli(args) == 0
    before = rows(out / "runs.parquet")
    assert _cli(args + ["--runs", "3"]) == 0             # same inputs: resumed
    capsys.readouterr()
    assert rows(out / "runs.parquet")["index"] == [0, 1, 2]
    scen = tmp_path / "cfg" / "short-4.3.toml"
    scen.write_text(scen.read_text() + "\n# edited by the user\n")
    assert _cli(args + ["--runs", "4"]) == 2
    assert "other inputs" in _one_line(capsys)
    assert rows(out / "runs.parquet")["index"] == [0, 1, 2]  # nothing run, nothing rewritten
    assert {k: v[:2] for k, v in rows(out / "runs.parquet").items()} == before


@pytest.mark.parametrize("name, folder", [("figures", True), ("worst", True), ("runs.parquet", False),
                                          ("summary.json", False)])
def test_a_user_file_where_the_campaign_writes_is_refused_first(tmp_path, capsys, name, folder):
    cfg = write_config(tmp_path / "cfg", ONE, runs=2)
    out = tmp_path / "o"
    args = ["--config", str(cfg), "--out", str(out), "--workers", "0"]
    assert _cli(args + ["--no-figures"]) == 0
    capsys.readouterr()
    mine = out / name
    if mine.is_dir():
        for p in sorted(mine.rglob("*"), reverse=True):
            p.unlink() if p.is_file() else p.rmdir()
        mine.rmdir()
    elif mine.exists():
        mine.unlink()
    if folder:
        mine.write_text("the user's\n")
    else:
        mine.mkdir()
        (mine / "x.txt").write_text("the user's\n")
    summary = (out / "summary.json").read_text() if name != "summary.json" else None
    assert _cli(args + ["--runs", "3"]) == 2
    assert name in _one_line(capsys)
    if folder:
        assert mine.read_text() == "the user's\n"
    else:
        assert (mine / "x.txt").read_text() == "the user's\n"
    if summary is not None:
        assert (out / "summary.json").read_text() == summary


def test_manifest_that_is_not_an_object(tmp_path, capsys):
    cfg = write_config(tmp_path / "cfg", ONE, runs=2)
    out = tmp_path / "o"
    out.mkdir()
    (out / "campaign.json").write_text("[1, 2]\n")
    assert _cli(["--config", str(cfg), "--out", str(out), "--workers", "0"]) == 2
    assert "not a symgen campaign manifest" in _one_line(capsys)
    assert (out / "campaign.json").read_text() == "[1, 2]\n" and len(list(out.iterdir())) == 1


def test_config_not_utf8(tmp_path, capsys):
    cfg = write_config(tmp_path / "cfg", ONE, runs=2)
    cfg.write_bytes(cfg.read_bytes().replace(b'name = "t"', b'name = "t\xe9"'))
    assert _cli(["--config", str(cfg), "--out", str(tmp_path / "o"), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "is not UTF-8 text" in err and str(cfg) in err, err
    assert not (tmp_path / "o").exists()


def test_dispersed_dt_beyond_the_step_limit(tmp_path, capsys):
    cfg = write_config(tmp_path / "cfg", '\n[dispersion.timing]\ndt = { dist = "choice", values = [0.01, 1e-7] }\n',
                       runs=2)
    assert _cli(["--config", str(cfg), "--out", str(tmp_path / "o"), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert "dispersion.timing.dt" in err and "1,000,000" in err and "Traceback" not in err, err
    assert not (tmp_path / "o").exists()


def test_scheduler_that_is_not_an_address(tmp_path, capsys):
    cfg = write_config(tmp_path / "cfg", ONE, runs=2)
    assert _cli(["--config", str(cfg), "--out", str(tmp_path / "o"), "--scheduler", "notaurl"]) == 2
    assert "--scheduler notaurl: cannot connect" in _one_line(capsys)
    assert not (tmp_path / "o").exists()


def test_scheduler_on_an_unknown_host_says_so_at_once(tmp_path, capsys, monkeypatch):
    """A mistyped host name waited CONNECT_TIMEOUT_S and said "Timed out trying to
    connect"; it is one line naming the host, before any wait (the timeout is raised here so
    that a wait would show as a failure, not as a slow test)."""
    import time

    from symgen.campaign import engine

    monkeypatch.setattr(engine, "CONNECT_TIMEOUT_S", 120.0)
    cfg = write_config(tmp_path / "cfg", ONE, runs=2)
    t0 = time.monotonic()
    assert _cli(["--config", str(cfg), "--out", str(tmp_path / "o"), "--scheduler",
                 "tcp://no-such-host.invalid:8786"]) == 2
    line = _one_line(capsys)
    assert time.monotonic() - t0 < 60.0, line
    assert "--scheduler tcp://no-such-host.invalid:8786: cannot connect: the host 'no-such-host.invalid' is not known" \
        in line, line
    assert not (tmp_path / "o").exists()


def test_scheduler_address_of_a_service_that_speaks_first(tmp_path, capsys):
    """A re-audit: a port where a service sends its banner first (SSH) was a traceback
    (Dask read the banner as a frame length: ArrayMemoryError, 2.82 EiB), exit 1. One line."""
    import socket
    import threading

    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)
    stop = threading.Event()

    def serve():
        srv.settimeout(0.2)
        while not stop.is_set():
            try:
                conn, _ = srv.accept()
            except OSError:
                continue
            with conn:
                conn.sendall(b"SSH-2.0-OpenSSH_9.2p1 Debian-2\r\n")

    threading.Thread(target=serve, daemon=True).start()
    cfg = write_config(tmp_path / "cfg", ONE, runs=2)
    addr = f"tcp://127.0.0.1:{srv.getsockname()[1]}"
    try:
        assert _cli(["--config", str(cfg), "--out", str(tmp_path / "o"), "--scheduler", addr]) == 2
    finally:
        stop.set()
    line = _one_line(capsys)
    assert f"--scheduler {addr}: what answers there is no Dask scheduler" in line, line
    assert not (tmp_path / "o").exists()


def test_scheduler_that_is_empty_or_not_a_dask_scheduler(tmp_path, capsys, monkeypatch):
    """`--scheduler ""` (a job script's unset $DASK_ADDR) ran a local cluster on the login
    node; an address where an HTTP server answers (the dashboard's port, pasted by mistake)
    hung for good: Client's own timeout never fired. Each is one line, nothing written."""
    import http.server
    import threading

    from symgen.campaign import engine

    cfg = write_config(tmp_path / "cfg", ONE, runs=2)
    assert _cli(["--config", str(cfg), "--out", str(tmp_path / "o"), "--scheduler", ""]) == 2
    assert "--scheduler: the address is empty" in _one_line(capsys)
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Quiet)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    monkeypatch.setattr(engine, "CONNECT_TIMEOUT_S", 2.0)
    try:
        addr = f"tcp://127.0.0.1:{server.server_address[1]}"
        assert _cli(["--config", str(cfg), "--out", str(tmp_path / "o"), "--scheduler", addr]) == 2
        line = _one_line(capsys)
        assert f"--scheduler {addr}:" in line and ("no Dask scheduler answered" in line or "cannot connect" in line), line
    finally:
        server.shutdown()
    assert not (tmp_path / "o").exists()


def test_scheduler_file_that_holds_no_reachable_scheduler(tmp_path, capsys, monkeypatch):
    """--scheduler-file (the file `dask scheduler --scheduler-file F` writes, as cluster job
    scripts start Dask): a file that never appears or never holds an address is waited for,
    then one line naming it and why; a folder is said at once; a file whose scheduler has
    exited (its address answers nothing) says so. Nothing is written."""
    import socket
    import time

    from symgen.campaign import engine

    cfg = write_config(tmp_path / "cfg", ONE, runs=2)
    monkeypatch.setattr(engine, "CONNECT_TIMEOUT_S", 0.5)
    f = tmp_path / "sched.json"
    args = ["--config", str(cfg), "--out", str(tmp_path / "o"), "--scheduler-file", str(f)]
    t0 = time.monotonic()
    assert _cli(args) == 2
    line = _one_line(capsys)
    assert f"--scheduler-file {f}: does not exist" in line and "waited 0.5 s" in line, line
    assert time.monotonic() - t0 >= 0.5
    for text, why in [("{not json", "is not JSON"), ('{"type": "Scheduler"}', 'holds no "address"'),
                      ('["tcp://x:1"]', 'holds no "address"'), ('{"address": 7}', '"address" is 7')]:
        f.write_text(text)
        assert _cli(args) == 2
        line = _one_line(capsys)
        assert line.startswith(f"symgen campaign: --scheduler-file {f}: {why}"), line
    assert _cli(args[:-1] + [str(tmp_path)]) == 2
    assert "is not a regular file" in _one_line(capsys)
    with socket.socket() as s:   # a port nothing listens on: the scheduler has exited
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    f.write_text(json.dumps({"type": "Scheduler", "address": f"tcp://127.0.0.1:{port}"}))
    assert _cli(args) == 2
    line = _one_line(capsys)
    assert f"--scheduler tcp://127.0.0.1:{port}: cannot connect" in line and \
        f"the address of --scheduler-file {f}: a scheduler that exited leaves its file behind" in line, line
    assert not (tmp_path / "o").exists()
    with pytest.raises(SystemExit):   # one cluster: --scheduler-file excludes --scheduler and --workers
        _cli(args + ["--scheduler", "tcp://127.0.0.1:1"])
    with pytest.raises(SystemExit):
        _cli(args + ["--workers", "2"])


def test_manifest_records_the_inputs(tmp_path):
    cfg = write_config(tmp_path / "cfg", ONE, runs=1)
    out = tmp_path / "o"
    assert _cli(["--config", str(cfg), "--out", str(out), "--workers", "0", "--no-figures"]) == 0
    m = json.loads((out / "campaign.json").read_text())
    assert len(m["inputs_sha256"]) == 64 and m["config_sha256"] != m["inputs_sha256"]


def test_a_start_beyond_a_joint_limit_names_the_joint(tmp_path):
    """A drawn start outside a joint's range is a RANGE row whose reason names theta0[i] and
    the range (the C init refusal, checked with the robot's limits as `symgen plan` does)."""
    from pathlib import Path

    from symgen.campaign.config import load_config
    from symgen.campaign.engine import run_campaign

    root = Path(__file__).resolve().parents[2]
    folder = tmp_path / "cfg"
    cfg_path = write_config(folder, '\n[dispersion.initial]\ntheta_deg = { dist = "uniform", low = [-0.1, 2.5, -0.1, -0.1, -0.1, -0.1], '
                                    'high = [0.1, 2.6, 0.1, 0.1, 0.1, 0.1] }\n', runs=2)
    robot = (root / "symgen" / "robots" / "xu2008.toml").read_text()
    i = robot.index('name = "B2"')
    j = robot.index("limits = [-270.0, 270.0]", i)
    (folder / "tight.toml").write_text(robot[:j] + "limits = [-270.0, 50.0]" + robot[j + len("limits = [-270.0, 270.0]"):])
    scen = folder / "short-4.3.toml"
    scen.write_text(scen.read_text().replace('robot = "xu2008"', 'robot = "tight.toml"'))
    summary = run_campaign(load_config(cfg_path), tmp_path / "o", workers=0, progress=False, figures=False, log=None)
    assert summary["status_counts"] == {"RANGE": 2}
    t = rows(tmp_path / "o" / "runs.parquet")
    assert all("theta0[1]" in r and "outside the joint range" in r for r in t["reason"]), t["reason"]


def test_a_rerun_with_other_worst_runs_removes_the_earlier_ones_but_not_the_users_files(tmp_path, capsys):
    """The same campaign folder again with fewer runs: the worst runs' folders of the larger
    campaign that are not among the worst now go (their scenario.toml, robot.toml and the
    generated model folder), but a file the user put in one (the rerun command's plan/ output)
    and a file the user edited stay; figures the rerun does not draw (--no-figures) go."""
    cfg = write_config(tmp_path / "cfg", DISPERSED, runs=10, seed=3)
    out = tmp_path / "o"
    args = ["--config", str(cfg), "--out", str(out), "--workers", "0"]
    assert _cli(args) == 0
    first = json.loads((out / "summary.json").read_text())
    assert {p.name for p in (out / "figures").iterdir()} == {Path(p).name for p in first["figures"]}
    big = {w["index"] for w in first["worst_runs"]}
    with_model = [w for w in first["worst_runs"] if "--generated-dir" in (w["rerun"] or "")]
    assert with_model, "no worst run with its own generated model: the test needs one"
    assert _cli(args + ["--runs", "2", "--no-figures"]) == 0
    capsys.readouterr()
    second = json.loads((out / "summary.json").read_text())
    small = {w["index"] for w in second["worst_runs"]}
    assert small <= {0, 1} and big - small, (big, small)
    # the folders are those of the summary: nothing from the larger campaign
    assert {p.name for p in (out / "worst").iterdir()} == {f"run-{i:07d}" for i in small}
    assert second["figures"] == [] and not any((out / "figures").iterdir())

    # the larger campaign again, then a user's file and an edit in two of its stale folders
    assert _cli(args) == 0
    stale = sorted(big - small)
    assert len(stale) >= 2
    user_file = out / "worst" / f"run-{stale[0]:07d}" / "plan" / "trajectory.csv"
    user_file.parent.mkdir()
    user_file.write_text("the user's rerun\n")
    edited = out / "worst" / f"run-{stale[1]:07d}" / "scenario.toml"
    edited.write_text(edited.read_text() + "# the user's note\n")
    assert _cli(args + ["--runs", "2"]) == 0
    capsys.readouterr()
    assert user_file.read_text() == "the user's rerun\n"
    assert sorted(p.name for p in user_file.parent.parent.iterdir()) == ["plan"]   # its symgen files went
    assert edited.read_text().endswith("# the user's note\n")
    left = {p.name for p in (out / "worst").iterdir()}
    assert left == {f"run-{i:07d}" for i in small} | {f"run-{stale[0]:07d}", f"run-{stale[1]:07d}"}


def test_workers_and_scheduler_exclude_each_other_whatever_the_count(capsys):
    """--workers 2 (the default's value) with --scheduler was accepted (argparse takes a
    given value equal to the default as not given); every count is refused with it now."""
    for n in ("2", "3"):
        with pytest.raises(SystemExit) as e:
            _cli(["--config", "c.toml", "--out", "o", "--workers", n, "--scheduler", "tcp://127.0.0.1:1"])
        assert e.value.code == 2 and "not allowed with argument" in capsys.readouterr().err


def test_a_worst_runs_file_the_user_changed_is_kept_and_said(tmp_path, capsys):
    """The campaign again, its worst runs the same: a scenario.toml the user edited in one
    of their folders was replaced silently; it is kept, and summary.json says so for that
    run (no rerun command). An empty folder the user made under worst/ stays."""
    cfg = write_config(tmp_path / "cfg", ONE, runs=4, seed=5)
    out = tmp_path / "o"
    args = ["--config", str(cfg), "--out", str(out), "--workers", "0", "--no-figures"]
    assert _cli(args) == 0
    first = json.loads((out / "summary.json").read_text())["worst_runs"][0]
    mine = Path(first["scenario"])
    mine.write_text(mine.read_text() + "# my own edit\n")
    empty = out / "worst" / "run-0000099"
    empty.mkdir()
    assert _cli(args) == 0
    capsys.readouterr()
    assert mine.read_text().endswith("# my own edit\n") and empty.is_dir()
    again = {w["index"]: w for w in json.loads((out / "summary.json").read_text())["worst_runs"]}
    w = again[first["index"]]
    assert w["rerun"] is None and "changed since the campaign wrote it" in w["note"], w
    # a worst run's folder replaced by a link to the user's folder: never written through
    other = again[next(i for i in again if i != first["index"])]
    folder = Path(other["scenario"]).parent
    for p in folder.iterdir():
        p.unlink()
    folder.rmdir()
    theirs = tmp_path / "theirs"
    theirs.mkdir()
    folder.symlink_to(theirs, target_is_directory=True)
    assert _cli(args) == 0
    capsys.readouterr()
    assert list(theirs.iterdir()) == []
    w = {w["index"]: w for w in json.loads((out / "summary.json").read_text())["worst_runs"]}[other["index"]]
    assert w["rerun"] is None and "not a folder of the campaign's" in w["note"], w


def test_sigterm_during_the_runs_says_terminated(tmp_path):
    """SIGTERM (a batch system's stop) while a campaign runs: "terminated", exit 143, as
    every command says it (the campaign said "interrupted", 130, the Ctrl-C words)."""
    import signal
    import subprocess
    import sys
    import time

    cfg = write_config(tmp_path / "cfg", ONE, runs=2000, seed=5)
    out = tmp_path / "o"
    proc = subprocess.Popen([sys.executable, "-m", "symgen.cli", "campaign", "--config", str(cfg), "--out", str(out),
                             "--workers", "0", "--no-figures", "--no-progress"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not (out / "campaign.json").exists() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)                       # the runs have begun once the folder is set up
    time.sleep(1.0)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143 and "terminated" in err and "Traceback" not in err, (proc.returncode, err)


def test_a_stop_before_the_folder_exists_names_no_parts_folder(tmp_path):
    """A Ctrl-C or SIGTERM while connecting to a scheduler said "finished batches are in
    OUT/parts" of a folder never made; the note is given once the campaign made it."""
    out = tmp_path / "out"
    assert cli._resume_note(out, "; ", "") == ""
    (out / "parts").mkdir(parents=True)
    assert cli._resume_note(out, "; ", "") == f"; finished batches are in {out / 'parts'}: run the same command again to resume"


def test_a_second_campaign_into_a_running_ones_folder_is_refused(tmp_path, capsys):
    """Two clients on one --out (a job started twice, a resume while the first still runs)
    both computed every run. The first holds campaign.lock (flock) while it runs: the
    second is one line naming the holder, exit 2, and writes nothing (its other --runs is
    not recorded); once the holder is gone (here killed: the kernel drops its lock), the
    same command resumes."""
    import signal
    import subprocess
    import sys
    import time

    cfg = write_config(tmp_path / "cfg", ONE, runs=2)
    out = tmp_path / "o"
    args = ["--config", str(cfg), "--out", str(out), "--workers", "0", "--no-figures"]
    assert _cli(args) == 0
    capsys.readouterr()
    manifest = (out / "campaign.json").read_bytes()
    config = (out / "config.toml").stat().st_mtime_ns
    holder = subprocess.Popen([sys.executable, "-c", "import fcntl, os, sys, time\n"
                               "fd = os.open(sys.argv[1], os.O_RDWR)\n"
                               "fcntl.flock(fd, fcntl.LOCK_EX)\n"
                               "os.write(fd, b'host h, pid 1234\\n')\n"
                               "print('held', flush=True)\n"
                               "time.sleep(300)\n", str(out / "campaign.lock")],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        assert _cli(args + ["--runs", "3"]) == 2
        err = _one_line(capsys)
        assert "another symgen campaign is running into this folder (host h, pid 1234)" in err, err
        assert (out / "campaign.json").read_bytes() == manifest
        assert (out / "config.toml").stat().st_mtime_ns == config
        assert rows(out / "runs.parquet")["index"] == [0, 1]
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait(timeout=60)
    t0 = time.monotonic()
    assert _cli(args + ["--runs", "3"]) == 0, capsys.readouterr().err
    assert time.monotonic() - t0 < 120
    assert rows(out / "runs.parquet")["index"] == [0, 1, 2]


def test_a_refused_folder_gets_no_lock_file_and_a_lone_lock_file_is_no_users_file(tmp_path, capsys):
    cfg = write_config(tmp_path / "cfg", ONE, runs=2)
    # a user's file; a campaign.lock that is a link, or a user's file of that name: refused,
    # no lock file added, never written through
    notes = tmp_path / "notes.txt"
    notes.write_text("my notes\n")
    for what, name in (("user", "notes.txt"), ("link", "campaign.lock"), ("file", "campaign.lock")):
        folder = tmp_path / what
        folder.mkdir()
        if what == "link":
            (folder / name).symlink_to(notes)
        else:
            (folder / name).write_text("mine\n")
        assert _cli(["--config", str(cfg), "--out", str(folder), "--workers", "0"]) == 2
        assert "not empty" in _one_line(capsys)
        assert notes.read_text() == "my notes\n" and sorted(p.name for p in folder.iterdir()) == [name]
    assert (tmp_path / "file" / "campaign.lock").read_text() == "mine\n"
    empty = tmp_path / "e"
    empty.mkdir()
    (empty / "campaign.lock").write_text("host h, pid 1\n")   # a start that wrote nothing else
    assert _cli(["--config", str(cfg), "--out", str(empty), "--workers", "0", "--no-figures"]) == 0
    assert rows(empty / "runs.parquet")["index"] == [0, 1]


@pytest.mark.parametrize("name", ["summary.json", "runs.parquet"])
def test_a_fifo_where_the_campaign_keeps_a_file_is_refused_first(tmp_path, name):
    """A FIFO named summary.json in a campaign's --out: the campaign read it (the previous
    figures) with a plain open after its runs and blocked for good. Refused before any run,
    one line naming it, exit 2, the folder as it was."""
    import os

    from _helpers import folder_state, symgen_subprocess

    cfg = write_config(tmp_path / "cfg", ONE, runs=2)
    out = tmp_path / "o"
    args = ["--config", str(cfg), "--out", str(out), "--workers", "0", "--no-figures", "--no-progress"]
    assert _cli(args) == 0
    (out / name).unlink()
    os.mkfifo(out / name)
    before = folder_state(out)
    res = symgen_subprocess(["campaign", *args, "--runs", "3"])
    err = res.stderr.strip().splitlines()
    assert res.returncode == 2 and len(err) == 1, res.stderr
    assert err[0].startswith(f"symgen campaign: --out {out}: {out / name} is not a regular file (a named pipe"), err
    assert folder_state(out) == before


def test_a_campaign_folder_of_a_non_utf8_name_runs_and_resumes(tmp_path, capsys):
    """A re-audit: `--out $'cnu\\xff'` ran every run, then raised pyarrow's UnicodeEncodeError
    (a traceback) reading its part files back, and again on every rerun. The parts are read by
    Python and parsed from memory (store.read_part)."""
    import os

    from symgen.cli import main   # as the command runs: its output streams escape the name

    cfg = write_config(tmp_path / "cfg", ONE, runs=2)
    out = tmp_path / os.fsdecode(b"cnu\xff")
    args = ["campaign", "--config", str(cfg), "--out", str(out), "--workers", "0", "--no-figures"]
    assert main(args) == 0, capsys.readouterr().err
    assert rows(out / "runs.parquet")["index"] == [0, 1]
    assert main(args + ["--runs", "3"]) == 0, capsys.readouterr().err
    assert rows(out / "runs.parquet")["index"] == [0, 1, 2]
