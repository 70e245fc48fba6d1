"""Writing an output file whole or not at all: the content goes to a temporary file in the
same folder, which replaces the path (os.replace) once it is complete. An interrupted or
failed write (Ctrl-C, a full disk) leaves the previous file, or none; a path that is a
symbolic link is replaced itself, never written through to the file it points at (a user's
file elsewhere). The file gets the permissions open() would give (0666 less the umask), not
mkstemp's 0600.

    with atomic_open(out / "trajectory.csv", "w") as f: f.write(...)
    atomic_write_bytes(out / "joints.png", png)
"""
from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from .errors import process_umask


@contextlib.contextmanager
def atomic_open(path, mode: str = "w"):
    """A file object for `path` ("w": UTF-8 text, "wb": bytes) that replaces it on success."""
    if mode not in ("w", "wb"):
        raise ValueError(f"mode must be 'w' or 'wb', got {mode!r}")
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}-", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, mode, **({"encoding": "utf-8"} if mode == "w" else {})) as f:
            yield f
        os.chmod(tmp, 0o666 & ~process_umask())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def atomic_write_bytes(path, data: bytes) -> Path:
    with atomic_open(path, "wb") as f:
        f.write(data)
    return Path(path)


def atomic_write_text(path, text: str) -> Path:
    with atomic_open(path, "w") as f:
        f.write(text)
    return Path(path)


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
