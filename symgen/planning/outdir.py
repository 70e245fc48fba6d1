"""The --out folder of `symgen plan` (and symgen.demo), checked before anything runs or is
written: a file, a path under a file or a broken link, or a folder that cannot be written
gives OutDirError, one line naming the option, the path and why.

(The codegen helper's symgen/errors.py `check_output_folder` does the same for every
command; once it is on main this module becomes a call to it.)
"""
from __future__ import annotations

import os
from pathlib import Path


class OutDirError(ValueError):
    def __init__(self, option: str, path, why: str):
        self.option, self.path, self.why = option, str(path), why
        super().__init__(f"{option} {path}: {why}")


def check_out_dir(path, option: str = "--out") -> Path:
    """The existing folder `path` is or would be created in; OutDirError when it cannot be."""
    path = Path(path)
    if path.is_symlink() and not path.exists():
        raise OutDirError(option, path, "is a broken symbolic link")
    if path.exists() and not path.is_dir():
        raise OutDirError(option, path, "is a file, not a folder")
    folder = path if path.exists() else None
    if folder is None:
        for parent in path.absolute().parents:
            if parent.is_symlink() and not parent.exists():
                raise OutDirError(option, path, f"{parent} is a broken symbolic link")
            if parent.exists():
                if not parent.is_dir():
                    raise OutDirError(option, path, f"{parent} is a file, not a folder")
                folder = parent
                break
    if folder is None or not os.access(folder, os.W_OK | os.X_OK):
        raise OutDirError(option, path, "folder is not writable" if folder == path else
                          f"folder {folder} is not writable")
    return folder
