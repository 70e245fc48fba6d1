"""The campaign folder: its safety checks, the manifest, the Parquet part files.

    DIR/campaign.json        what campaign this folder holds (config name, sha256, seed, runs)
    DIR/campaign.lock        held (flock) while a campaign runs into the folder: a second one is refused
    DIR/config.toml          the config text
    DIR/parts/part-FIRST-LAST.parquet   one per finished batch, written atomically
    DIR/runs.parquet, DIR/summary.json, DIR/figures/, DIR/worst/   (symgen.campaign.report)

Nothing here deletes a file. A folder that exists, is not empty and holds no campaign.json
is refused; one that holds another campaign (other config text or seed) too.
"""
from __future__ import annotations

import json
import os
import socket
from pathlib import Path

import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

from ..fileio import atomic_write_bytes, atomic_write_json, atomic_write_text, file_kind, read_regular_bytes  # noqa: F401 (store.atomic_write_*: the campaign's writers)

FORMAT = "symgen-campaign"
VERSION = 1
MANIFEST = "campaign.json"
PARTS = "parts"
LOCK = "campaign.lock"
# every name the campaign writes in its folder, and whether it is a folder
OWN_NAMES = ((MANIFEST, False), (PARTS, True), ("config.toml", False), ("runs.parquet", False),
             ("summary.json", False), ("figures", True), ("worst", True), (LOCK, False))


class OutputError(RuntimeError):
    """--out cannot be used (one line: the folder and why)."""


class FolderLock:
    """DIR/campaign.lock, held with flock(2) while one campaign runs into DIR: two clients on
    one folder (a job started twice, a resume while the first still runs) would both compute
    every run. The kernel drops the lock when its process ends, however it ends, so a killed
    campaign leaves nothing to clean up; the file (holding the holder's host and pid, for the
    message) stays. Where the file system has no locks (ENOLCK, an NFS without lockd) the
    campaign runs without one."""

    def __init__(self, out: Path):
        self.fd = None
        path = out / LOCK
        try:
            import fcntl
        except ImportError:   # no flock on this system: no lock
            return
        if path.is_symlink():   # never written through (a user's file elsewhere)
            raise OutputError(f"--out {out}: {path} is a symbolic link, where the campaign keeps its lock; "
                              "move it away or give another folder")
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_NOFOLLOW", 0),
                         0o666)
        except OSError as e:
            raise OutputError(f"--out {out}: cannot create {LOCK} ({e.strerror or e})") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            try:
                text = os.read(fd, 200).decode("utf-8", "replace")
                holder = "".join(c for c in (text.splitlines() or [""])[0] if c.isprintable()).strip()
            except OSError:
                holder = ""
            os.close(fd)
            raise OutputError(f"--out {out}: another symgen campaign is running into this folder"
                              f"{f' ({holder})' if holder else ''}; wait for it to end or give another "
                              "folder") from None
        except OSError:   # no locks on this file system
            os.close(fd)
            return
        self.fd = fd
        try:
            os.ftruncate(fd, 0)
            os.write(fd, f"host {socket.gethostname()}, pid {os.getpid()}\n".encode())
        except OSError:
            pass

    def release(self):
        if self.fd is not None:
            os.close(self.fd)   # closing the only descriptor drops the flock
            self.fd = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.release()


def _lone_lock(path: Path) -> bool:
    """Whether `path` (campaign.lock in a folder without campaign.json) is a lock a campaign
    left (a regular file, empty or "host H, pid P"), not a user's file of that name."""
    import re

    try:
        if path.is_symlink() or not path.is_file() or path.stat().st_size > 300:
            return False
        return re.fullmatch(r"(host .*, pid \d+\n?)?", path.read_text(encoding="utf-8")) is not None
    except (OSError, ValueError):
        return False


def same_campaign(out: Path, manifest: dict) -> None:
    """OutputError (one line) unless folder `out` holds a campaign of this config, seed and
    inputs (its campaign.json against `manifest`)."""
    path = out / MANIFEST
    try:
        old = json.loads(read_regular_bytes(path).decode("utf-8"))
    except FileNotFoundError:
        raise OutputError(f"--out {out}: holds no {MANIFEST} (not a campaign folder)") from None
    except (OSError, ValueError) as e:
        raise OutputError(f"--out {out}: {MANIFEST} is unreadable ({e}); give another folder") from None
    if not isinstance(old, dict) or old.get("format") != FORMAT:
        raise OutputError(f"--out {out}: {MANIFEST} is not a symgen campaign manifest; give another folder")
    for key in ("config_sha256", "seed"):
        if old.get(key) != manifest[key]:
            raise OutputError(f"--out {out}: holds a campaign with another {key.replace('_', ' ')} "
                              f"({old.get(key)!r}, now {manifest[key]!r}); give another folder to start a new one")
    if "inputs_sha256" in manifest and old.get("inputs_sha256") != manifest["inputs_sha256"]:
        raise OutputError(f"--out {out}: holds a campaign of other inputs (the base scenario or the robot "
                          "changed since it started, or it was started by an older symgen); give another folder "
                          "to start a new one")


def prepare(out: str | Path, manifest: dict, sch: pa.Schema | None = None) -> tuple[Path, bool, FolderLock]:
    """Check and create the campaign folder and take its lock; (path, resumed, lock), the
    lock held until its release(). `manifest` holds config_sha256, seed and inputs_sha256
    (the base scenario and robot too), compared with an existing campaign.json; `sch`, the
    result table's schema, with the columns of its part files (a symgen with other result
    columns started it: its runs would be counted as done but could not be read into the
    table)."""
    out = Path(out)
    if out.is_symlink() and not out.exists():
        raise OutputError(f"--out {out}: is a broken symbolic link")
    for parent in [out, *out.parents]:
        if parent.exists() and not parent.is_dir():
            what = "is a file, not a folder" if parent == out else f"cannot be created: {parent} is a file"
            raise OutputError(f"--out {out}: {what}")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise OutputError(f"--out {out}: cannot create the folder ({e.strerror or e})") from None
    if not os.access(out, os.W_OK | os.X_OK):
        raise OutputError(f"--out {out}: the folder is not writable")
    path = out / MANIFEST
    resumed = False
    for name, folder in OWN_NAMES:   # what the campaign writes: refused now, not after the runs
        p = out / name
        if p.exists() and p.is_dir() != folder:
            raise OutputError(f"--out {out}: {p} is a {'file' if folder else 'folder'}, where the campaign writes "
                              f"its {'folder' if folder else 'file'} {name}; move it away or give another folder")
    for p in [out / name for name, folder in OWN_NAMES if not folder] + part_files(out):
        # a FIFO is never read (a campaign blocked on its summary.json for good after its runs)
        if p.exists() and not p.is_dir() and not p.is_file():
            raise OutputError(f"--out {out}: {p} is not a regular file ({file_kind(p.stat().st_mode)}), where the "
                              "campaign keeps a file of its own; move it away or give another folder")
    if path.is_file():
        same_campaign(out, manifest)
        if sch is not None:
            for part in part_files(out):
                try:
                    names = pq.read_schema(pa.BufferReader(read_regular_bytes(part))).names
                except (OSError, ValueError, pa.ArrowException):
                    continue   # unreadable: its runs run again
                if names != sch.names:
                    missing = [c for c in sch.names if c not in names]
                    extra = [c for c in names if c not in sch.names]
                    what = "; ".join(x for x in (f"without {', '.join(missing)}" if missing else "",
                                                 f"with {', '.join(extra)}" if extra else "") if x) or "in another order"
                    raise OutputError(f"--out {out}: {part} holds another symgen's result columns ({what}): its runs "
                                      "cannot be merged with this one's; give another folder to start a new campaign")
        resumed = True
    elif any(p.name != LOCK or not _lone_lock(p) for p in out.iterdir()):   # a lock alone: a start that wrote nothing else
        raise OutputError(f"--out {out}: the folder is not empty and holds no {MANIFEST} (not a campaign "
                          "folder); give a new or empty folder (nothing is deleted)")
    lock = FolderLock(out)   # after the checks: a refused folder gets no lock file
    try:
        atomic_write_json(path, {"format": FORMAT, "version": VERSION, **manifest})
        (out / PARTS).mkdir(exist_ok=True)
    except OSError as e:
        lock.release()
        raise OutputError(f"--out {out}: cannot write ({e.strerror or e})") from None
    return out, resumed, lock


def schema(columns: list[str], int_columns: set) -> pa.Schema:
    types = {"status": pa.string(), "reason": pa.string(), "complete": pa.bool_()}
    return pa.schema([(c, types.get(c, pa.int64() if c in int_columns else pa.float64())) for c in columns])


def table(rows: list[dict], sch: pa.Schema) -> pa.Table:
    cols = {f.name: pa.array([r.get(f.name) for r in rows], type=f.type) for f in sch}
    return pa.table(cols, schema=sch)


def write_part(out: Path, rows: list[dict], sch: pa.Schema) -> Path:
    """One batch's rows as parts/part-FIRST-LAST.parquet (temp file + os.replace)."""
    idx = sorted(r["index"] for r in rows)
    path = Path(out) / PARTS / f"part-{idx[0]:09d}-{idx[-1]:09d}.parquet"
    buf = pa.BufferOutputStream()
    pq.write_table(table(sorted(rows, key=lambda r: r["index"]), sch), buf)
    return atomic_write_bytes(path, buf.getvalue().to_pybytes())


def read_part(path: Path, columns=None) -> pa.Table:
    """A part file's table, read by Python and parsed from memory: pyarrow's own file
    opening fails on a path that is not UTF-8 (a campaign --out of a non-UTF-8 name raised
    UnicodeEncodeError after its runs), and never waits on a FIFO (NotRegularFile, a
    ValueError)."""
    return pq.read_table(pa.BufferReader(read_regular_bytes(path)), columns=columns)


def part_files(out: Path) -> list[Path]:
    return sorted((Path(out) / PARTS).glob("part-*.parquet"))


def done_indices(out: Path) -> set[int]:
    """Run indices already in part files (an unreadable part is ignored: its runs rerun)."""
    done = set()
    for p in part_files(out):
        try:
            done.update(read_part(p, columns=["index"]).column("index").to_pylist())
        except (OSError, ValueError, pa.ArrowException):
            continue
    return done


def read_runs(out: Path, sch: pa.Schema, runs: int) -> pa.Table:
    """Every run < runs of the part files, one row per index (the first part holding it),
    sorted by index."""
    tables, seen = [], set()
    for p in part_files(out):
        try:
            t = read_part(p)
        except (OSError, ValueError, pa.ArrowException):
            continue
        if t.schema.names != sch.names:
            continue
        keep = [i for i, x in enumerate(t.column("index").to_pylist()) if x < runs and x not in seen]
        seen.update(t.column("index").to_pylist())
        if keep:
            tables.append(t.take(pa.array(keep)).cast(sch))
    if not tables:
        return sch.empty_table()
    t = pa.concat_tables(tables)
    return t.take(pc.sort_indices(t, [("index", "ascending")]))


def write_runs(out: Path, t: pa.Table) -> Path:
    buf = pa.BufferOutputStream()
    pq.write_table(t, buf)
    return atomic_write_bytes(Path(out) / "runs.parquet", buf.getvalue().to_pybytes())
