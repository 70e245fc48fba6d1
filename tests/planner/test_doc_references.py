"""The README, docs/*.md and the comments of the shipped scenario files name only files that
exist in the repository (a repository path like docs/xu2008.md or tests/gates/x.py, or a
bare *.md name found at the top level or in docs/). Placeholders (NAME, <robot>, *) and the
example file of an error message are not references."""
from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TOP = ("docs", "tests", "symgen", "runtime_c", "bench", "target", "fuzz", "tools", "generated")
PATH = re.compile(r"(?<![\w/.<{-])((?:%s)/[\w./-]*\w)" % "|".join(TOP))
MD = re.compile(r"(?<![\w/.-])([A-Za-z][\w-]*\.md)\b")
EXAMPLES = {"symgen/robots/bad.toml"}   # docs/robot-format.md: the file an example error message names


def _sources():
    yield ROOT / "README.md"
    yield from sorted((ROOT / "docs").glob("*.md"))
    yield from sorted((ROOT / "symgen" / "scenarios").glob("*.toml"))


def _missing(path: Path, root: Path = ROOT) -> list[str]:
    bad = []
    for i, line in enumerate(path.read_text().splitlines(), 1):
        if path.suffix == ".toml":
            if "#" not in line:
                continue
            line = line[line.index("#"):]   # comments only
        for m in PATH.finditer(line):
            ref = m.group(1).rstrip(".")
            if "NAME" in ref or any(c in ref for c in "*<>{}") or ref in EXAMPLES or ref.endswith("_runtime_c"):
                continue
            if not (root / ref).exists():
                bad.append(f"{path.relative_to(root)}:{i}: {ref}")
        for m in MD.finditer(line):
            if not any((d / m.group(1)).exists() for d in (root, root / "docs", path.parent)):
                bad.append(f"{path.relative_to(root)}:{i}: {m.group(1)}")
    return bad


def test_referenced_files_exist():
    missing = [b for p in _sources() for b in _missing(p)]
    assert not missing, "references to files not in the repository:\n" + "\n".join(missing)


def test_the_check_finds_a_missing_file(tmp_path):
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "xu2008.md").write_text("")
    f = tmp_path / "x.toml"
    f.write_text('a = 1   # see ROBOT.md and docs/nowhere.md\n# docs/xu2008.md is there\nb = "ROBOT.md"\n')
    assert [b.split(": ")[-1] for b in _missing(f, tmp_path)] == ["docs/nowhere.md", "ROBOT.md"]
