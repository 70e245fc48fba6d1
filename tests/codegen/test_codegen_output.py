"""`symgen generate --out DIR` is safe with the user's files (symgen/codegen/output.py): it
writes only into a new or empty folder or over its own previous output, never changes,
moves or removes a file it did not write, and refuses everything else in one line with
nothing written or moved."""
from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from symgen.cli import main
from symgen.codegen import output
from symgen.codegen.generator import GeneratedFile
from symgen.errors import OutputPathError

ROOT = Path(__file__).resolve().parents[2]
USER_FILES = {"main.c": "int main(void) { return 0; }\n", "notes.txt": "my notes\n"}


def _files(tag: str, names=("arm_model.c", "arm_model.h", "README.md")) -> list[GeneratedFile]:
    """A generated folder's files as generate() returns them: texts and a manifest of their hashes."""
    files = [GeneratedFile(n, f"/* {n} {tag} */\n") for n in names]
    manifest = {"generator": "symgen", "files": {f.name: hashlib.sha256(f.text.encode()).hexdigest() for f in files}}
    return files + [GeneratedFile("manifest.json", json.dumps(manifest, indent=2) + "\n")]


def _snapshot(folder: Path) -> dict:
    """Every entry below `folder` (hidden ones too) with its bytes and mtime."""
    return {str(p.relative_to(folder)): (p.read_bytes() if p.is_file() else None, p.stat().st_mtime_ns)
            for p in sorted(folder.rglob("*"))}


def _user_folder(path: Path) -> Path:
    path.mkdir(parents=True, exist_ok=True)
    for name, text in USER_FILES.items():
        (path / name).write_text(text)
    return path


def _contents(folder: Path) -> dict[str, str]:
    return {p.name: p.read_text() for p in folder.iterdir() if p.is_file()}


def _generate_cli(*args, cwd=ROOT):
    r = subprocess.run([sys.executable, "-m", "symgen", "generate", *map(str, args)], capture_output=True,
                       text=True, cwd=cwd, env={**os.environ, "PYTHONPATH": str(ROOT)}, timeout=300)
    return r.returncode, r.stderr.strip().splitlines(), r.stdout


# ----------------------------------------------------------------- refused: nothing written or moved


def test_generate_into_a_users_folder_leaves_main_c_and_notes_intact(tmp_path):
    fw = _user_folder(tmp_path / "firmware")
    before, around = _snapshot(fw), sorted(p.name for p in tmp_path.iterdir())
    rc, err, out = _generate_cli("xu2008", "--out", fw)
    assert rc == 1 and out == "" and len(err) == 1, err
    assert err[0] == (f"symgen generate: --out {fw}: folder is not empty (it holds main.c, notes.txt) and "
                      "holds no symgen manifest.json "
                      "(symgen writes only into a new or empty folder, or over its own previous output); "
                      "choose another folder"), err
    assert _snapshot(fw) == before and sorted(p.name for p in tmp_path.iterdir()) == around


def test_out_dot_in_a_users_folder_is_refused(tmp_path):
    fw = _user_folder(tmp_path / "firmware")
    before = _snapshot(tmp_path)
    rc, err, _ = _generate_cli(ROOT / "symgen" / "robots" / "xu2008.toml", "--out", ".", cwd=fw)
    assert rc == 1 and len(err) == 1 and err[0].startswith("symgen generate: --out .: folder is not empty"), err
    assert _snapshot(tmp_path) == before


def test_out_file_is_refused_and_not_moved(tmp_path):
    target = tmp_path / "notes.txt"
    target.write_text("my notes\n")
    before = _snapshot(tmp_path)
    rc, err, _ = _generate_cli("xu2008", "--out", target)
    assert rc == 1 and err == [f"symgen generate: --out {target}: is a file, not a folder"], err
    assert _snapshot(tmp_path) == before  # no hidden copy beside it either


def test_out_under_a_file_is_refused(tmp_path):
    blocker = tmp_path / "notes.txt"
    blocker.write_text("my notes\n")
    before = _snapshot(tmp_path)
    rc, err, _ = _generate_cli("xu2008", "--out", blocker / "gen" / "xu2008")
    assert rc == 1 and err == [f"symgen generate: --out {blocker / 'gen' / 'xu2008'}: {blocker} is a file, "
                               "not a folder"], err
    assert _snapshot(tmp_path) == before


def test_out_in_a_folder_that_cannot_be_written(tmp_path):
    # /proc/sys refuses new entries even to root (os.access reports it, mkdir would fail)
    rc, err, _ = _generate_cli("xu2008", "--out", "/proc/sys/symgen-out")
    assert rc == 1 and err == ["symgen generate: --out /proc/sys/symgen-out: folder /proc/sys is not writable"], err


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_out_read_only_folders(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        with pytest.raises(OutputPathError, match="is not writable"):
            output.write_folder(_files("a"), ro / "gen")
        with pytest.raises(OutputPathError, match="folder is not writable"):
            output.write_folder(_files("a"), ro)
        assert list(ro.iterdir()) == []
    finally:
        ro.chmod(0o755)


def test_not_writable_is_reported_in_one_line(tmp_path, monkeypatch, capsys):
    """The same refusal in-process (the check asks os.access, which root passes otherwise)."""
    out = tmp_path / "gen"
    real = os.access
    monkeypatch.setattr(output.os, "access", lambda p, mode: False if Path(p) == tmp_path else real(p, mode))
    assert main(["generate", "xu2008", "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"symgen generate: --out {out}: folder {tmp_path} is not writable"]
    assert list(tmp_path.iterdir()) == []


def test_broken_symlink_and_foreign_manifest_are_refused(tmp_path):
    link = tmp_path / "gen"
    link.symlink_to(tmp_path / "nowhere")
    with pytest.raises(OutputPathError, match="broken symbolic link"):
        output.write_folder(_files("a"), link)
    foreign = _user_folder(tmp_path / "web")
    (foreign / "manifest.json").write_text('{"name": "my-web-app", "files": {}}\n')
    before = _snapshot(foreign)
    with pytest.raises(OutputPathError, match="holds a manifest.json that symgen did not write"):
        output.write_folder(_files("a"), foreign)
    assert _snapshot(foreign) == before


def test_manifest_naming_paths_outside_the_folder_is_not_symgens(tmp_path):
    out = tmp_path / "gen"
    output.write_folder(_files("a"), out)
    m = json.loads((out / "manifest.json").read_text())
    m["files"]["../notes.txt"] = "0" * 64
    (out / "manifest.json").write_text(json.dumps(m))
    with pytest.raises(OutputPathError, match="did not write"):
        output.write_folder(_files("b"), out)


# ----------------------------------------------------------------- written


def test_new_folder_and_parents_are_created(tmp_path):
    out = tmp_path / "a" / "b" / "gen"
    files = _files("a")
    written = output.write_folder(files, out)
    assert _contents(out) == {f.name: f.text for f in files}
    assert written[-1].name == "manifest.json" and sorted(p.name for p in tmp_path.iterdir()) == ["a"]
    assert [p.name for p in (tmp_path / "a" / "b").iterdir()] == ["gen"]  # no staging folder left


def test_empty_folder_and_empty_dot(tmp_path):
    out = tmp_path / "gen"
    out.mkdir()
    output.write_folder(_files("a"), out)
    assert _contents(out) == {f.name: f.text for f in _files("a")}
    empty = tmp_path / "fw"
    empty.mkdir()
    rc, err, stdout = _generate_cli("xu2008", "--out", ".", cwd=empty)
    assert rc == 0, err
    m = json.loads((empty / "manifest.json").read_text())
    assert sorted(p.name for p in empty.iterdir()) == sorted([*m["files"], "manifest.json"])


def test_regenerate_keeps_the_users_files_beside_the_output(tmp_path):
    """The firmware case: the user's files next to a previous output survive a regeneration,
    and the symgen files are the new ones."""
    out = tmp_path / "gen"
    output.write_folder(_files("a"), out)
    _user_folder(out)
    (out / "src").mkdir()
    (out / "src" / "app.c").write_text("void app(void) {}\n")
    output.write_folder(_files("b"), out)
    got = _contents(out)
    assert {k: got[k] for k in USER_FILES} == USER_FILES and (out / "src" / "app.c").exists()
    assert {k: v for k, v in got.items() if k not in USER_FILES} == {f.name: f.text for f in _files("b")}
    assert not [p for p in out.iterdir() if p.name.startswith(".")]


def test_regenerate_with_the_cli_keeps_main_c_and_notes(tmp_path):
    out = tmp_path / "gen"
    assert _generate_cli("xu2008", "--out", out)[0] == 0
    _user_folder(out)
    rc, err, stdout = _generate_cli("xu2008", "--out", out, "--functions", "Jg")
    assert rc == 0, err
    assert {k: (out / k).read_text() for k in USER_FILES} == USER_FILES
    m = json.loads((out / "manifest.json").read_text())
    assert m["opt_in_functions"] == ["Jg"]
    for name, digest in m["files"].items():
        assert hashlib.sha256((out / name).read_bytes()).hexdigest() == digest


def test_files_the_new_output_no_longer_has_are_removed_only_if_symgens(tmp_path):
    out = tmp_path / "gen"
    output.write_folder(_files("a", ("old_model.c", "old_model.h")), out)
    _user_folder(out)
    output.write_folder(_files("b", ("new_model.c", "new_model.h")), out)
    assert sorted(p.name for p in out.iterdir()) == sorted(["manifest.json", "new_model.c", "new_model.h", *USER_FILES])


def test_a_changed_generated_file_is_not_overwritten(tmp_path):
    out = tmp_path / "gen"
    output.write_folder(_files("a"), out)
    (out / "arm_model.c").write_text("/* my fix */\n")
    before = _snapshot(out)
    with pytest.raises(OutputPathError, match="arm_model.c was changed since symgen wrote it"):
        output.write_folder(_files("b"), out)
    assert _snapshot(out) == before
    # also when the new output would only remove it
    with pytest.raises(OutputPathError, match="arm_model.c was changed"):
        output.write_folder(_files("b", ("arm_model.h",)), out)
    assert _snapshot(out) == before


def test_a_users_file_with_a_generated_name_is_not_overwritten(tmp_path):
    out = tmp_path / "gen"
    output.write_folder(_files("a", ("arm_model.c",)), out)
    (out / "README.md").write_text("my readme\n")
    before = _snapshot(out)
    with pytest.raises(OutputPathError, match="README.md exists and symgen did not write it"):
        output.write_folder(_files("b", ("arm_model.c", "README.md")), out)
    assert _snapshot(out) == before


def test_an_interrupted_write_leaves_whole_files_and_can_be_rerun(tmp_path, monkeypatch):
    out = tmp_path / "gen"
    output.write_folder(_files("a"), out)
    _user_folder(out)
    real, calls = os.replace, []

    def failing_replace(src, dst):
        calls.append(dst)
        if len(calls) == 2:
            raise OSError(28, "No space left on device")
        real(src, dst)

    monkeypatch.setattr(output.os, "replace", failing_replace)
    with pytest.raises(OSError, match="No space"):
        output.write_folder(_files("b"), out)
    monkeypatch.setattr(output.os, "replace", real)
    old, new = ({f.name: f.text for f in _files(t)} for t in "ab")
    for name, text in _contents(out).items():  # every file is whole: the old or the new version
        assert text in (old.get(name), new.get(name), USER_FILES.get(name)) or name == output.PENDING, name
    # staging removed; the journal of what was being put in place stays for the rerun
    assert [p.name for p in out.iterdir() if p.name.startswith(".")] == [output.PENDING]
    output.write_folder(_files("b"), out)  # the rerun accepts its own half-done work
    assert {k: v for k, v in _contents(out).items() if k not in USER_FILES} == new
    assert not (out / output.PENDING).exists()


def test_disk_failure_is_one_line_from_the_cli(tmp_path, monkeypatch, capsys):
    out = tmp_path / "gen"
    out.mkdir()

    def no_space(*a, **k):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(output.os, "replace", no_space)
    assert main(["generate", "xu2008", "--out", str(out)]) == 1
    assert capsys.readouterr().err.strip().splitlines() == [f"symgen generate: --out {out}: cannot write: "
                                                            "No space left on device"]
    assert list(out.iterdir()) == []


@pytest.mark.parametrize("args", [["--end-effector", "tool", "--end-effector", "finger", "--functions", "Jg"], []])
def test_readme_regenerate_command_writes_the_folder_again(tmp_path, capsys, args):
    """The README's `regenerate with` command, with its placeholders filled in, writes the same
    folder (it named the robot by name, which only a shipped robot has, and dropped the
    end-effector selection)."""
    import re
    import shlex

    from symgen.cli import main

    urdf = ROOT / "tests" / "data" / "urdf" / "small_tree.urdf"
    first = tmp_path / "first"
    assert main(["generate", str(urdf), "--out", str(first), *args]) == 0, capsys.readouterr().err
    readme = (first / "README.md").read_text()
    cmd = re.search(r"regenerate with\s+`(symgen generate [^`]+)`", readme).group(1)
    assert "<path>/small_tree.urdf" in cmd and str(ROOT) not in readme
    again = tmp_path / "again"
    words = [w.replace("<path>", str(urdf.parent)).replace("<this folder>", str(again))
             for w in shlex.split(cmd.replace("<this folder>", "'<this folder>'"))]
    assert main(words[1:]) == 0, capsys.readouterr().err
    assert sorted(p.name for p in again.iterdir()) == sorted(p.name for p in first.iterdir())
    for p in first.iterdir():
        assert (again / p.name).read_bytes() == p.read_bytes(), p.name
    # and a shipped robot by its name
    assert "`symgen generate xu2008 --out <this folder> --precision double`" in \
        (ROOT / "generated" / "xu2008" / "README.md").read_text()


@pytest.mark.parametrize("first, interrupted, then", [(None, "float", "double"), ("double", "float", "double"),
                                                     ("float", "double", "float")])
def test_a_rerun_after_an_interrupted_write_is_accepted(tmp_path, capsys, monkeypatch, first, interrupted, then):
    """Ctrl-C between the renames left a folder the rerun refused: into an empty folder ("not
    empty and holds no symgen manifest.json"), or over a previous output of the other
    precision ("xu2008_dls.c was changed since symgen wrote it"). The rerun now completes
    and the folder is what a clean write gives."""
    out = tmp_path / "fw"
    out.mkdir()
    if first:
        assert main(["generate", "xu2008", "--out", str(out), "--precision", first]) == 0
        (out / "notes.txt").write_text("the user's\n")
    calls = [0]
    real = os.replace

    def stop_at_sixth(a, b):
        calls[0] += 1
        if calls[0] == 6:   # after some files of the new output are in place
            raise KeyboardInterrupt
        return real(a, b)

    monkeypatch.setattr(output.os, "replace", stop_at_sixth)
    capsys.readouterr()
    assert main(["generate", "xu2008", "--out", str(out), "--precision", interrupted]) == 130
    # the line says what the stop left and how to finish (an audit: no hint before)
    assert capsys.readouterr().err == (f"symgen generate: interrupted; {out} is partly replaced (every file whole); "
                                       "the same command again completes it\n")
    monkeypatch.undo()
    assert main(["generate", "xu2008", "--out", str(out), "--precision", then]) == 0, capsys.readouterr().err
    clean = tmp_path / "clean"
    assert main(["generate", "xu2008", "--out", str(clean), "--precision", then]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted([p.name for p in clean.iterdir()] + (["notes.txt"] if first else []))
    for p in clean.iterdir():
        assert (out / p.name).read_bytes() == p.read_bytes(), p.name
    if first:
        assert (out / "notes.txt").read_text() == "the user's\n"


def test_a_users_file_still_keeps_a_folder_without_a_manifest_refused(tmp_path, capsys):
    out = tmp_path / "fw"
    out.mkdir()
    (out / ".symgen-pending.json").write_text('{"generator": "symgen", "files": {"xu2008_expr.c": "0"}}\n')
    (out / "mine.c").write_text("int x;\n")
    assert main(["generate", "xu2008", "--out", str(out)]) == 1
    assert "holds no symgen manifest.json" in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == [".symgen-pending.json", "mine.c"]


def test_two_writes_into_one_folder_take_turns(tmp_path, monkeypatch):
    """While one write into a folder holds its lock, another (a second `symgen generate`
    into the same --out) waits for it instead of failing mid-way ("cannot create the folder:
    Directory not empty" or "No such file or directory", 1 in 5 tries before), then writes
    over the finished output. The lock is held here; the second write runs in a process."""
    import subprocess
    import sys
    import time

    from symgen.codegen import output

    monkeypatch.setenv("SYMGEN_CACHE_DIR", str(tmp_path / "cache"))
    out = tmp_path / "gen"
    code = ("import sys; from symgen.cli import main; "
            f"sys.exit(main(['generate', 'xu2008', '--out', {str(out)!r}]))")
    with output._folder_lock(out):
        proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True, env=dict(os.environ, SYMGEN_CACHE_DIR=str(tmp_path / "cache")))
        time.sleep(3.0)                      # long enough to generate (about 1 s) if it did not wait
        assert proc.poll() is None and not out.exists(), "the second write did not wait for the lock"
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 0, stderr
    assert (out / "manifest.json").is_file()


@pytest.mark.parametrize("name", [output.MANIFEST, output.PENDING])
def test_a_fifo_under_a_name_generate_reads_back_is_refused_at_once(tmp_path, name):
    """A FIFO named manifest.json (or its journal, .symgen-pending.json) in --out: generate
    read it with a plain open and blocked for good. One line naming it, the folder as it was."""
    from _helpers import folder_state, symgen_subprocess

    out = tmp_path / "g"
    out.mkdir()
    os.mkfifo(out / name)
    before = folder_state(out)
    res = symgen_subprocess(["generate", "xu2008", "--out", out])
    err = res.stderr.strip().splitlines()
    assert res.returncode == 1 and len(err) == 1, res.stderr
    assert err[0].startswith(f"symgen generate: {out / name}: is not a regular file (a named pipe"), err
    assert folder_state(out) == before


def test_generate_into_an_empty_folder_after_a_kill_while_writing_its_journal(tmp_path):
    """A SIGKILL while generate wrote its journal into an empty folder left
    ..symgen-pending.json-XXXXXXXX.tmp, and every rerun was refused ("folder is not empty and
    holds no symgen manifest.json", not naming it). It is symgen's own: the rerun writes the
    folder and removes it; a user's file of a similar name is still refused."""
    out = tmp_path / "g"
    out.mkdir()
    tmp = out / f".{output.PENDING}-0123abcd.tmp"
    tmp.write_text('{"generator": "sym')
    rc, err, _ = _generate_cli("xu2008", "--out", out)
    assert rc == 0, err
    assert not tmp.exists() and (out / output.MANIFEST).is_file()
    other = tmp_path / "h"
    other.mkdir()
    (other / f".{output.PENDING}-0123abcd.tmp.orig").write_text("mine\n")
    rc, err, _ = _generate_cli("xu2008", "--out", other)
    assert rc == 1 and "folder is not empty" in err[0], err


@pytest.mark.parametrize("case", ["read-only", "another file system", "a bind mount"])
def test_a_subfolder_that_cannot_take_the_renames_is_refused_before_any(tmp_path, monkeypatch, case):
    """An audit's `generate --with-runtime` over a folder whose symgen_runtime/ was a read-only
    bind mount replaced the top-level files, then failed "cannot write: Invalid cross-device
    link" naming no file, and left the folder mixed (new files, old manifest and runtime).
    Such a subfolder is now refused in one line before any rename (as root, and without a
    mount in CI, the two cases are simulated: os.access, and a st_dev of another device)."""
    names = ("arm_model.c", "README.md", "symgen_runtime/symgen.h")
    out = tmp_path / "gen"
    output.write_folder(_files("v1", names), out)
    before = _snapshot(out)
    sub = str(out / "symgen_runtime")
    if case == "a bind mount":
        # a bind mount of the same file system: the same st_dev, rename(2) across it fails
        # all the same (a re-audit); found in the process's mount table
        real_id = output.mount_id
        monkeypatch.setattr(output, "mount_id", lambda p: (real_id(p) or 0) + 1 if str(p) == sub else real_id(p))
        why = "symgen_runtime is on another file system than the folder (a mount point)"
    elif case == "read-only":
        real_access = os.access
        monkeypatch.setattr(output.os, "access", lambda p, mode, **k: False if str(p) == sub else real_access(p, mode, **k))
        why = "symgen_runtime cannot be written (read-only or no permission)"
    else:
        real_stat = Path.stat

        class Other:
            def __init__(self, st):
                self.st_dev, self.st_mode = st.st_dev + 1, st.st_mode

        monkeypatch.setattr(Path, "stat", lambda self, **k: Other(real_stat(self, **k)) if str(self) == sub
                            else real_stat(self, **k))
        why = "symgen_runtime is on another file system than the folder (a mount point)"
    with pytest.raises(OutputPathError) as e:
        output.write_folder(_files("v2", names), out)
    assert why in str(e.value) and "\n" not in str(e.value)
    monkeypatch.undo()
    assert _snapshot(out) == before


def test_a_rename_that_fails_mid_way_names_the_file(tmp_path, monkeypatch, capsys):
    out = tmp_path / "gen"
    out.mkdir()

    def cross_device(src, dst, *a, **k):
        raise OSError(18, "Invalid cross-device link", str(src), None, str(dst))

    monkeypatch.setattr(output.os, "replace", cross_device)
    assert main(["generate", "xu2008", "--out", str(out)]) == 1
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"symgen generate: --out {out}: cannot write: {out}/") and line.endswith(
        ": Invalid cross-device link"), line


def test_a_regenerated_file_keeps_its_permissions(tmp_path):
    """A re-audit: generate over its own folder made a file the user had locked down (0640,
    0444) 0644 again; a replaced file keeps its permission bits, as the atomic writes do."""
    import stat

    out = tmp_path / "gen"
    output.write_folder(_files("v1"), out)
    (out / "arm_model.c").chmod(0o640)
    (out / "README.md").chmod(0o444)
    output.write_folder(_files("v2"), out)
    assert (out / "arm_model.c").read_text() == "/* arm_model.c v2 */\n"
    assert stat.S_IMODE((out / "arm_model.c").stat().st_mode) == 0o640
    assert stat.S_IMODE((out / "README.md").stat().st_mode) == 0o444


def test_odd_entry_names_in_a_refused_folder_are_quoted(tmp_path):
    """A re-audit: a name holding a newline broke the one-line refusal (and could print a fake
    success line); it is quoted."""
    out = tmp_path / "gen"
    out.mkdir()
    (out / "x\nsymgen generate: xu2008 (double) -> gen (9 files)").write_text("")
    with pytest.raises(OutputPathError) as e:
        output.write_folder(_files("v1"), out)
    assert "\n" not in str(e.value) and "'x\\nsymgen generate" in str(e.value), str(e.value)
