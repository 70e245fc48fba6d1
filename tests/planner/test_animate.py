"""`symgen plan --animate` (symgen/animate.py): a valid GIF with one frame per sampled state,
frames that change as the robot moves, the base box with the base's mass and moments; a bad
format or a missing writer is one line before planning, nothing written."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from PIL import Image, ImageChops

from symgen import animate
from symgen.cli import main
from symgen.fileio import holding
from symgen.planning.backends import run as run_backend
from symgen.planning.scenario import load_scenario

pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def run41():
    sc = load_scenario("paper-4.1")
    return sc, run_backend(sc, "python")


def test_gif_has_the_frames_and_they_move(tmp_path, run41):
    sc, log = run41
    path = animate.write_animation(tmp_path / "a.gif", sc, log, frames=8, dpi=50)
    im = Image.open(path)
    assert im.format == "GIF" and im.n_frames == 8
    frames = []
    for i in (0, im.n_frames - 1):
        im.seek(i)
        frames.append(im.convert("RGB"))
    assert ImageChops.difference(*frames).getbbox() is not None   # the arm moved between first and last
    # it plays at the documented rate (docs/output.md: 12.5 frames/s, 80 ms a frame): an audit
    # found 15/s stored as 60 ms (a GIF's delays are in hundredths of a second)
    durations = []
    for i in range(im.n_frames):
        im.seek(i)
        durations.append(im.info["duration"])
    assert durations == [1000 / animate.FPS] * 8 == [80] * 8, durations
    assert [p.name for p in tmp_path.iterdir()] == ["a.gif"]       # no temporary file left


def test_the_animation_is_written_whole_and_never_through_a_link(tmp_path, run41):
    """The animation went through a fixed temporary name (.a.tmp.gif): a symbolic link there
    (an audit's, to a user's file elsewhere) was written through, the user's file became the
    GIF and a.gif the link. It goes through fileio.atomic_path now (a new file, O_EXCL and
    O_NOFOLLOW, random name): the user's file and the link stay; a temporary file a killed
    write left is removed."""
    sc, log = run41
    mine = tmp_path / "mine.txt"
    mine.write_text("precious\n")
    (tmp_path / ".a.tmp.gif").symlink_to(mine)
    stale = tmp_path / ".a.gif-0123abcd.tmp.gif"
    stale.write_bytes(b"GIF89a half")
    with holding(tmp_path, os.open(tmp_path, os.O_RDONLY)):   # as plan holds its folder
        path = animate.write_animation(tmp_path / "a.gif", sc, log, frames=4, dpi=40)
    assert mine.read_text() == "precious\n" and (tmp_path / ".a.tmp.gif").is_symlink()
    assert not path.is_symlink() and Image.open(path).format == "GIF"
    assert not stale.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == [".a.tmp.gif", "a.gif", "mine.txt"]


def test_frame_rows_cover_the_run():
    rows = animate.frame_indices(2000, 60)
    assert rows[0] == 0 and rows[-1] == 2000 and len(rows) == 60 and np.all(np.diff(rows) > 0)
    assert list(animate.frame_indices(3, 60)) == [0, 1, 2, 3]


def test_base_box_has_the_base_moments(run41):
    sc, _ = run41
    half, axes = animate.base_box_half_sizes(sc.robot.base.inertia, sc.robot.base.mass)
    a, b, c = 2 * half
    m = sc.robot.base.mass
    box = axes @ np.diag([m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12]) @ axes.T
    np.testing.assert_allclose(box, sc.robot.base.inertia, atol=1e-9)


def test_plan_animate_writes_the_gif_beside_the_run(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["plan", "--scenario", "paper-4.2", "--out", str(out), "--no-figures", "--animate"]) == 0
    assert str(out / "animation.gif") in capsys.readouterr().out
    im = Image.open(out / "animation.gif")
    assert im.format == "GIF" and im.n_frames == 60


def test_a_failing_mp4_writer_is_one_line_and_no_animation_is_named(tmp_path, capsys, monkeypatch):
    """A re-audit: an ffmpeg that fails (a build without the codec; here a stand-in that answers
    -version and exits 1) gave matplotlib's traceback, and summary.json named an a.mp4 that
    was not there. One line, exit 2, no animation, no temporary file left."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    fake = bin_dir / "ffmpeg"
    fake.write_text('#!/bin/sh\nif [ "$1" = "-version" ]; then echo "ffmpeg version 0"; exit 0; fi\n'
                    'cat > /dev/null; exit 1\n')
    fake.chmod(0o755)
    monkeypatch.setenv("PATH", f"{bin_dir}{os.pathsep}{os.environ['PATH']}")
    out = tmp_path / "run"
    assert main(["plan", "--scenario", "paper-4.2", "--out", str(out), "--no-figures", "--animate"]) == 0
    capsys.readouterr()
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert main(["plan", "--scenario", "paper-4.2", "--out", str(out), "--no-figures", "--animate", "a.mp4"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0], err
    assert err[0].startswith(f"symgen plan: --animate a.mp4: {out / 'a.mp4'}: the FFMpegWriter writer failed"), err
    # rendered before the folder is touched: the previous run (its animation too) is whole
    # (a second re-audit: the previous run log and animation were gone)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


@pytest.mark.parametrize("name, why", [("a.avi", "unknown format '.avi'"), ("a", "unknown format '(none)'")])
def test_bad_format_is_one_line_before_planning(tmp_path, capsys, name, why):
    out = tmp_path / "run"
    assert main(["plan", "--scenario", "paper-4.2", "--out", str(out), "--no-figures", "--animate", name]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"symgen plan: --animate {out / name}: {why} (known: .gif, .mp4)"]
    assert not out.exists()


def test_mp4_without_ffmpeg_is_one_line(tmp_path, capsys, monkeypatch):
    from matplotlib import animation

    monkeypatch.setattr(animation.writers, "is_available", lambda name: name != "ffmpeg")
    out = tmp_path / "run"
    assert main(["plan", "--scenario", "paper-4.2", "--out", str(out), "--no-figures", "--animate", "a.mp4"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "ffmpeg writer is not installed" in err[0] and not out.exists()


def test_skeleton_of_a_chain_and_of_a_tree():
    from types import SimpleNamespace as NS

    # a serial arm (no tree): r_0 -> p_1 -> p_2 -> p_3 -> p_e
    assert animate.skeleton(NS(), 3, 1) == [(0, 1), (1, 2), (2, 3), (3, 4)]
    # two arms on the base (links 0-1 and 2-3), an end effector on each: points [r_0, p_1..p_4, pe_1, pe_2]
    tree = NS(tree=NS(parents=[-1, 0, -1, 2]), end_effector_frames=(NS(link=1), NS(link=3)))
    assert animate.skeleton(tree, 4, 2) == [(0, 1), (1, 2), (0, 3), (3, 4), (2, 5), (4, 6)]


def test_end_effector_points_of_every_layout():
    rows, k = 5, 2
    p = np.arange(rows * 3 * k, dtype=float).reshape(rows, 3, k)
    stacked = p.transpose(0, 2, 1).reshape(rows, 3 * k)        # [p_1; p_2] per row
    np.testing.assert_array_equal(animate._points(stacked, rows, k), p)
    np.testing.assert_array_equal(animate._points(p, rows, k), p)
    np.testing.assert_array_equal(animate._points(p[:, :, 0], rows, 1)[:, :, 0], p[:, :, 0])


@pytest.mark.parametrize("backend", ["python", "c"])
def test_two_end_effectors_animate_with_both_paths_and_targets(tmp_path, backend, monkeypatch):
    """The dual-arm robot (k = 2): the animation draws each tool's target (the scenario's
    targets, not only the first tool's) and its desired path (the run log's p_d_ee)."""
    from mpl_toolkits.mplot3d import Axes3D

    root = Path(__file__).resolve().parents[2]
    text = (root / "symgen" / "scenarios" / "dualarm-dual-pose.toml").read_text()
    scen = tmp_path / "da.toml"
    scen.write_text(text.replace("t_f = 20.0", "t_f = 10.0").replace("dt = 0.01", "dt = 0.05"))
    sc = load_scenario(scen)
    log = run_backend(sc, backend)
    scattered, plotted = [], []
    scatter, plot = Axes3D.scatter, Axes3D.plot

    def spy_scatter(self, *args, **kwargs):
        scattered.append(np.array(args[:3], dtype=float))
        return scatter(self, *args, **kwargs)

    def spy_plot(self, *args, **kwargs):
        if kwargs.get("ls") == "--":
            plotted.append(np.array(args[:3], dtype=float))
        return plot(self, *args, **kwargs)

    monkeypatch.setattr(Axes3D, "scatter", spy_scatter)
    monkeypatch.setattr(Axes3D, "plot", spy_plot)
    path = animate.write_animation(tmp_path / "da.gif", sc, log, frames=4, dpi=40)
    assert Image.open(path).n_frames == 4
    p_t, _ = sc.targets()
    assert len(scattered) == 1 and np.allclose(scattered[0].T, np.asarray(p_t).reshape(2, 3))
    assert len(plotted) == 2   # one desired path per tool, each the log's
    for e in range(2):
        assert np.allclose(plotted[e].T, np.asarray(log["p_d_ee"])[:, e])
