"""The one compiler driver for the C runtime's shared libraries (what Python loads).

    lib = build_library("generated/xu2008")                      # runtime + the robot's model
    lib = build_library(None, extra_sources=["toy_model.c"], defines=["SYMGEN_TEST_MODES"])

Sources: runtime_c/sources.mk (the one list, SPEC C: lines matching `^\\s+(src/\\S+\\.c)`),
then the generated folder's .c files its manifest lists (generated_sources), then
extra_sources. Flags:
`cc -std=c99 -O2 -fPIC -shared -ffp-contract=off` (no FMA contraction: host results are
reproducible) and, when the compiler accepts it, -fno-semantic-interposition (LOCAL_BINDING),
-mavx on an x86-64 host with AVX (HOST_ISA, host_isa_flags: the same bits, faster),
-DSYMGEN_USE_FLOAT for precision "float", the build-size macros the generated
folder's manifest.json lists under "runtime_defines" (SYMGEN_MAX_N, SYMGEN_MAX_EE,
SYMGEN_MAX_M of a model above the runtime's defaults; a define given by the caller wins),
-D<define> for each define,
-I runtime_c/include -I runtime_c/src (+ the generated and extra folders), -lm.

The library lands in a cache folder (default: $SYMGEN_CACHE_DIR, else
$XDG_CACHE_HOME/symgen/cbind when that is absolute (the XDG rule), else
~/.cache/symgen/cbind; a relative $SYMGEN_CACHE_DIR is taken from the current folder once,
as an absolute path) under a name that holds a hash of the
compiler, the flags and the content of every source and header that goes in (by file name
in include-folder order, so two spellings of one folder give one key), so a repeated build
with nothing changed is a lookup, and a changed source gets a new file (ctypes never sees
two different libraries under one path). The .so is written to a temporary file in the same
folder, made readable as the umask allows (a cache shared by several users works for all of
them) and moved into place with os.replace (atomic). A cache folder that cannot be made or
written is a BuildError naming it.

The compiler is `cc` (or gcc), or $CC / the `cc` argument split as a shell would
(`CC="ccache gcc"`): find_compiler returns its words, and refuses options that change
floating-point results (VALUE_UNSAFE_FLAGS: -ffast-math, -Ofast, ...).
"""
from __future__ import annotations

import functools
import hashlib
import os
import platform
import re
import shlex
import shutil
import subprocess
import tempfile
from pathlib import Path



def _find_runtime_dir() -> Path:
    """runtime_c/ of the source checkout (also what an editable install uses) when this file
    is in one, else the copy a built wheel carries in the package (symgen/_runtime_c, put
    there by setup.py's build_py; when it is missing, runtime_sources names it in its error)."""
    here = Path(__file__).resolve()
    checkout = here.parents[2]
    if (checkout / "pyproject.toml").is_file() and (checkout / "runtime_c" / "sources.mk").is_file():
        return checkout / "runtime_c"
    return here.parents[1] / "_runtime_c"


RUNTIME_DIR = _find_runtime_dir()
SOURCE_LINE = re.compile(r"^\s+(src/\S+\.c)")
BASE_FLAGS = ("-std=c99", "-O2", "-fPIC", "-shared", "-ffp-contract=off")
# The library's calls to its own functions bind to its own definitions, as in a static
# firmware link: no other library may interpose them, so GCC and clang inline and call
# directly instead of through the PLT (xu2008 step: 8,222 -> 8,021 x86 instructions, -7 to -9%
# wall time; the results are the same bits: no value-changing optimisation). Added only when the
# compiler accepts it (_accepts).
LOCAL_BINDING = "-fno-semantic-interposition"
# On an x86-64 host whose CPU and kernel have AVX (Linux: "avx" among the flags of
# /proc/cpuinfo, which the kernel lists only when it saves the AVX state), the VEX encoding of
# the same scalar instructions: -16% step time (bench/flags_study.py, paper-4.1, variant O2
# against O2_sse2 in one process: 561 against 670 ns median; BENCHMARKS.md), the same bits
# (the same IEEE operations in the same order; -ffp-contract=off still forbids FMA;
# tests/runtime/test_cbind_planner.py compares run logs of both builds). The flag is in the
# cache key, so a host without AVX never loads such a library. SYMGEN_CBIND_PORTABLE=1 leaves
# it out, and so does a process under valgrind (_under_valgrind).
HOST_ISA = "-mavx"
DEFINE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(=[A-Za-z0-9_.+-]*)?$")


class BuildError(RuntimeError):
    """The runtime or a source is missing, or the compiler failed (its output attached)."""


def runtime_sources(runtime_dir: str | Path | None = None) -> list[Path]:
    """The runtime's C sources, from runtime_c/sources.mk (paths relative to runtime_c/)."""
    runtime = Path(runtime_dir) if runtime_dir is not None else RUNTIME_DIR
    mk = runtime / "sources.mk"
    if not mk.is_file():
        raise BuildError(f"{mk}: the runtime's source list is missing")
    sources = [runtime / m.group(1) for line in mk.read_text(encoding="utf-8").splitlines() if (m := SOURCE_LINE.match(line))]
    if not sources:
        raise BuildError(f"{mk}: no source lines (expected lines like '    src/symgen_planner.c \\')")
    missing = [str(s) for s in sources if not s.is_file()]
    if missing:
        raise BuildError(f"{mk}: listed sources do not exist: {', '.join(missing)}")
    return sources


CACHE_NAME_CHARS = 48   # of a robot's (or generated folder's) name in a cache file or folder name


def default_cache_dir() -> Path:
    """The libraries' cache folder (absolute): $SYMGEN_CACHE_DIR, else
    $XDG_CACHE_HOME/symgen/cbind, else ~/.cache/symgen/cbind."""
    if os.environ.get("SYMGEN_CACHE_DIR"):
        try:
            return Path(os.environ["SYMGEN_CACHE_DIR"]).expanduser().absolute()
        except RuntimeError:   # ~ with no home directory to expand it to
            raise BuildError(f"SYMGEN_CACHE_DIR={os.environ['SYMGEN_CACHE_DIR']}: no home directory to expand "
                             "~ to; give an absolute folder") from None
    xdg = os.environ.get("XDG_CACHE_HOME", "")
    # the XDG spec: a relative value is invalid and ignored (else the cache lands in the current folder)
    if os.path.isabs(xdg):
        base = Path(xdg)
    else:
        try:
            if os.environ.get("HOME", None) == "":   # HOME="": Path.home() is "/" then; the passwd entry's
                import pwd

                home = Path(pwd.getpwuid(os.getuid()).pw_dir)
            else:
                home = Path.home()
        except (RuntimeError, KeyError, ImportError):   # no $HOME and no passwd entry (a container's uid)
            home = None
        if home is None or not home.is_absolute():   # HOME="" too: not the current folder
            raise BuildError("no cache folder: $HOME is not set (or empty) and this user has no home directory; "
                             "set SYMGEN_CACHE_DIR (or XDG_CACHE_HOME) to a writable folder") from None
        base = home / ".cache"
    return (base / "symgen" / "cbind").absolute()


def model_cache_dir() -> Path:
    """The generated models' cache folder (symgen.planning.generated): inside
    $SYMGEN_CACHE_DIR when it is set ($SYMGEN_CACHE_DIR/generated), else beside the
    libraries' folder ($XDG_CACHE_HOME/symgen/generated, ~/.cache/symgen/generated)."""
    if os.environ.get("SYMGEN_CACHE_DIR"):
        return default_cache_dir() / "generated"
    return default_cache_dir().parent / "generated"


def cache_mode(directory: bool = False) -> int:
    """The permission bits of a new cache file (0o755 for a library or a folder, 0o644 for
    other files) as the process's umask allows."""
    from ..errors import process_umask

    return (0o755 if directory else 0o644) & ~process_umask()


# Compiler options that change IEEE results (value-unsafe optimisation, flush-to-zero,
# x87 excess precision): refused in $CC (gcc's -ffast-math also links crtfastmath, which sets
# flush-to-zero for the whole Python process that loads the library).
VALUE_UNSAFE_FLAGS = frozenset((
    "-ffast-math", "-Ofast", "-ffinite-math-only", "-funsafe-math-optimizations", "-fassociative-math",
    "-freciprocal-math", "-fno-signed-zeros", "-fno-honor-nans", "-fno-honor-infinities", "-fapprox-func",
    "-ffp-model=fast", "-ffp-model=aggressive", "-menable-unsafe-fp-math", "-mdaz-ftz", "-mfpmath=387",
    "--fast-math", "-fsingle-precision-constant"))


def find_compiler(cc: str | None = None) -> tuple[str, ...]:
    """The C compiler's command words: `cc` or $CC split as a shell would (a wrapper and
    its compiler, flags), else cc or gcc on PATH; BuildError when its program is not
    found."""
    spec = cc or os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    try:
        words = tuple(shlex.split(spec)) if spec else ()
    except ValueError as e:
        raise BuildError(f"the C compiler {spec!r} (CC): {e}") from None
    if not words or shutil.which(words[0]) is None:
        raise BuildError(f"no C compiler found ({spec or 'cc, gcc'}; set CC)")
    unsafe = [w for w in _option_words(words[1:]) if w in VALUE_UNSAFE_FLAGS]
    if unsafe:
        raise BuildError(f"the C compiler {spec!r} (CC): {unsafe[0]} changes the planner's floating-point results "
                         "(the runtime relies on IEEE arithmetic: its NaN checks, compensated sums and argument "
                         "reduction; docs/firmware-flags.md); remove it")
    return words


def _option_words(words, depth: int = 0) -> list[str]:
    """The options of `words`, response files (@FILE, as gcc reads them) expanded. The
    runtime's own guard (internal.h: __FAST_MATH__) refuses -ffast-math in any spelling
    at compile time as well."""
    out = []
    for w in words:
        if w.startswith("@") and depth < 8:
            try:
                out += _option_words(shlex.split(Path(w[1:]).read_text(encoding="utf-8")), depth + 1)
            except (OSError, ValueError):
                out.append(w)
        else:
            out.append(w)
    return out


def _words(compiler: str | tuple[str, ...]) -> tuple[str, ...]:
    """A compiler as its command words: find_compiler's tuple, or one program's path."""
    return (compiler,) if isinstance(compiler, str) else tuple(compiler)


@functools.lru_cache(maxsize=None)
def _accepts(compiler: str | tuple[str, ...], flag: str) -> bool:
    """Whether `compiler` (its words, or one program) compiles a C file with `flag` silently
    (once per process)."""
    try:
        proc = subprocess.run([*_words(compiler), flag, "-x", "c", "-c", "-o", os.devnull, "-"], input="int symgen_probe;\n",
                              capture_output=True, text=True)
    except OSError:
        return False
    return proc.returncode == 0 and not proc.stderr.strip()


def _cpu_has_avx(cpuinfo: str | Path = "/proc/cpuinfo") -> bool:
    """Whether the CPU flags in `cpuinfo` (Linux's format: "flags : ..." lines) include avx."""
    try:
        text = Path(cpuinfo).read_text(errors="replace")
    except OSError:
        return False
    for line in text.splitlines():
        key, sep, value = line.partition(":")
        if sep and key.strip() == "flags":
            return "avx" in value.split()
    return False


def _under_valgrind() -> bool:
    """Whether this process runs under valgrind (its preload libraries are in LD_PRELOAD):
    valgrind 3.19's decoder lacks some VEX forms that -mavx code holds (the register form of
    vmovq, for one) and stops the program with SIGILL."""
    return "vgpreload" in os.environ.get("LD_PRELOAD", "")


def host_isa_flags(compiler: str | tuple[str, ...]) -> list[str]:
    """[HOST_ISA] when this is an x86-64 host with AVX (_cpu_has_avx), the compiler accepts
    the flag, the process does not run under valgrind and SYMGEN_CBIND_PORTABLE is not set
    to a non-empty value other than 0; [] otherwise."""
    if os.environ.get("SYMGEN_CBIND_PORTABLE", "") not in ("", "0") or _under_valgrind():
        return []
    if platform.machine().lower() not in ("x86_64", "amd64") or not _cpu_has_avx():
        return []
    return [HOST_ISA] if _accepts(_words(compiler), HOST_ISA) else []


def complete_library(path: Path) -> bool:
    """Whether the cached library at `path` is whole: an ELF file as long as its headers say
    (the section header table and every loadable segment inside the file). A library cut
    short outside symgen (a full disk while copying a cache, a partial rsync) loaded and then
    crashed the process with SIGBUS on the first call into the missing pages; such a file is
    built again. A file that is not ELF counts as whole only where libraries are not ELF
    (macOS)."""
    import struct
    import sys

    try:
        with open(path, "rb") as f:
            head = f.read(64)
            size = os.fstat(f.fileno()).st_size
            if head[:4] != b"\x7fELF" or len(head) < 52:
                return head[:4] != b"\x7fELF" and sys.platform == "darwin"
            end = "<" if head[5] == 1 else ">"
            if head[4] == 2:   # ELF64
                phoff, shoff = struct.unpack_from(end + "QQ", head, 0x20)
                phentsize, phnum, shentsize, shnum = struct.unpack_from(end + "HHHH", head, 0x36)
                load = end + "IIQQQQ"   # p_type, p_flags, p_offset, p_vaddr, p_paddr, p_filesz
            else:              # ELF32
                phoff, shoff = struct.unpack_from(end + "II", head, 0x1C)
                phentsize, phnum, shentsize, shnum = struct.unpack_from(end + "HHHH", head, 0x2A)
                load = end + "IIIIII"   # p_type, p_offset, p_vaddr, p_paddr, p_filesz, p_memsz
            if shoff + shentsize * max(shnum, 1 if shoff else 0) > size or phoff + phentsize * phnum > size:
                return False
            f.seek(phoff)
            table = f.read(phentsize * phnum)
            for i in range(phnum):
                fields = struct.unpack_from(load, table, i * phentsize)
                offset, filesz = (fields[2], fields[5]) if head[4] == 2 else (fields[1], fields[4])
                if fields[0] == 1 and offset + filesz > size:   # PT_LOAD beyond the end
                    return False
            return True
    except (OSError, struct.error):
        return False


def _digest(compiler: tuple[str, ...], flags: list[str], files: list[Path]) -> str:
    # (the package's helpers imported here, not at the top: this module loads alone, as
    # tests/gates/test_install.py does in an installed layout)
    from ..fileio import NotRegularFile, read_regular_bytes

    h = hashlib.sha256()
    try:
        version = subprocess.run([*compiler, "--version"], capture_output=True, text=True).stdout
    except OSError as e:
        raise BuildError(f"the C compiler {' '.join(compiler)}: cannot run it ({e.strerror or e})") from None
    for part in [*compiler, version, *flags]:
        h.update(part.encode() + b"\0")
    for f in files:
        try:
            data = read_regular_bytes(f)
        except NotRegularFile as e:   # a FIFO named *.h in the folder waited for a writer for good
            raise BuildError(f"{f}: is not a regular file ({e.kind}); the build reads every source and header "
                             "there: move it away") from None
        h.update(f.name.encode() + b"\0" + data + b"\0")
    return h.hexdigest()[:20]


def manifest_defines(generated_dir: str | Path) -> list[str]:
    """NAME=VALUE of the build-size macros the generated folder's manifest asks for ([] when
    it has none or no readable manifest: the compiler then names what is missing)."""
    from ..fileio import read_json

    m = read_json(Path(generated_dir) / "manifest.json")
    defs = m.get("runtime_defines") if isinstance(m, dict) else None
    if not isinstance(defs, dict):
        return []
    return [f"{k}={int(v)}" for k, v in sorted(defs.items()) if isinstance(v, int) and DEFINE.match(f"{k}={v}")]


def generated_sources(gen: Path) -> list[Path]:
    """The C sources symgen wrote into the generated folder `gen`: the .c files its
    manifest.json lists (a user's own .c file beside them is not compiled in), sorted; every
    *.c when the folder has no readable manifest with a file list."""
    from ..fileio import read_json

    m = read_json(gen / "manifest.json")
    files = m.get("files") if isinstance(m, dict) else None
    if isinstance(files, dict):
        listed = sorted(gen / f for f in files if f.endswith(".c") and "/" not in f)
        for p in listed:   # else the library lacks part of the model ("undefined symbol ...")
            if not (p.exists() or p.is_symlink()):
                raise BuildError(f"{p}: missing, though the folder's manifest.json lists it; run `symgen "
                                 "generate` into the folder again")
            if not p.is_file():
                raise BuildError(f"{p}: is not a regular file, where symgen generated a C source; move it away, "
                                 "then run `symgen generate` into the folder again")
        return listed
    return sorted(gen.glob("*.c"))


def build_library(generated_dir: str | Path | None = None, *, precision: str = "double",
                  defines=(), extra_sources=(), cache_dir: str | Path | None = None,
                  runtime_dir: str | Path | None = None, cc: str | None = None, host_isa: bool = True) -> Path:
    """Compile (or find in the cache) the runtime + generated_dir/*.c + extra_sources into one
    shared library; returns its path. generated_dir None: the runtime (and extra_sources)
    only. defines: names or NAME=VALUE (e.g. "SYMGEN_TEST_MODES", "SYMGEN_MAX_N=6").
    host_isa False: without host_isa_flags (a library for valgrind, or for other hosts)."""
    if precision not in ("double", "float"):
        raise ValueError(f"precision must be 'double' or 'float', got {precision!r}")
    runtime = Path(runtime_dir) if runtime_dir is not None else RUNTIME_DIR
    sources = runtime_sources(runtime)
    includes = [runtime / "include", runtime / "src"]
    name = "symgen_runtime"
    if generated_dir is not None:
        gen = Path(generated_dir)
        gen_sources = generated_sources(gen)
        if not gen_sources:
            raise BuildError(f"{gen}: no C sources in the generated folder (run `symgen generate`)")
        sources += gen_sources
        includes.append(gen)
        name = gen.name
        given = {str(d).partition("=")[0] for d in defines}
        defines = [d for d in manifest_defines(gen) if d.partition("=")[0] not in given] + list(defines)
    for s in map(Path, extra_sources):
        if not s.is_file():
            raise BuildError(f"extra source {s} does not exist")
        sources.append(s)
        if s.parent not in includes:
            includes.append(s.parent)
    for d in defines:
        if not DEFINE.match(str(d)):
            raise ValueError(f"bad define {d!r} (expected NAME or NAME=VALUE)")
    compiler = find_compiler(cc)
    flags = list(BASE_FLAGS) + ([LOCAL_BINDING] if _accepts(compiler, LOCAL_BINDING) else []) \
        + (host_isa_flags(compiler) if host_isa else []) + (["-DSYMGEN_USE_FLOAT"] if precision == "float" else []) \
        + [f"-D{d}" for d in defines]
    # the headers by name in include-folder order (not by path: a folder's relative and
    # absolute spellings sort differently), each file once
    headers = list(dict.fromkeys(h.resolve() for d in includes for h in sorted(Path(d).glob("*.h"))))
    key = _digest(compiler, flags, sources + headers)
    out_dir = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    # the name only helps a person find it (the key identifies it): cut so that the library
    # and its temporary file stay within a file system's 255 bytes for a 200-character robot name
    lib = out_dir / f"lib{name[:CACHE_NAME_CHARS]}_{precision}-{key}.so"
    try:
        if lib.is_file() and complete_library(lib):
            return lib   # (a library cut short is built again and replaced below)
    except OSError as e:   # Python < 3.12 raises for a folder it may not enter
        raise BuildError(f"{out_dir}: cannot read the library cache ({e.strerror or e}; set SYMGEN_CACHE_DIR "
                         f"to a folder you can read and write)") from None
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{lib.stem}-", suffix=".so.tmp", dir=out_dir)
        os.close(fd)
    except OSError as e:
        raise BuildError(f"{out_dir}: cannot write the library cache ({e.strerror or e}; set SYMGEN_CACHE_DIR "
                         f"to a writable folder)") from None
    cmd = [*compiler, *flags, *[f"-I{p}" for p in includes], *map(str, sources), "-o", tmp, "-lm"]
    try:
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True)
        except OSError as e:
            raise BuildError(f"the C compiler {' '.join(compiler)}: cannot run it ({e.strerror or e})") from None
        if proc.returncode != 0:
            raise BuildError(f"compiling {lib.name} failed (exit status {proc.returncode}):\n{' '.join(cmd)}\n"
                             f"{proc.stderr}")
        try:
            os.chmod(tmp, cache_mode(directory=True))
            os.replace(tmp, lib)
        except OSError as e:
            raise BuildError(f"{out_dir}: cannot write the library cache ({e.strerror or e})") from None
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return lib
