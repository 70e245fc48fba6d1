"""Writing a generated folder without ever touching what symgen did not write.

The rule (`symgen generate --help` and docs/api.md say the same):

- DIR does not exist: its files are written into a hidden folder beside it, which is then
  renamed to DIR (all or nothing).
- DIR is an empty folder, or holds a manifest.json written by symgen (a previous output):
  the files that manifest lists are symgen's; everything else in DIR is the user's and is
  never changed, moved or removed. The new files are all written to a hidden staging
  folder inside DIR first; only then is each renamed over its old version (one atomic
  rename per file, so no file is ever half-written), the files the old manifest lists and
  the new output no longer has are removed, and the new manifest goes in last.
  Refused (nothing written) when a file symgen would replace or remove was changed since
  symgen wrote it, or when a file symgen would write exists but is not in the manifest.
- Anything else (a non-empty folder without a symgen manifest, a file, a path under a
  file, a folder that cannot be written): OutputPathError, one line, nothing written.

A rerun after an interrupted write is accepted: a file that already holds exactly what is
about to be written counts as symgen's, and so does a file that holds what the interrupted
write put there (before its renames, a write records the new files' sha256 in a hidden
journal, PENDING, removed once the new manifest is in place); the hidden staging folders an
interrupted write leaves (STAGING_PREFIX) are removed.

File names may name a subfolder ("symgen_runtime/src/symgen_planner.c": the runtime copy of
`generate --with-runtime`, symgen.codegen.bundle): relative, "/"-separated, no "." or ".."
part. Subfolders are created as needed; one that the removal of old symgen files leaves
empty is removed, one that still holds a file of the user's is kept.
"""
from __future__ import annotations

import contextlib
import hashlib
import json
import os
import shutil
import tempfile
from pathlib import Path, PurePosixPath

from ..errors import OutputPathError, check_output_folder, process_umask, shown, write_failure
from ..fileio import atomic_write_text, holding, is_temp_of, keep_mode, read_json, read_regular_bytes

MANIFEST = "manifest.json"
STAGING_PREFIX = ".symgen-staging-"
PENDING = ".symgen-pending.json"   # the files (name -> sha256) a write in progress puts in place


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _fail(path, why: str, option: str):
    raise OutputPathError(option, path, why)


def valid_name(name: str) -> bool:
    """A file name a generated folder (and its manifest) may hold: relative, "/"-separated,
    every part a plain name (no "", ".", ".." or backslash)."""
    return (isinstance(name, str) and "\\" not in name and not PurePosixPath(name).is_absolute()
            and all(part not in ("", ".", "..") for part in name.split("/")))


def previous_manifest(out: Path, option: str = "--out") -> dict[str, str] | None:
    """The `files` (name -> sha256) of the symgen manifest in folder `out`; None when there
    is none; OutputPathError when a manifest.json is there but symgen did not write it."""
    path = out / MANIFEST
    if not path.exists():
        return None
    m = read_json(path)
    files = m.get("files") if isinstance(m, dict) and m.get("generator") == "symgen" else None
    if not (isinstance(files, dict) and all(isinstance(k, str) and isinstance(v, str) for k, v in files.items())
            and all(valid_name(k) for k in files)):
        _fail(out, f"holds a {MANIFEST} that symgen did not write; choose another folder", option)
    return files


def pending_files(out: Path) -> dict[str, str]:
    """The files an interrupted write was putting into `out` (its PENDING journal); {} when
    there is none or it is not one symgen wrote."""
    journal = read_json(out / PENDING)
    files = journal.get("files") if isinstance(journal, dict) else None
    ok = isinstance(files, dict) and all(isinstance(k, str) and valid_name(k) and isinstance(v, str)
                                         for k, v in files.items())
    return files if ok else {}


def _leftovers(out: Path) -> list[Path]:
    """The hidden staging folders interrupted writes left in `out` (symgen's own)."""
    return [p for p in out.iterdir() if p.name.startswith(STAGING_PREFIX) and p.is_dir() and not p.is_symlink()]


def check_folder(out, option: str = "--out") -> dict[str, str] | None:
    """The checks that need no file contents, run before generating (OutputPathError when
    `out` cannot be written by the rule above). Returns the previous manifest's files, None
    when `out` does not exist yet."""
    out = Path(out)
    check_output_folder(out, option)
    if not out.exists():
        return None
    old = previous_manifest(out, option)
    if old is None:
        # an empty folder, or one whose only entries an interrupted first write left there
        # (and the temporary file of a journal a SIGKILL cut short: the next write removes it)
        ours = set(pending_files(out)) | {PENDING} | {p.name for p in _leftovers(out)}
        others = sorted(p.name for p in out.iterdir() if p.name not in ours
                        and not (is_temp_of(p.name, PENDING) and p.is_file() and not p.is_symlink()))
        if others:
            # (the entries named: a hidden one, a dead write's temporary file, was not visible)
            held = ", ".join(shown(n) for n in others[:3]) \
                + (f" and {len(others) - 3} more" if len(others) > 3 else "")   # (a newline, an escape: quoted)
            _fail(out, f"folder is not empty (it holds {held}) and holds no symgen {MANIFEST} (symgen writes "
                       "only into a new or empty folder, or over its own previous output); choose another folder",
                  option)
        old = {}
    return old


def mount_id(path) -> int | None:
    """The id of the mount `path` is on (Linux: /proc/self/fdinfo's mnt_id of a descriptor of
    it; exact where st_dev is not: a bind mount of the same file system shares its st_dev,
    and an overmounted mount point is no longer what the path reaches); None where there is
    no such information."""
    try:
        fd = os.open(path, getattr(os, "O_PATH", os.O_RDONLY) | getattr(os, "O_CLOEXEC", 0))
    except OSError:
        return None
    try:
        with open(f"/proc/self/fdinfo/{fd}", "rb") as f:
            for line in f:
                if line.startswith(b"mnt_id:"):
                    return int(line.split()[1])
    except (OSError, ValueError, IndexError):
        return None
    finally:
        os.close(fd)
    return None


def _plan_existing(out: Path, new: dict[str, bytes], old: dict[str, str], option: str) -> list[Path]:
    """Check that writing `new` into existing folder `out` (with the previous manifest's
    files `old`, and those an interrupted write was putting in place) touches only symgen's
    files; return the old symgen files to remove."""
    stale = []
    pending = pending_files(out)
    out_dev, out_mnt = out.stat().st_dev, mount_id(out)

    def elsewhere(q: Path) -> bool:   # on another file system or mount than `out`
        mnt = mount_id(q) if out_mnt is not None else None
        return q.stat().st_dev != out_dev or (mnt is not None and mnt != out_mnt)
    for name in sorted((set(old) | set(pending) | set(new)) - {MANIFEST}):  # the manifest was checked above
        p = out / name
        for d in list(reversed(p.relative_to(out).parents))[1:]:  # the subfolders, outermost first
            if (out / d).is_symlink() or ((out / d).exists() and not (out / d).is_dir()):
                _fail(out, f"{d.as_posix()} is not a folder; move it away first", option)
            if (out / d).is_dir():
                # the files are renamed into place from a staging folder in `out`: a subfolder
                # on another file system or mount (a bind mount of the same file system has
                # the same st_dev; rename(2) across it still fails) or one that cannot be
                # written would fail mid-way, after the files before it were replaced
                if elsewhere(out / d):
                    _fail(out, f"{d.as_posix()} is on another file system than the folder (a mount point); "
                               "symgen replaces its files by renaming, which cannot cross one: unmount it or "
                               "generate into another folder", option)
                if not os.access(out / d, os.W_OK | os.X_OK):
                    _fail(out, f"{d.as_posix()} cannot be written (read-only or no permission)", option)
        if not (p.exists() or p.is_symlink()):
            continue
        if p.is_symlink() or not p.is_file():
            _fail(out, f"{name} is not a regular file; move it away first", option)
        if elsewhere(p):   # a file bind-mounted over a generated one: rename(2) over it fails
            _fail(out, f"{name} is a mount point; symgen replaces its files by renaming, which cannot "
                       "cross one: unmount it or generate into another folder", option)
        data = read_regular_bytes(p)
        if name in new and data == new[name]:
            continue  # already what is about to be written
        if name not in old and name not in pending:
            _fail(out, f"{name} exists and symgen did not write it (not in its {MANIFEST}); move it away first",
                  option)
        if _sha256(data) not in (old.get(name), pending.get(name)):
            _fail(out, f"{name} was changed since symgen wrote it; move it away or delete it first", option)
        if name not in new:
            stale.append(p)
    return stale


def _stage(files: dict[str, bytes], parent: Path, prefix: str) -> Path:
    """A new hidden folder in `parent` holding `files`; removed again if writing fails."""
    tmp = Path(tempfile.mkdtemp(prefix=prefix, dir=parent))
    try:
        tmp.chmod(0o777 & ~process_umask())   # mkdtemp makes 0700; give what mkdir would
        for name, data in files.items():
            (tmp / name).parent.mkdir(parents=True, exist_ok=True)
            (tmp / name).write_bytes(data)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return tmp


def _create(new: dict[str, bytes], out: Path, option: str) -> None:
    """A new folder `out` holding `new`: staged beside it, then renamed (all or nothing; the
    missing parent folders it created are removed again on failure)."""
    existing = check_output_folder(out, option)  # checked again: it may have changed since
    created = [p for p in out.parents if p not in existing.parents and p != existing][::-1]
    tmp = None
    try:
        for d in created:
            d.mkdir()
        for p in existing.iterdir() if existing == out.parent else ():   # an interrupted earlier attempt's
            if p.name.startswith(f".{out.name}{STAGING_PREFIX}") and p.is_dir() and not p.is_symlink():
                shutil.rmtree(p, ignore_errors=True)
        tmp = _stage(new, out.parent, f".{out.name}{STAGING_PREFIX}")
        tmp.rename(out)
    except OSError as e:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
        for d in reversed(created):
            try:
                d.rmdir()
            except OSError:
                pass
        _fail(out, f"cannot create the folder: {e.strerror or e}", option)


def _remove_empty_folders(out: Path, removed: list[Path]) -> None:
    """The subfolders of `out` that held the `removed` files and are empty now, innermost first."""
    folders = {d for p in removed for d in p.parents if d != out and d.is_relative_to(out)}
    for d in sorted(folders, key=lambda d: len(d.parts), reverse=True):
        try:
            d.rmdir()
        except OSError:
            pass  # not empty: it holds a file that is not symgen's (or a new one)


@contextlib.contextmanager
def _folder_lock(out: Path):
    """Hold an exclusive lock for writing folder `out` (flock on a file of the user's cache
    named by the resolved path, so two writes into one folder at once take turns: each sees
    the other's finished output, where both failed with "No such file or directory"). No
    lock where there is none to take (no fcntl, a cache that cannot be written): the write
    goes on as before."""
    fd = None
    try:
        import fcntl  # noqa: F401 (none: no lock)

        from ..cbind.build import default_cache_dir

        key = hashlib.sha256(str(Path(out).resolve()).encode("utf-8", "surrogateescape")).hexdigest()[:24]
        folder = default_cache_dir() / ".locks"
        folder.mkdir(parents=True, exist_ok=True)
        fd = os.open(folder / f"{key}.lock", os.O_RDWR | os.O_CREAT, 0o666)
    except (ImportError, OSError, RuntimeError):
        fd = None
    if fd is None:
        yield
        return
    with holding(out, fd):   # also: atomic_open removes a dead write's temporary files in `out`
        yield


def write_folder(files, out, option: str = "--out") -> list[Path]:
    """Write the generated `files` (objects with .name and .text) into folder `out` by the
    rule above; return the paths written. OutputPathError (nothing written) when refused;
    another OSError only when the disk fails mid-way (every file is still whole). Two
    writes into one folder at once take turns (_folder_lock)."""
    with _folder_lock(Path(out)):
        return _write_folder(files, out, option)


def _write_folder(files, out, option: str) -> list[Path]:
    out = Path(out)  # as given: messages name it so (a relative path's parents end at ".")
    new = {f.name: f.text.encode("utf-8") for f in files}
    bad = [n for n in new if not valid_name(n)]
    if bad:
        raise ValueError(f"not a file name of a generated folder: {bad[0]!r}")
    names = sorted(new, key=lambda n: n == MANIFEST)  # the manifest last
    old = check_folder(out, option)
    if old is None:
        _create(new, out, option)
        return [out / n for n in names]
    stale = _plan_existing(out, new, old, option)
    for p in _leftovers(out):
        shutil.rmtree(p, ignore_errors=True)
    had_journal = (out / PENDING).exists()
    try:
        _write_journal(out, dict(pending_files(out), **{n: _sha256(d) for n, d in new.items() if n != MANIFEST}))
        tmp = _stage(new, out, STAGING_PREFIX)
    except OSError as e:
        if not had_journal:   # nothing was put in place: no journal either
            (out / PENDING).unlink(missing_ok=True)
        _fail(out, write_failure(e), option)
    try:
        for name in names:
            if name == MANIFEST:
                for p in stale:  # before the manifest: a rerun still knows them as symgen's
                    p.unlink()
                _remove_empty_folders(out, stale)
            (out / name).parent.mkdir(parents=True, exist_ok=True)
            keep_mode(out / name, tmp / name)   # a replaced file keeps its permissions and owner
            os.replace(tmp / name, out / name)
        (out / PENDING).unlink()   # the new manifest is in place: the journal is done
    except KeyboardInterrupt as e:   # Ctrl-C or SIGTERM between the renames: said in its line
        e.symgen_note = f"{out} is partly replaced (every file whole); the same command again completes it"
        raise
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return [out / n for n in names]


def remove_folder(out) -> list[Path]:
    """Remove symgen's previous output in folder `out` (the files its manifest lists, unchanged
    since symgen wrote them, and the manifest); a file changed since, or one symgen did not
    write, stays, and so does a folder still holding one. Nothing happens when `out` holds no
    symgen manifest. Returns the removed paths."""
    out = Path(out)
    if out.is_symlink() or not out.is_dir():
        return []
    try:
        old = previous_manifest(out)
    except OutputPathError:
        return []   # a manifest.json that is not symgen's: the folder is not symgen's
    if old is None:
        return []
    gone = []
    for name, sha in sorted(old.items()):
        p = out / name
        through_link = any((out / d).is_symlink() for d in p.relative_to(out).parents)
        if not through_link and p.is_file() and not p.is_symlink() and _sha256(read_regular_bytes(p)) == sha:
            p.unlink()
            gone.append(p)
    (out / MANIFEST).unlink()
    gone.append(out / MANIFEST)
    _remove_empty_folders(out, gone)
    try:
        out.rmdir()
    except OSError:
        pass   # it holds a file that is not symgen's
    return gone


def _write_journal(out: Path, files: dict[str, str]) -> None:
    """PENDING: what the renames about to start put in place (with what an earlier
    interrupted write had put there), written whole (temporary file + rename)."""
    atomic_write_text(out / PENDING, json.dumps({"generator": "symgen", "files": dict(sorted(files.items()))}) + "\n")
