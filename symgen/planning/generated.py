"""Which generated model folder the C backend builds with (docs/planner.md "The generated
model folder").

    folder, how = find_generated(sc, "float")                 # search order below
    folder, how = find_generated(sc, "double", "my/xu2008")   # a given folder, checked

With a folder given (`symgen plan --generated-dir DIR`) that folder is used. Otherwise the
first of these that exists, for folder name F = <robot> (double) or <robot>_float (float),
the names `symgen generate` and the repository use:

1. <scenario file's folder>/generated/F
2. <robot file's folder>/generated/F (when the robot file lives elsewhere)
3. <repository>/generated/F, when symgen runs from a checkout and that folder was generated
   from this very robot (its content sha256; the shipped robots): a same-named robot of one's
   own skips it
4. the user cache, <cache>/generated/F-<robot content sha256[:16]>-<end effectors' sha256[:8]>-<symgen
   version>-<generator sha256[:12]>, generated there on first use (<cache>/generated: $SYMGEN_CACHE_DIR/generated,
   else $XDG_CACHE_HOME/symgen/generated, else ~/.cache/symgen/generated;
   symgen.cbind.build.model_cache_dir), so a robot of one's own plans with the C backend
   without a `symgen generate` step. A cache folder that cannot be written is a
   GeneratedError naming it.

A folder found in steps 1-3 whose manifest records other end effectors (or another order) is
skipped: it is the model of the scenarios that select those (a scenario planning one arm of a
two-arm robot whose generated/F holds both), and this scenario's model is the next folder's,
the cache's at the latest. A folder given, or found in steps 1-2, must be symgen's output for
this robot, end-effector selection and precision (its manifest.json's robot,
robot_content_sha256 (robot_sha256 in an older manifest without it), end_effectors and precision: a robot file edited only in
comments, line endings or layout keeps its folder); otherwise GeneratedError, one line
saying what differs and how to fix it. Nothing is written except the cache entry of step 4.
"""
from __future__ import annotations

import functools
import hashlib
import json
import os
import shlex
import shutil
import tempfile
from pathlib import Path

from .. import __version__
from ..fileio import NotRegularFile, read_json, read_regular_bytes, shell_word
from .scenario import Scenario

REPO_ROOT = Path(__file__).resolve().parents[2]
PRECISIONS = ("double", "float")


class GeneratedError(RuntimeError):
    """A generated folder is missing, not symgen's, stale or of the other precision."""


def folder_name(robot_name: str, precision: str) -> str:
    return robot_name if precision == "double" else f"{robot_name}_float"


def in_checkout() -> bool:
    """True when symgen runs from its source tree (not an installed copy)."""
    return (REPO_ROOT / "pyproject.toml").is_file() and (REPO_ROOT / "runtime_c").is_dir()


def cache_root() -> Path:
    from ..cbind.build import model_cache_dir

    return model_cache_dir()


def candidates(sc: Scenario, precision: str) -> list[Path]:
    """The search order (steps 1-3) for the scenario's robot and `precision`."""
    name = folder_name(sc.robot.name, precision)
    out = []
    if sc.source and Path(sc.source).is_file():
        out.append(Path(sc.source).resolve().parent / "generated" / name)
    if sc.robot.source and Path(str(sc.robot.source)).is_file():
        out.append(Path(str(sc.robot.source)).resolve().parent / "generated" / name)
    if in_checkout():
        out.append(REPO_ROOT / "generated" / name)
    seen, unique = set(), []
    for p in out:
        if p not in seen:
            seen.add(p)
            unique.append(p)
    return unique


def check_folder(folder: Path, sc: Scenario, precision: str) -> None:
    """GeneratedError unless `folder` is symgen's output for this robot and precision."""
    robot = sc.robot
    # the command as one to paste into a shell (a path with a space, a name with a quote)
    ee_opts = "".join(f" --end-effector{'=' if e.startswith('-') else ' '}{shlex.quote(e)}" for e in robot.end_effectors)
    src, where = shell_word(robot.source), shell_word(folder)
    if not folder.is_dir():
        raise GeneratedError(f"{folder}: no such folder (make it with `symgen generate {src} "
                             f"--out {where}{' --precision float' if precision == 'float' else ''}{ee_opts}`)")
    manifest = folder / "manifest.json"
    try:
        meta = json.loads(read_regular_bytes(manifest).decode("utf-8"))
    except (OSError, ValueError) as e:
        if isinstance(e, NotRegularFile):
            raise
        raise GeneratedError(f"{manifest}: not a symgen generated folder (manifest.json unreadable: "
                             f"{getattr(e, 'strerror', None) or e})") from None
    if not isinstance(meta, dict):
        raise GeneratedError(f"{manifest}: not a symgen generated folder (manifest.json is not an object)")
    regen = f"regenerate it: symgen generate {src} --out {where} --precision {precision}{ee_opts}"
    if meta.get("robot") != robot.name:
        raise GeneratedError(f"{folder}: generated for robot {meta.get('robot')!r}, the scenario's robot is "
                             f"{robot.name!r}")
    if meta.get("precision") != precision:
        # the folder is a model of the other precision (a firmware may build with it): the fix
        # writes this precision's next to it, never over it (an audit's double folder)
        beside = shell_word(folder.parent / folder_name(robot.name, precision))
        if beside == where:
            beside = shell_word(folder.parent / f"{folder.name}_{precision}")
        raise GeneratedError(f"{folder}: generated in {meta.get('precision')} precision, --precision {precision} "
                             f"asked for (pass --precision {meta.get('precision')}, or write a {precision} model "
                             f"beside it: symgen generate {src} --out {beside} --precision {precision}{ee_opts})")
    content = meta.get("robot_content_sha256")
    # the model is the Robot's: a robot file that differs only in comments, line endings or
    # layout (the same content) keeps its folder; a manifest without the content hash (an
    # older symgen's) is compared by the file's bytes
    if (robot.sha256 and meta.get("robot_sha256") != robot.sha256
            and (content is None or content != robot.content_sha256())):
        raise GeneratedError(f"{folder}: stale, generated from another version of {robot.source} "
                             f"(robot sha256 {str(meta.get('robot_sha256'))[:12]}..., the file's is "
                             f"{robot.sha256[:12]}...): {regen}")
    have = meta.get("end_effectors")
    if have != list(robot.end_effectors):
        listed = ", ".join(map(str, have)) if isinstance(have, list) else repr(have)
        what = ("records no end effectors (an older symgen's)" if have is None
                else f"was generated for the end effectors {listed}")
        # the folder is the model of its own selection (other scenarios may plan with it): the
        # fix writes this selection's model elsewhere, never over it
        other = shell_word(folder.parent / (folder.name + "_" + "_".join(robot.end_effectors)))
        raise GeneratedError(f"{folder}: {what}, the scenario's are {', '.join(robot.end_effectors)} (in this "
                             f"order): plan without --generated-dir (the cache gets this selection's model), or "
                             f"write one elsewhere: symgen generate {src} --out {other} --precision {precision}{ee_opts}")
    if content is not None and content != robot.content_sha256():
        raise GeneratedError(f"{folder}: generated from another {robot.name} than the scenario's (the same file, "
                             f"sha256 {str(robot.sha256)[:12]}..., but the Robot was changed since it was loaded): "
                             f"{regen}")


def _manifest_get(folder: Path, key: str):
    """manifest.json's `key` (None when the folder has no readable manifest)."""
    m = read_json(Path(folder) / "manifest.json")
    return m.get(key) if isinstance(m, dict) else None


def folder_precision(folder) -> str | None:
    """The precision a generated folder's manifest records (None: unknown)."""
    p = _manifest_get(folder, "precision")
    return p if p in PRECISIONS else None


PACKAGE = Path(__file__).resolve().parents[1]


@functools.lru_cache(maxsize=None)
def generator_sha256(pkg: Path = PACKAGE) -> str:
    """sha256 of the symgen package's own source (its .py and template files, by relative
    path): a checkout or a development install whose model code changed without a version
    bump must not plan with a model its earlier code wrote into the cache."""
    h = hashlib.sha256()
    for f in sorted(p for p in pkg.rglob("*") if p.suffix in (".py", ".jinja") and "__pycache__" not in p.parts):
        h.update(f.relative_to(pkg).as_posix().encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()


def generate_cached(sc: Scenario, precision: str) -> Path:
    """The robot's model generated into the user cache (once per robot file, precision,
    symgen version and source; written to a temporary folder and renamed into place)."""
    from ..cbind.build import CACHE_NAME_CHARS, cache_mode
    from ..codegen.generator import generate

    root = cache_root()
    ees = hashlib.sha256("\0".join(sc.robot.end_effectors).encode()).hexdigest()[:8]   # the selection, in order
    # keyed by the Robot's content: a Robot changed in Python (or one without a file) is not
    # another Robot's model
    # the name cut (CACHE_NAME_CHARS; the hashes identify the entry): a 200-character robot
    # name stays within a file system's 255 bytes, the temporary folder's too
    final = root / (f"{folder_name(sc.robot.name[:CACHE_NAME_CHARS], precision)}-{sc.robot.content_sha256()[:16]}-"
                    f"{ees}-{__version__}-{generator_sha256()[:12]}")
    try:
        if (final / "manifest.json").is_file():
            return final
    except OSError as e:   # Python < 3.12 raises for a folder it may not enter
        raise GeneratedError(f"{root}: cannot read the model cache ({e.strerror or e}; set SYMGEN_CACHE_DIR to "
                             f"a folder you can read and write, or pass --generated-dir)") from None
    files = generate(sc.robot, precision)   # before anything is written (a CodegenError writes nothing)
    try:
        root.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{final.name}-", dir=root))
    except OSError as e:
        raise GeneratedError(f"{root}: cannot write the model cache ({e.strerror or e}; set SYMGEN_CACHE_DIR to "
                             f"a writable folder, or pass --generated-dir)") from None
    try:
        for f in files:
            (tmp / f.name).write_text(f.text, encoding="utf-8")
            os.chmod(tmp / f.name, cache_mode())
        os.chmod(tmp, cache_mode(directory=True))   # mkdtemp makes it 0700: readable by every user of a shared cache
        try:
            os.rename(tmp, final)
        except OSError:
            if not (final / "manifest.json").is_file():   # not another process's finished copy
                raise
    except OSError as e:
        raise GeneratedError(f"{root}: cannot write the model cache ({e.strerror or e})") from None
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return final


def find_generated(sc: Scenario, precision: str = "double", given: str | Path | None = None) -> tuple[Path, str]:
    """(folder, how it was found): `given` checked, else the search order of the module doc."""
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {', '.join(PRECISIONS)}, got {precision!r}")
    if given is not None:
        folder = Path(given)
        check_folder(folder, sc, precision)
        return folder, "--generated-dir"
    checkout = REPO_ROOT / "generated"
    for folder in candidates(sc, precision):
        if not folder.is_dir():
            continue
        if folder.parent == checkout and _manifest_get(folder, "robot_content_sha256") != sc.robot.content_sha256():
            continue   # the repository's model of another robot file of that name (e.g. an edited copy), or
            # of a Robot changed in Python
        ees = _manifest_get(folder, "end_effectors")
        if isinstance(ees, list) and ees != list(sc.robot.end_effectors):
            continue   # a model of other end effectors (the robot file's two arms, the scenario one of
            # them): the scenarios that select those plan with it, this one with the next folder's
        check_folder(folder, sc, precision)
        return folder, "found"
    folder = generate_cached(sc, precision)
    check_folder(folder, sc, precision)
    return folder, "generated into the cache"
