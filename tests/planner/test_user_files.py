"""The user's files around a run folder, as an audit found them overwritten or half-written:
`simulate` replaced a user's replay.csv; `plan`, `optimize` and `simulate` wrote through a
symbolic link in a run folder onto a file elsewhere; `plan --animate` replaced a user's
animation.gif; an interrupted or failed write left a half-written trajectory.csv (which the
next run then refused as the user's); Ctrl-C and a full disk were tracebacks. Every output
is now written whole or not at all (symgen.fileio)."""
from __future__ import annotations

import contextlib
import errno
import os
from pathlib import Path

import pytest

from symgen import fileio
from symgen.cli import main


def _plan(out: Path, *extra) -> int:
    return main(["plan", "--scenario", "paper-4.2", "--out", str(out), "--no-figures", *extra])


def test_atomic_open_keeps_the_old_file_and_replaces_a_link_not_its_target(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("old\n")
    with pytest.raises(RuntimeError):
        with fileio.atomic_open(path, "w") as f:
            f.write("half")
            raise RuntimeError("interrupted")
    assert path.read_text() == "old\n" and sorted(p.name for p in tmp_path.iterdir()) == ["t.csv"]
    theirs = tmp_path / "elsewhere.csv"
    theirs.write_text("PRECIOUS\n")
    link = tmp_path / "link.csv"
    link.symlink_to(theirs)
    fileio.atomic_write_text(link, "new\n")
    assert theirs.read_text() == "PRECIOUS\n" and not link.is_symlink() and link.read_text() == "new\n"


def test_plan_replaces_a_link_in_its_run_folder_not_the_file_it_points_at(tmp_path, capsys):
    run = tmp_path / "run"
    assert _plan(run) == 0
    theirs = tmp_path / "precious.csv"
    theirs.write_text("PRECIOUS\n")
    (run / "trajectory.csv").unlink()
    (run / "trajectory.csv").symlink_to(theirs)
    assert _plan(run) == 0, capsys.readouterr().err
    assert theirs.read_text() == "PRECIOUS\n"
    assert not (run / "trajectory.csv").is_symlink() and (run / "trajectory.csv").read_text().startswith("t_s,")


def test_plan_animate_keeps_a_users_animation(tmp_path, capsys):
    talk = tmp_path / "talk"
    talk.mkdir()
    (talk / "animation.gif").write_text("my own animation\n")
    assert _plan(talk, "--animate", "animation.gif") == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "holds animation.gif, which no symgen run wrote there" in err, err
    assert (talk / "animation.gif").read_text() == "my own animation\n"
    assert sorted(p.name for p in talk.iterdir()) == ["animation.gif"]


def test_plan_animate_never_replaces_a_file_outside_its_run_folder(tmp_path, capsys):
    """--animate FILE outside --out (an absolute path, ../x.gif, a subfolder): an existing
    file there has no run folder to vouch for it, so it is refused, one line, unchanged and
    nothing run; a new file there is written."""
    mine = tmp_path / "mine.gif"
    mine.write_text("my own animation\n")
    run = tmp_path / "run"
    for given in (str(mine), "../mine.gif"):
        assert _plan(run, "--animate", given) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "is not directly in --out" in err, err
        assert mine.read_text() == "my own animation\n" and not run.exists()
    new = tmp_path / "new.gif"
    assert _plan(run, "--animate", str(new)) == 0, capsys.readouterr().err
    assert new.read_bytes()[:6] in (b"GIF89a", b"GIF87a")


def test_an_interrupted_plan_leaves_whole_files_and_one_line(tmp_path, capsys, monkeypatch):
    run = tmp_path / "run"
    assert _plan(run) == 0
    before = {p.name: p.read_bytes() for p in run.iterdir()}
    from symgen.planning import output

    real = output.atomic_open

    @contextlib.contextmanager
    def interrupted(path, mode="w"):   # Ctrl-C in the middle of the CSV
        with real(path, mode) as f:
            f.write("t_s,sta")
            raise KeyboardInterrupt
            yield f

    monkeypatch.setattr(output, "atomic_open", interrupted)
    rc = main(["plan", "--scenario", "paper-4.1", "--out", str(run), "--no-figures"])
    err = capsys.readouterr().err
    assert rc == 130 and err == "symgen plan: interrupted\n", err
    # the previous run's files whole, but its run log gone first: an interrupted write never
    # leaves a new table beside an old run log, which simulate would replay as this run's
    before.pop("runlog.npz")
    after = {p.name: p.read_bytes() for p in run.iterdir()}
    # the summary's record of the files it vouched for goes first too (symgen.fileio.forget_written)
    import json

    old_summary = json.loads(before.pop("summary.json"))
    old_summary.pop("files_sha256")
    assert json.loads(after.pop("summary.json")) == old_summary
    assert after == before
    monkeypatch.undo()
    assert _plan(run) == 0   # and the folder is still a run folder (its summary)


def test_a_plan_interrupted_after_its_new_table_is_not_refused_next_time(tmp_path, capsys, monkeypatch):
    """Ctrl-C after the new trajectory.csv was in place but before the new summary: the old
    summary's record (files_sha256) beside the new table would have made every later run
    take the table for one the user changed. The record goes before the first write."""
    from symgen.planning import cli as plan_cli

    run = tmp_path / "run"
    assert _plan(run) == 0

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(plan_cli, "write_summary", interrupted)
    assert main(["plan", "--scenario", "paper-4.1", "--out", str(run), "--no-figures"]) == 130
    capsys.readouterr()
    monkeypatch.undo()
    assert _plan(run) == 0, capsys.readouterr().err


def test_a_full_disk_is_one_line(tmp_path, capsys, monkeypatch):
    from symgen.planning import export_config

    def full(path, text):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(export_config, "atomic_write_text", full)
    rc = main(["export-config", "--scenario", "paper-4.1", "--out", str(tmp_path / "cfg.h")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "No space left on device" in err, err


def test_simulate_keeps_a_users_replay_files(tmp_path, capsys, monkeypatch):
    pytest.importorskip("mujoco")
    from symgen.replay import REPLAY_FILES, report

    run, results, sim = tmp_path / "run", tmp_path / "results", tmp_path / "sim"
    assert main(["plan", "--scenario", "paper-4.2", "--out", str(run), "--no-figures"]) == 0
    results.mkdir()
    (results / "replay.csv").write_text("my lab measurements\n")
    capsys.readouterr()
    assert main(["simulate", "--runlog", str(run), "--out", str(results), "--no-figures"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "holds replay.csv, which no symgen run wrote there" in err, err
    assert (results / "replay.csv").read_text() == "my lab measurements\n"
    assert main(["simulate", "--runlog", str(run), "--out", str(sim)]) == 0       # with its figures
    assert {p.name for p in sim.iterdir()} <= set(REPLAY_FILES) and len(list(sim.iterdir())) == len(REPLAY_FILES)
    assert main(["simulate", "--runlog", str(run), "--out", str(sim), "--no-figures"]) == 0   # its own folder

    def too_large(*a, **k):
        raise OSError(errno.EFBIG, os.strerror(errno.EFBIG))

    monkeypatch.setattr(report, "write_csv", too_large)
    capsys.readouterr()
    assert main(["simulate", "--runlog", str(run), "--out", str(sim), "--no-figures"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "File too large" in err and "Traceback" not in err, err


def test_a_ctrl_c_that_the_solver_swallows_is_still_an_interruption():
    """CasADi catches the KeyboardInterrupt raised in IPOPT's callbacks and returns a failed
    solve, which optimize wrote over the previous outputs as NLP_FAILED."""
    import signal

    from symgen.nlp.optimize import interruptible

    with pytest.raises(KeyboardInterrupt):
        with interruptible():
            try:                     # what CasADi does with it
                os.kill(os.getpid(), signal.SIGINT)
                for _ in range(1000):
                    pass
            except KeyboardInterrupt:
                pass
    with interruptible():            # no Ctrl-C: nothing raised, the handler restored
        pass
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_a_run_folder_never_pairs_this_runs_summary_with_an_older_runs_files(tmp_path, capsys):
    """plan --no-figures after a run with figures left the old figures; an NLP that failed
    before a trajectory left the previous run's run log, which simulate replayed as this
    run's. The folder of such a failed run stays a run folder (its summary)."""
    pytest.importorskip("matplotlib")
    run = tmp_path / "run"
    assert main(["plan", "--scenario", "paper-4.2", "--out", str(run)]) == 0
    assert (run / "joints.png").exists()
    assert _plan(run) == 0
    assert sorted(p.name for p in run.iterdir()) == ["runlog.npz", "summary.json", "trajectory.csv"]
    from symgen.planning.scenario import SCENARIOS_DIR

    far = tmp_path / "far.toml"
    far.write_text("\n".join('position = [5.0, 0.0, 0.9]' if l.startswith("position = ") else l
                             for l in (SCENARIOS_DIR / "paper-nlp-pose-base.toml").read_text().splitlines()) + "\n")
    assert main(["optimize", "--scenario", str(far), "--out", str(run), "--no-figures"]) != 0   # UNREACHABLE
    assert sorted(p.name for p in run.iterdir()) == ["summary.json"]
    from symgen import runlog

    with pytest.raises(runlog.RunLogError, match="made no trajectory .summary.json: status UNREACHABLE"):
        runlog.load(run)
    assert _plan(run) == 0   # still a symgen run folder
    capsys.readouterr()


def test_a_failed_build_names_its_cause():
    """On a full disk the build's one line named collect2's consequence, not ld's cause."""
    from symgen.cbind.build import BuildError
    from symgen.planning.cli import _one_line

    e = BuildError("compiling libx.so failed (exit status 1):\ncc -o x.so ...\n"
                   "/usr/bin/ld: final link failed: No space left on device\n"
                   "collect2: error: ld returned 1 exit status\n")
    assert "No space left on device" in str(_one_line(e))
    e = BuildError("compiling libx.so failed (exit status 1):\ncc ...\nx.c: In function 'f':\n"
                   "x.c:3:1: error: expected ';' before '}' token\n")
    assert "expected ';'" in str(_one_line(e))


def test_a_previous_runs_knots_and_animation_do_not_stay_beside_a_new_run(tmp_path, capsys):
    """optimize's knots.csv and --animate's animation.gif of a previous run stayed beside the
    next plan's files (the folder holds one run)."""
    import json

    run = tmp_path / "run"
    assert _plan(run) == 0
    (run / "knots.csv").write_text("t_s,theta_1_deg\n0.0,1.0\n")   # as a previous optimize left it
    (run / "animation.gif").write_bytes(b"GIF89a...")                  # as a previous --animate left it
    summary = json.loads((run / "summary.json").read_text())
    summary["files_sha256"].update({n: fileio.file_sha256(run / n) for n in ("knots.csv", "animation.gif")})
    (run / "summary.json").write_text(json.dumps(summary))             # and recorded, as that run did
    assert _plan(run) == 0
    assert sorted(p.name for p in run.iterdir()) == ["runlog.npz", "summary.json", "trajectory.csv"]
    fresh = tmp_path / "fresh"
    fresh.mkdir()
    (fresh / "knots.csv").write_text("the user's\n")   # in a folder no symgen run wrote: the user's
    assert _plan(fresh) == 2 and (fresh / "knots.csv").read_text() == "the user's\n"
    assert "holds knots.csv" in capsys.readouterr().err


@pytest.mark.parametrize("cc", ["--fast-math", "-fsingle-precision-constant", "@RSP"])
def test_value_unsafe_compiler_options_in_any_spelling_are_refused(tmp_path, monkeypatch, cc):
    from symgen.cbind import build

    rsp = tmp_path / "rsp"
    rsp.write_text("-O2 -ffast-math\n")
    monkeypatch.setenv("CC", f"{' '.join(build.find_compiler())} {cc.replace('@RSP', '@' + str(rsp))}")
    with pytest.raises(build.BuildError, match="changes the planner's floating-point results"):
        build.find_compiler()


def test_the_runtime_refuses_to_compile_with_fast_math(tmp_path):
    """However -ffast-math reaches the compiler (a firmware build, a response file), the
    runtime's internal.h stops it (__FAST_MATH__)."""
    import subprocess

    from symgen.cbind import build

    src = tmp_path / "t.c"
    src.write_text('#include "internal.h"\nint main(void) { return 0; }\n')
    cc = list(build.find_compiler())
    inc = [f"-I{build.RUNTIME_DIR / 'include'}", f"-I{build.RUNTIME_DIR / 'src'}"]
    ok = subprocess.run(cc + ["-std=c99", *inc, "-c", str(src), "-o", str(tmp_path / "t.o")], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    bad = subprocess.run(cc + ["-std=c99", "-ffast-math", *inc, "-c", str(src), "-o", str(tmp_path / "t.o")],
                         capture_output=True, text=True)
    assert bad.returncode != 0 and "need IEEE arithmetic" in bad.stderr, bad.stderr


def test_the_command_starts_without_the_heavy_imports():
    """`symgen` enters its Ctrl-C handler (symgen.cli.main) before numpy and CasADi load:
    importing symgen.cli loads neither (the package's names are imported on first use), so a
    Ctrl-C in the first fraction of a second is "interrupted", exit 130, not an import
    traceback (as it was in the 0.2 s numpy took)."""
    import subprocess
    import sys

    code = ("import sys, symgen.cli; heavy = [m for m in ('numpy', 'casadi', 'scipy') if m in sys.modules]; "
            "print(heavy); import symgen; symgen.load_robot; symgen.build; print(symgen.Robot.__name__)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and r.stdout.split("\n")[:2] == ["[]", "Robot"], r.stdout + r.stderr


def test_plan_animate_with_a_name_of_its_own_in_a_run_folder(tmp_path, capsys):
    """--animate NAME in a folder that holds a run: the run log vouches for the run's own
    files, not for any name, so a user's NAME there is refused (it was replaced); the
    summary.json of a run made with --animate NAME names it, so the same command again
    replaces it, and a later run without it removes it. A missing folder in FILE is one
    line before anything is planned."""
    run = tmp_path / "run"
    assert _plan(run) == 0
    (run / "notes.gif").write_text("USER\n")
    assert _plan(run, "--animate", "notes.gif") == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "holds notes.gif, which the symgen run there did not write" in err, err
    assert (run / "notes.gif").read_text() == "USER\n"
    assert _plan(run, "--animate", "talk.gif") == 0
    assert _plan(run, "--animate", "talk.gif") == 0, capsys.readouterr().err      # its own: replaced
    import json
    assert json.loads((run / "summary.json").read_text())["animation"] == "talk.gif"
    assert _plan(run) == 0
    assert not (run / "talk.gif").exists() and (run / "notes.gif").read_text() == "USER\n"
    capsys.readouterr()
    assert _plan(tmp_path / "run2", "--animate", str(tmp_path / "nodir" / "x.gif")) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "does not exist" in err and not (tmp_path / "run2").exists(), err


def test_a_rerun_keeps_a_run_file_the_user_changed(tmp_path, capsys):
    """A figure the user replaced with their own (an annotated joints.png) was deleted by the
    next `plan --no-figures` into the folder, and a table they edited replaced, though a
    run's own files may only be replaced while they are what the run wrote. The summary
    records each file's sha256 (files_sha256); a changed file is refused in one line and
    nothing is written; unchanged, the folder is rerun as before; a link is no user data."""
    pytest.importorskip("matplotlib")
    import json

    out = tmp_path / "run"
    assert main(["plan", "--scenario", "paper-4.2", "--out", str(out)]) == 0
    record = json.loads((out / "summary.json").read_text())["files_sha256"]
    assert {"trajectory.csv", "runlog.npz", "joints.png"} <= record.keys() and "summary.json" not in record
    assert all(fileio.file_sha256(out / n) == h for n, h in record.items())
    for name, content in (("joints.png", b"my annotated figure"), ("trajectory.csv", b"t_s\n0.0\n")):
        keep = (out / name).read_bytes()
        (out / name).write_bytes(content)
        before = {p.name: p.read_bytes() for p in out.iterdir()}
        capsys.readouterr()
        assert _plan(out) == 2                                    # --no-figures would remove joints.png
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and f"{name} changed since the symgen run that wrote it" in err, err
        assert {p.name: p.read_bytes() for p in out.iterdir()} == before
        (out / name).write_bytes(keep)                            # put back: symgen's again
    assert _plan(out) == 0
    assert not (out / "joints.png").exists()                      # the previous run's figure, removed
    assert json.loads((out / "summary.json").read_text())["files_sha256"].keys() == {"trajectory.csv", "runlog.npz"}
    # an animation of a name of the run's own (summary.json "animation"), edited: a rerun with
    # another name, or none, would remove it
    assert _plan(out, "--animate", "talk.gif") == 0
    with open(out / "talk.gif", "ab") as f:
        f.write(b"my frame")
    capsys.readouterr()
    for extra in (("--animate", "other.gif"), ()):
        assert _plan(out, *extra) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "talk.gif changed since the symgen run that wrote it" in err, err
        assert (out / "talk.gif").read_bytes().endswith(b"my frame") and not (out / "other.gif").exists()


def test_a_rerun_keeps_a_file_of_a_run_name_that_the_previous_run_did_not_write(tmp_path, capsys):
    """An audit: a figure the user saved into a `--no-figures` run's folder (joints.png), or
    a knots.csv of theirs beside a plan run, was overwritten by the next run with figures
    (or removed by the next plan), exit 0: the previous run's record (files_sha256) lists
    every file it wrote, so a run-named file it does not list is the user's. One line,
    nothing written; moved away, the folder reruns."""
    pytest.importorskip("matplotlib")
    out = tmp_path / "run"
    assert _plan(out) == 0
    for name, content in (("joints.png", b"my own figure"), ("knots.csv", b"t_s\n0.0\n")):
        (out / name).write_bytes(content)
        before = {p.name: p.read_bytes() for p in out.iterdir()}
        for extra in ((), ("--no-figures",)):
            capsys.readouterr()
            assert main(["plan", "--scenario", "paper-4.2", "--out", str(out), *extra]) == 2
            err = capsys.readouterr().err
            assert err.count("\n") == 1 and f"holds {name}, which the symgen run there did not write" in err, err
            assert "summary.json does not name it" in err and "Traceback" not in err, err
            assert {p.name: p.read_bytes() for p in out.iterdir()} == before
        (out / name).unlink()
    assert main(["plan", "--scenario", "paper-4.2", "--out", str(out)]) == 0
    assert (out / "joints.png").read_bytes().startswith(b"\x89PNG")


def test_animate_given_as_a_path_into_the_run_folder_reruns(tmp_path, capsys):
    """A re-audit: the record check took `--animate ./clip.gif` (or an absolute path into
    --out) for another file than the record's clip.gif and refused every rerun."""
    out = tmp_path / "run"
    for name in ("./clip.gif", str(out / "clip.gif")):
        assert _plan(out, "--animate", name) == 0, capsys.readouterr().err
    with open(out / "clip.gif", "ab") as f:
        f.write(b"my frame")
    capsys.readouterr()
    assert _plan(out, "--animate", "./clip.gif") == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "./clip.gif changed since the symgen run that wrote it" in err, err


def test_optimize_replaces_a_previous_plans_own_named_animation(tmp_path, capsys):
    """A re-audit: optimize into a folder of `plan --animate clip.gif` kept clip.gif beside
    its own run (whose summary names no animation), and the next `plan --animate clip.gif`
    was refused as if the user had put it there. Here an unreachable NLP (refused before it
    solves: it writes its summary only)."""
    from symgen.planning.scenario import SCENARIOS_DIR

    out = tmp_path / "run"
    assert _plan(out, "--animate", "clip.gif") == 0
    text = (SCENARIOS_DIR / "paper-nlp-pose-base.toml").read_text()
    assert text.count("position = [1.51068, 0.05634, 0.71712]") == 1
    far = tmp_path / "far.toml"
    far.write_text(text.replace("position = [1.51068, 0.05634, 0.71712]", "position = [5.0, 0.0, 0.0]"))
    assert main(["optimize", "--scenario", str(far), "--out", str(out), "--no-figures"]) == 1
    assert sorted(p.name for p in out.iterdir()) == ["summary.json"]
    assert _plan(out, "--animate", "clip.gif") == 0, capsys.readouterr().err


def test_a_replay_rerun_keeps_a_replay_file_the_previous_replay_did_not_write(tmp_path, capsys):
    pytest.importorskip("mujoco")
    pytest.importorskip("matplotlib")
    run, sim = tmp_path / "run", tmp_path / "sim"
    assert _plan(run) == 0
    assert main(["simulate", "--runlog", str(run), "--out", str(sim), "--no-figures"]) == 0
    (sim / "replay_joints.png").write_bytes(b"my own figure")
    capsys.readouterr()
    assert main(["simulate", "--runlog", str(run), "--out", str(sim)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "holds replay_joints.png, which the symgen run there did not write" in err, err
    assert "replay_summary.json does not name it" in err, err
    assert (sim / "replay_joints.png").read_bytes() == b"my own figure"


def test_a_replay_rerun_keeps_a_replay_file_the_user_changed(tmp_path, capsys):
    pytest.importorskip("mujoco")
    import json

    run, sim = tmp_path / "run", tmp_path / "sim"
    assert _plan(run) == 0
    assert main(["simulate", "--runlog", str(run), "--out", str(sim), "--no-figures"]) == 0
    assert "replay.csv" in json.loads((sim / "replay_summary.json").read_text())["files_sha256"]
    (sim / "replay.csv").write_text("my lab measurements\n")
    capsys.readouterr()
    assert main(["simulate", "--runlog", str(run), "--out", str(sim), "--no-figures"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "replay.csv changed since" in err and "replay_summary.json records" in err, err
    assert (sim / "replay.csv").read_text() == "my lab measurements\n"


def test_an_interrupted_rerun_leaves_no_earlier_figures_nor_an_orphaned_animation(tmp_path, capsys, monkeypatch):
    """A re-audit: an interrupted `simulate` rerun left the previous replay's figures beside
    its new table (plan removes its own first); an interrupted `plan` rerun whose new summary
    no longer named the previous run's own-named animation left that file for good (no run
    removed it, and `--animate` of that name was refused as the user's). Both go before the
    first write now."""
    pytest.importorskip("matplotlib")
    pytest.importorskip("mujoco")
    from symgen.planning import cli as plan_cli
    from symgen.replay import REPLAY_FIGURES, report

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    run = tmp_path / "run"
    assert _plan(run, "--animate", "mine.gif") == 0
    with monkeypatch.context() as m:
        m.setattr(plan_cli, "write_summary", interrupted)
        assert _plan(run) == 130
    assert not (run / "mine.gif").exists()
    assert _plan(run, "--animate", "mine.gif") == 0, capsys.readouterr().err
    sim = tmp_path / "sim"
    assert main(["simulate", "--runlog", str(run), "--out", str(sim)]) == 0
    assert all((sim / f).exists() for f in REPLAY_FIGURES)
    with monkeypatch.context() as m:
        m.setattr(report, "write_summary", interrupted)
        assert main(["simulate", "--runlog", str(run), "--out", str(sim)]) == 130
    assert not any((sim / f).exists() for f in REPLAY_FIGURES)
    assert main(["simulate", "--runlog", str(run), "--out", str(sim), "--no-figures"]) == 0, capsys.readouterr().err


def test_a_second_run_into_a_folder_waits_for_the_first_ones_writes(tmp_path):
    """Two runs into one folder at once (a Makefile's parallel jobs) wrote their files
    interleaved: in 1 of 6 races a re-audit found one scenario's trajectory.csv beside the
    other's summary.json and run log. A run holds flock(2) on the folder while it writes
    (symgen.fileio.writing_into): here a holder has it, and `plan` (about 2 s of work) writes
    nothing until the holder lets go, then its whole run."""
    import subprocess
    import sys
    import time

    run = tmp_path / "run"
    run.mkdir()
    holder = subprocess.Popen([sys.executable, "-c", "import fcntl, os, sys, time\n"
                               "fd = os.open(sys.argv[1], os.O_RDONLY)\n"
                               "fcntl.flock(fd, fcntl.LOCK_EX)\n"
                               "print('held', flush=True)\n"
                               "sys.stdin.readline()\n", str(run)],
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        plan = subprocess.Popen([sys.executable, "-m", "symgen", "plan", "--scenario", "paper-4.2", "--out", str(run),
                                 "--no-figures"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(12.0)   # the plan itself takes about 2 s
        assert plan.poll() is None and list(run.iterdir()) == [], (plan.poll(), list(run.iterdir()))
    finally:
        holder.stdin.write("\n")
        holder.stdin.flush()
        holder.wait(timeout=60)
    out, err = plan.communicate(timeout=300)
    assert plan.returncode == 0, err
    assert sorted(p.name for p in run.iterdir()) == ["runlog.npz", "summary.json", "trajectory.csv"]


def test_a_fifo_under_a_name_plan_reads_back_is_refused_at_once(tmp_path):
    """A FIFO named summary.json in --out: plan read it (the previous run's animation name)
    with a plain open and blocked for good. One line naming it, exit 2, the folder as it was."""
    from _helpers import folder_state, symgen_subprocess

    out = tmp_path / "f"
    out.mkdir()
    os.mkfifo(out / "summary.json")
    before = folder_state(out)
    res = symgen_subprocess(["plan", "--scenario", "paper-4.1", "--out", out, "--no-figures"])
    err = res.stderr.strip().splitlines()
    assert res.returncode == 2 and len(err) == 1, res.stderr
    assert err[0].startswith(f"symgen plan: {out / 'summary.json'}: is not a regular file (a named pipe"), err
    assert folder_state(out) == before


def test_a_rerun_removes_the_temporary_files_a_killed_run_left(tmp_path, capsys):
    """A SIGKILL during a write left .trajectory.csv-XXXXXXXX.tmp (or a partial run log's)
    in the folder, and no rerun removed it. The next run removes those of the names it
    writes (it holds the folder's lock: no live write fills them); a user's file of a
    similar name stays."""
    out = tmp_path / "run"
    out.mkdir()
    stale = [out / ".trajectory.csv-0123abcd.tmp", out / ".runlog.npz-deadbeef.tmp"]
    kept = [out / ".trajectory.csv-0123abcd.tmp.bak", out / ".trajectory.csv-0123ABCD.tmp",
            out / ".trajectory.csv-0123abc.tmp", out / ".notes.txt-0123abcd.tmp"]
    for p in stale + kept:
        p.write_text("partial\n")
    assert _plan(out) == 0
    capsys.readouterr()
    assert not any(p.exists() for p in stale) and all(p.read_text() == "partial\n" for p in kept)


@pytest.mark.parametrize("fifo", ["notes.h", "xu2008_model.c", "missing:xu2008_dls.c"])
def test_a_fifo_in_the_generated_dir_is_named_not_waited_on(tmp_path, fifo):
    """A re-audit: a FIFO named *.h in a --generated-dir folder hung plan (the build's cache
    key reads every header there), and one in place of a generated .c file was skipped, so
    the library lacked the model ("defines no symbol 'xu2008_model'"). Both are one line
    naming the file, exit 2."""
    from _helpers import symgen_subprocess

    gen = tmp_path / "g"
    assert symgen_subprocess(["generate", "xu2008", "--out", gen], timeout=300).returncode == 0
    missing = fifo.startswith("missing:")
    fifo = fifo.partition(":")[2] or fifo
    if (gen / fifo).exists():
        (gen / fifo).unlink()
    if not missing:   # (a re-audit: a listed source deleted built a library without it too)
        os.mkfifo(gen / fifo)
    res = symgen_subprocess(["plan", "--scenario", "paper-4.1", "--backend", "c", "--generated-dir", gen,
                             "--out", tmp_path / "run", "--no-figures"], timeout=300)
    err = res.stderr.strip().splitlines()
    assert res.returncode == 2 and len(err) == 1, res.stderr
    why = "missing, though the folder's manifest.json lists it" if missing else "is not a regular file"
    assert f"{gen / fifo}: {why}" in err[0], err


def test_a_path_with_a_newline_is_quoted_in_every_one_line_message(tmp_path, capsys):
    """An --out path holding a newline broke refusals and the "wrote ..." line into two
    lines (a re-audit; entry names were quoted already). Paths that are not printable are
    shown quoted (symgen.errors.shown)."""
    from symgen.errors import InputFileError, OutputPathError

    odd = tmp_path / "a\nb"
    assert OutputPathError("--out", odd, "why").lines() == [f"--out {str(odd)!r}: why"]
    assert InputFileError(str(odd), [("field", "why")]).lines() == [f"{str(odd)!r}: field: why"]
    assert _plan(odd / "run") == 0
    out = capsys.readouterr().out.splitlines()
    assert out[-1].startswith(f"wrote {str(odd / 'run' / 'trajectory.csv')!r}, "), out[-1]
    (odd / "run" / "trajectory.csv").write_text("mine\n")     # the user's edit: refused, one line
    assert _plan(odd / "run") == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and repr(str(odd / "run")) in err, err
