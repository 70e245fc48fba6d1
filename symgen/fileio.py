"""Writing an output file whole or not at all: the content goes to a temporary file in the
same folder, which replaces the path (os.replace) once it is complete. An interrupted or
failed write (Ctrl-C, a full disk) leaves the previous file, or none; a path that is a
symbolic link is replaced itself, never written through to the file it points at (a user's
file elsewhere). The file gets the permissions open() would give: an existing regular
file's own (a cfg.h at 0640 stays 0640; its owner, too, where the process may set it), else
0666 less the umask. A hard link to the old file keeps the old content (a rename replaces the
name, not the file).

    with atomic_open(out / "trajectory.csv", "w") as f: f.write(...)
    atomic_write_bytes(out / "joints.png", png)
"""
from __future__ import annotations

import contextlib
import errno
import os
import secrets
import stat
import time
from pathlib import Path

from .errors import OutputPathError, process_umask

# atomic_open's temporary file for NAME: .NAME-XXXXXXXX.tmp beside it (X: a hex digit), the
# name part cut to fit NAME_MAX bytes (a legal name of 250 bytes failed "File name too
# long"). One definition for the writer (atomic_open) and the cleaner (remove_stale_temps):
# a write that a SIGKILL cut short leaves its temporary file, which the next write of NAME
# into the folder removes.
NAME_MAX = 255
TEMP_SUFFIX = ".tmp"
TEMP_RANDOM_HEX = 8
# a temporary file older than this (not written to since) is a dead write's, where no lock
# tells that no live one is writing it; in a folder whose lock this process holds
# (writing_into), every temporary file of NAME is a dead write's
STALE_TEMP_AGE_S = 3600.0
_held_folders: set[str] = set()


def temp_prefix(name: str) -> str:
    """What the temporary file of `name` starts with: "." and the name (its first bytes
    when the whole temporary name would be longer than NAME_MAX) and "-"."""
    room = NAME_MAX - 2 - TEMP_RANDOM_HEX - len(TEMP_SUFFIX) - len(os.fsencode(Path(name).suffix))
    return "." + os.fsdecode(os.fsencode(name)[:room]) + "-"


def is_temp_of(entry: str, name: str) -> bool:
    """Whether file name `entry` is one atomic_open (or atomic_path: the name's own suffix
    after .tmp) gives a temporary file of `name`."""
    prefix = temp_prefix(name)
    for tail in (TEMP_SUFFIX, TEMP_SUFFIX + Path(name).suffix):
        rand = entry[len(prefix):len(entry) - len(tail)]
        if (entry.startswith(prefix) and entry.endswith(tail) and len(rand) == TEMP_RANDOM_HEX
                and all(c in "0123456789abcdef" for c in rand)):
            return True
    return False


def remove_stale_temps(folder, name: str) -> list[Path]:
    """Remove the temporary files of `name` in `folder` that dead writes left (a SIGKILL: the
    finally of atomic_open never ran): regular files of exactly is_temp_of's names, every one
    in a folder whose lock this process holds (writing_into), else only those older than
    STALE_TEMP_AGE_S (a live write in another process may be filling a newer one). Returns
    the removed paths."""
    folder = Path(folder)
    held = os.path.abspath(folder) in _held_folders
    gone = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return gone
    for entry in entries:
        if not is_temp_of(entry.name, name):
            continue
        try:
            st = entry.stat(follow_symlinks=False)
            if stat.S_ISREG(st.st_mode) and (held or time.time() - st.st_mtime > STALE_TEMP_AGE_S):
                os.unlink(entry.path)
                gone.append(Path(entry.path))
        except OSError:
            pass   # gone meanwhile, or not ours to remove: left as it is
    return gone


def _create_temp(path: Path, keep_suffix: bool = False) -> tuple[int, str]:
    """A new temporary file for `path` (O_EXCL, never through a symbolic link, mode 0600
    until it is complete); keep_suffix: its name ends in path's suffix too (.tmp.gif), for a
    writer that picks the format by the name."""
    flags = os.O_RDWR | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)
    tail = TEMP_SUFFIX + (path.suffix if keep_suffix else "")
    for _ in range(100):
        tmp = str(path.parent / f"{temp_prefix(path.name)}{secrets.token_hex(TEMP_RANDOM_HEX // 2)}{tail}")
        try:
            return os.open(tmp, flags, 0o600), tmp
        except FileExistsError:
            continue
    raise FileExistsError(f"no free temporary file name for {path}")


def keep_mode(path, tmp) -> None:
    """Give the temporary file `tmp` what open() would leave `path` with: an existing regular
    file's permission bits (not its set-id bits; and owner and group, where this process may
    set them), else 0666 less the umask."""
    try:
        st = os.stat(path, follow_symlinks=False)
    except OSError:
        st = None
    if st is None or not stat.S_ISREG(st.st_mode):
        os.chmod(tmp, 0o666 & ~process_umask())
        return
    os.chmod(tmp, stat.S_IMODE(st.st_mode) & 0o777)   # not set-id bits a write would clear
    try:
        os.chown(tmp, st.st_uid, st.st_gid)
    except OSError:
        pass   # not ours to give away: the writer's, as open() of a new file would


@contextlib.contextmanager
def _replacing(path: Path, keep_suffix: bool = False):
    """(descriptor, name) of a new temporary file beside `path` (a dead write's ones of its
    name removed first); it replaces `path` when the block ends without an error, with the
    mode open() would leave, and is removed otherwise. The one core of atomic_open and
    atomic_path."""
    remove_stale_temps(path.parent, path.name)
    fd, tmp = _create_temp(path, keep_suffix)
    try:
        yield fd, tmp
        keep_mode(path, tmp)
        os.replace(tmp, path)
    finally:
        if os.path.lexists(tmp):
            os.unlink(tmp)


@contextlib.contextmanager
def atomic_open(path, mode: str = "w"):
    """A file object for `path` ("w": UTF-8 text, "wb": bytes) that replaces it on success."""
    if mode not in ("w", "wb"):
        raise ValueError(f"mode must be 'w' or 'wb', got {mode!r}")
    with _replacing(Path(path)) as (fd, _tmp):
        with os.fdopen(fd, mode, **({"encoding": "utf-8"} if mode == "w" else {})) as f:
            yield f


@contextlib.contextmanager
def atomic_path(path):
    """The path of a new, empty temporary file beside `path` (named as atomic_open's, with
    path's suffix after .tmp) for a writer that takes a file name (an animation writer that
    picks the format by the suffix); it replaces `path` when the block ends without an
    error, and is removed otherwise."""
    with _replacing(Path(path), keep_suffix=True) as (fd, tmp):
        os.close(fd)
        yield tmp


class NotRegularFile(OutputPathError):
    """A file symgen reads back from a folder it writes (a summary, a manifest, a journal) is
    not a regular file: a FIFO there blocked the command for good on reading it."""

    def __init__(self, path, kind: str):
        self.option, self.path, self.kind = "", str(path), kind
        self.why = f"is not a regular file ({kind}), where symgen reads back a file of its own; move it away"
        ValueError.__init__(self, f"{path}: {self.why}")


def file_kind(mode: int) -> str:
    """What a stat mode that is not a regular file's is, in words."""
    return ("a named pipe (FIFO)" if stat.S_ISFIFO(mode) else "a socket" if stat.S_ISSOCK(mode)
            else "a device" if stat.S_ISCHR(mode) or stat.S_ISBLK(mode) else "a folder" if stat.S_ISDIR(mode)
            else "not a regular file")


def open_regular(path):
    """`path` opened for reading bytes, if it is a regular file (a symbolic link to one is
    followed, as open() does): NotRegularFile for a FIFO, a device or a socket, never waiting
    on one (O_NONBLOCK, then fstat); IsADirectoryError for a folder; OSError as open() raises
    it when there is none or it cannot be read."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as e:
        if e.errno == errno.ENXIO:   # a socket: no open() at all
            raise NotRegularFile(path, "a socket") from None
        raise
    try:
        mode = os.fstat(fd).st_mode
        if stat.S_ISDIR(mode):
            raise IsADirectoryError(21, "Is a directory", str(path))
        if not stat.S_ISREG(mode):
            raise NotRegularFile(path, file_kind(mode))
        os.set_blocking(fd, True)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def read_regular_bytes(path) -> bytes:
    """The bytes of regular file `path` (open_regular's errors)."""
    with open_regular(path) as f:
        return f.read()


def read_json(path):
    """The JSON value in the file `path` symgen wrote (a summary, a manifest); None when there
    is none, it cannot be read or is not UTF-8 JSON; NotRegularFile when it is no regular file."""
    import json

    try:
        return json.loads(read_regular_bytes(path).decode("utf-8"))
    except NotRegularFile:
        raise
    except (OSError, ValueError):
        return None


def atomic_write_bytes(path, data: bytes) -> Path:
    with atomic_open(path, "wb") as f:
        f.write(data)
    return Path(path)


def atomic_write_text(path, text: str) -> Path:
    with atomic_open(path, "w") as f:
        f.write(text)
    return Path(path)


def atomic_write_json(path, obj) -> Path:
    """`obj` as indented JSON text with a final newline (the summaries, manifests)."""
    import json

    return atomic_write_text(path, json.dumps(obj, indent=2) + "\n")


def csv_header(names) -> str:
    """A CSV header line (with its newline) of column `names`, quoted as the csv module
    quotes (only a name holding a comma, a quote or a line break: an end effector's name is
    any text), so that every CSV reader finds one column per name."""
    import csv
    import io

    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow(list(names))
    return buf.getvalue()


def shell_word(path) -> str:
    """`path` as one word of a POSIX shell command to paste: quoted (a space, a quote, a $),
    and a relative path that starts with '-' as ./-... (else it reads as an option)."""
    import shlex

    s = str(path)
    return shlex.quote("./" + s if s.startswith("-") else s)


# A run folder's summary (summary.json, replay_summary.json) records the sha256 of the other
# files the run wrote beside it, under this key: the next run into the folder replaces or
# removes only files that still have that content, and refuses one the user changed since
# (an edited figure or table saved over symgen's), as `symgen generate` does for its folder.
WRITTEN_KEY = "files_sha256"


def file_sha256(path) -> str:
    import hashlib

    h = hashlib.sha256()
    with open_regular(path) as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def record_written(summary_path, written) -> Path:
    """Add WRITTEN_KEY to the JSON object at `summary_path`: {name: sha256} of each file of
    `written` in the summary's folder (not itself, nor a file written elsewhere, e.g. an
    --animate path beside the folder). Rewritten atomically; called once every file is."""
    import json

    summary_path = Path(summary_path)
    folder = Path(os.path.abspath(summary_path.parent))
    record = {}
    for p in map(Path, written):
        if Path(os.path.abspath(p)).parent == folder and p.name != summary_path.name and p.is_file():
            record[p.name] = file_sha256(p)
    summary = json.loads(read_regular_bytes(summary_path).decode("utf-8"))
    summary[WRITTEN_KEY] = dict(sorted(record.items()))
    return atomic_write_json(summary_path, summary)


def start_rewrite(folder, summary_name: str, first=()) -> None:
    """Before a run writes its first file into run folder `folder`: drop WRITTEN_KEY from
    its summary `summary_name` (a run interrupted after it replaced a table but before its
    new summary would otherwise leave the old record beside the new file, and every later
    run would take that file for one the user changed), then remove the files `first` (what
    must never stay beside a half-written new run: the old run log, figures, an animation)."""
    summary_path = Path(folder) / summary_name
    summary = read_json(summary_path)
    if isinstance(summary, dict) and WRITTEN_KEY in summary:
        del summary[WRITTEN_KEY]
        atomic_write_json(summary_path, summary)
    for name in first:
        (Path(folder) / name).unlink(missing_ok=True)


def written_record(folder, summary_name: str) -> dict | None:
    """The WRITTEN_KEY record ({name: sha256}) of the summary `summary_name` in `folder`, or
    None when there is none (no summary, an older symgen's, a run interrupted after
    start_rewrite)."""
    summary = read_json(Path(folder) / summary_name)
    record = summary.get(WRITTEN_KEY) if isinstance(summary, dict) else None
    return record if isinstance(record, dict) else None


def not_in_record(folder, summary_name: str, names) -> list[str]:
    """Those of `names` that are regular files in `folder` although its summary's record
    (WRITTEN_KEY) does not name them: a completed run records every file of its names it
    wrote and removes the others (symgen.planning.output.remove_stale; a replay removes its
    figures first), so such a file was put there since, by someone else (a figure saved
    into a --no-figures run's folder). Nothing is reported without a record (an older
    symgen's folder, an interrupted run: the caller's other evidence decides), nor for a
    symbolic link (replaced itself, never written through)."""
    record = written_record(folder, summary_name)
    if record is None:
        return []
    return [name for name, key, _ in _regular_files(folder, names) if key is not None and key not in record]


def _regular_files(folder, names) -> list:
    """(name, record_key, path) of those of `names` that are regular files in `folder` (a
    symbolic link is replaced itself, never written through: no file of a record's)."""
    out = []
    for name in names:
        p = Path(folder) / name
        if p.is_file() and not p.is_symlink():
            out.append((name, record_key(folder, name), p))
    return out


def record_key(folder, name) -> str | None:
    """The record's key of `name` (as given: "clip.gif", "./clip.gif", an absolute path into
    `folder`): its file name when the path is directly in `folder`, else None (not the run
    folder's file)."""
    p = Path(os.path.normpath(Path(os.path.abspath(folder)) / name))
    return p.name if p.parent == Path(os.path.normpath(os.path.abspath(folder))) else None


def changed_since_written(folder, summary_name: str, names) -> list[str]:
    """Those of `names` in `folder` that its summary `summary_name` records (WRITTEN_KEY)
    with another sha256 than the file has now: changed since symgen wrote them. A file the
    record does not name (not_in_record), or a symbolic link (replaced itself, never written
    through), is not reported."""
    record = written_record(folder, summary_name)
    if record is None:
        return []
    changed = []
    for name, key, p in _regular_files(folder, names):
        if key in record:
            try:
                if file_sha256(p) != record[key]:
                    changed.append(name)
            except OSError:
                changed.append(name)   # unreadable: not provably symgen's
    return changed


@contextlib.contextmanager
def writing_into(folder):
    """flock(2) on the run folder itself (no file of its own in it) while a run writes into
    it: two runs into one folder at once (parallel jobs of a Makefile) wrote their files
    interleaved, a table of one beside the summary of the other; now the second waits for
    the first to finish writing and then replaces its files whole. A file system without
    locks (an NFS that refuses flock on a folder) writes without one."""
    try:
        import fcntl
    except ImportError:   # no flock on this system
        yield
        return
    try:
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError:
        yield
        return
    with holding(folder, fd):
        yield


@contextlib.contextmanager
def holding(folder, fd: int):
    """flock(2) LOCK_EX on descriptor `fd` (of folder `folder`, or of a lock file for it)
    until the block ends, then `fd` is closed. While the lock is held, atomic_open removes
    every temporary file of the name it writes that it finds in the folder (no live write
    can be filling one: every write into the folder takes the lock)."""
    import fcntl

    key = os.path.abspath(folder)
    mine = False
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
            mine = key not in _held_folders
            _held_folders.add(key)
        except OSError:
            pass   # no locks here: as before
        yield
    finally:
        if mine:
            _held_folders.discard(key)
        os.close(fd)   # drops the lock
