"""`symgen generate --with-runtime` (symgen/codegen/bundle.py) and generated files in
subfolders (symgen/codegen/output.py): the runtime copy is exactly the runtime's build
inputs, listed with their hashes in the manifest; reruns with and without the copy replace
or remove only symgen's files; a user's file in the way is refused in one line. The copy
building in a firmware tree: tests/gates/test_generated_folder_builds.py."""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

from symgen.cbind.build import RUNTIME_DIR, runtime_sources
from symgen.cli import main
from symgen.codegen import bundle, output
from symgen.codegen.generator import GeneratedFile
from symgen.errors import OutputPathError


def _files(tag: str, runtime=False) -> list[GeneratedFile]:
    files = [GeneratedFile(n, f"/* {n} {tag} */\n") for n in ("arm_model.c", "arm_model.h")]
    manifest = {"generator": "symgen", "files": {f.name: hashlib.sha256(f.text.encode()).hexdigest() for f in files}}
    files.append(GeneratedFile("manifest.json", json.dumps(manifest, indent=2, sort_keys=True) + "\n"))
    return bundle.with_runtime(files, bundle.runtime_files()) if runtime else files


def _tree(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_the_copy_is_the_runtimes_build_inputs():
    copied = {f.name.removeprefix("symgen_runtime/"): f.text for f in bundle.runtime_files()}
    want = {p.relative_to(RUNTIME_DIR).as_posix() for p in runtime_sources()}
    want |= {p.relative_to(RUNTIME_DIR).as_posix() for p in (*RUNTIME_DIR.glob("include/*.h"),
                                                            *RUNTIME_DIR.glob("src/*.h"))}
    want |= {"sources.mk", "symgen_runtime.mk", "CMakeLists.txt", "README.md"}
    assert set(copied) == want
    assert all(copied[n] == (RUNTIME_DIR / n).read_text() for n in copied)
    assert not [n for n in copied if n.startswith("tests/") or n.endswith(".py")]


def test_manifest_lists_the_copy_with_hashes(tmp_path):
    out = tmp_path / "gen"
    output.write_folder(_files("a", runtime=True), out)
    m = json.loads((out / "manifest.json").read_text())
    assert m["runtime"] == "symgen_runtime"
    on_disk = {k: v for k, v in _tree(out).items() if k != "manifest.json"}
    assert set(m["files"]) == set(on_disk)
    assert all(m["files"][k] == hashlib.sha256(v).hexdigest() for k, v in on_disk.items())
    assert (out / "symgen_runtime" / "src" / "symgen_planner.c").is_file()


def test_rerun_without_the_copy_removes_it_but_keeps_a_users_file(tmp_path):
    out = tmp_path / "gen"
    output.write_folder(_files("a", runtime=True), out)
    output.write_folder(_files("b", runtime=True), out)                  # a rerun: replaced in place
    (out / "symgen_runtime" / "include" / "my_board.h").write_text("/* mine */\n")
    (out / "notes.txt").write_text("mine\n")
    output.write_folder(_files("c"), out)
    left = _tree(out)
    assert left["symgen_runtime/include/my_board.h"] == b"/* mine */\n" and left["notes.txt"] == b"mine\n"
    assert sorted(left) == ["arm_model.c", "arm_model.h", "manifest.json", "notes.txt",
                            "symgen_runtime/include/my_board.h"]
    assert sorted(p.name for p in (out / "symgen_runtime").iterdir()) == ["include"]   # src/ was emptied: gone
    (out / "symgen_runtime" / "include" / "my_board.h").unlink()
    output.write_folder(_files("d", runtime=True), out)
    output.write_folder(_files("e"), out)
    assert not (out / "symgen_runtime").exists()


def test_a_changed_runtime_file_is_not_overwritten(tmp_path):
    out = tmp_path / "gen"
    output.write_folder(_files("a", runtime=True), out)
    (out / "symgen_runtime" / "src" / "symgen_quat.c").write_text("/* my fix */\n")
    before = _tree(out)
    with pytest.raises(OutputPathError, match="symgen_runtime/src/symgen_quat.c was changed since symgen wrote it"):
        output.write_folder(_files("b"), out)
    assert _tree(out) == before


def test_a_users_file_where_the_copy_goes_is_refused_in_one_line(tmp_path, capsys):
    out = tmp_path / "gen"
    output.write_folder(_files("a"), out)
    (out / "symgen_runtime").write_text("my file\n")
    before = _tree(out)
    with pytest.raises(OutputPathError, match="symgen_runtime is not a folder; move it away first"):
        output.write_folder(_files("b", runtime=True), out)
    assert _tree(out) == before
    # the same from the command line: one line, nothing written
    gen = tmp_path / "xu"
    assert main(["generate", "xu2008", "--out", str(gen)]) == 0
    (gen / "symgen_runtime").write_text("my file\n")
    before = _tree(gen)
    capsys.readouterr()
    assert main(["generate", "xu2008", "--out", str(gen), "--with-runtime"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"symgen generate: --out {gen}: symgen_runtime is not a folder; move it away first"]
    assert _tree(gen) == before


@pytest.mark.parametrize("name", ["../x.c", "a/../x.c", "/etc/x", "a//x.c", "./x.c", "a\\x.c", ""])
def test_names_outside_the_folder_are_not_symgens(tmp_path, name):
    assert not output.valid_name(name)
    out = tmp_path / "gen"
    output.write_folder(_files("a"), out)
    m = json.loads((out / "manifest.json").read_text())
    m["files"][name] = "0" * 64
    (out / "manifest.json").write_text(json.dumps(m))
    with pytest.raises(OutputPathError, match="did not write"):
        output.write_folder(_files("b"), out)
    with pytest.raises(ValueError, match="not a file name"):
        output.write_folder([GeneratedFile(name, "x")], tmp_path / "other")
    assert not (tmp_path / "other").exists()


def test_an_installed_runtime_gives_the_same_copy(tmp_path):
    """From the runtime a wheel carries (setup.py's RUNTIME_FILES patterns, read without running
    setup.py), --with-runtime copies the same files as from the checkout's runtime_c/."""
    import ast
    import shutil

    root = RUNTIME_DIR.parent
    tree = ast.parse((root / "setup.py").read_text())
    (patterns,) = [ast.literal_eval(n.value) for n in tree.body if isinstance(n, ast.Assign)
                   and any(getattr(t, "id", "") == "RUNTIME_FILES" for t in n.targets)]
    installed = tmp_path / "site-packages" / "symgen" / "_runtime_c"
    for pattern in patterns:
        for p in RUNTIME_DIR.glob(pattern):
            (installed / p.relative_to(RUNTIME_DIR)).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(p, installed / p.relative_to(RUNTIME_DIR))
    from_wheel = {f.name: f.text for f in bundle.runtime_files(installed)}
    assert from_wheel == {f.name: f.text for f in bundle.runtime_files()}
