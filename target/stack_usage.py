"""Worst-case stack depth of a call tree, from gcc's -fstack-usage -fcallgraph-info=su output.

    python target/stack_usage.py --root symgen_planner_step --indirect xu2008_eval_terms \
        [--elf linked.elf --objdump arm-none-eabi-objdump] [--json] build/m4/obj/*.ci

Every function compiled by us has a .ci node "NAME\\nFILE:LINE:COL\\nN bytes (static)" and
edges to its callees. The worst case of a function is its own frame plus the largest worst
case of its callees. Calls through a function pointer ("__indirect_call") resolve to the
functions given with --indirect (the runtime's function pointers are the model's: its
eval_terms and its DLS kernels, given as a pattern such as 'xu2008_qr_*'). Callees without a .ci node (libm, libgcc, memcpy...) are measured from the
linked ELF's disassembly when --elf is given (push / vpush / sub sp per function, along its
bl and tail-call b targets); otherwise, or when the disassembly does not find them, they are
listed as unknown and the result is a lower bound (the script then exits 3).
A frame marked "dynamic" (alloca, VLA) or a recursive cycle makes the bound infinite (exit 4).
"""
from __future__ import annotations

import argparse
import fnmatch
import json
import re
import subprocess
import sys
from pathlib import Path

NODE_RE = re.compile(r'node:\s*\{\s*title:\s*"([^"]+)"\s*label:\s*"([^"]*)"(.*?)\}')
EDGE_RE = re.compile(r'edge:\s*\{\s*sourcename:\s*"([^"]+)"\s*targetname:\s*"([^"]+)"')
BYTES_RE = re.compile(r"(\d+) bytes \(([a-z,]+)\)")


class Graph:
    def __init__(self):
        self.frame: dict[str, int] = {}       # defined function -> own frame bytes
        self.kind: dict[str, str] = {}        # static / dynamic / dynamic,bounded
        self.where: dict[str, str] = {}
        self.calls: dict[str, set[str]] = {}  # defined function -> callee titles
        self.static_alias: dict[str, str] = {}  # "file.c:f" titles -> themselves

    def load_ci(self, path: Path) -> None:
        text = path.read_text()
        for title, label, _rest in NODE_RE.findall(text):
            m = BYTES_RE.search(label)
            if m:
                self.frame[title] = int(m.group(1))
                self.kind[title] = m.group(2)
                parts = label.split("\\n")
                self.where[title] = parts[1] if len(parts) > 1 else ""
                self.calls.setdefault(title, set())
        for src, dst in EDGE_RE.findall(text):
            self.calls.setdefault(src, set()).add(dst)


def elf_frames(elf: str, objdump: str) -> tuple[dict[str, int], dict[str, set[str]]]:
    """Own frame and callees of every function in a linked ARM (Thumb) ELF, from objdump."""
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], check=True,
                         capture_output=True, text=True).stdout
    frames: dict[str, int] = {}
    calls: dict[str, set[str]] = {}
    cur = None
    fn_re = re.compile(r"^[0-9a-f]+ <([^>]+)>:$")
    for line in out.splitlines():
        m = fn_re.match(line)
        if m:
            cur = m.group(1)
            frames.setdefault(cur, 0)
            calls.setdefault(cur, set())
            continue
        if cur is None or ":\t" not in line:
            continue
        ins = line.split(":\t", 1)[1].strip()
        op, _, args = ins.partition("\t")
        op = op.strip()
        args = args.split(";")[0].strip()
        if op in ("push", "push.w") or (op.startswith("stmdb") and args.startswith("sp!")):
            regs = args[args.find("{") + 1:args.find("}")]
            frames[cur] += 4 * _count_regs(regs)
        elif op.startswith("vpush") or (op.startswith("vstmdb") and args.startswith("sp!")):
            regs = args[args.find("{") + 1:args.find("}")]
            size = 8 if regs.strip().startswith("d") else 4
            frames[cur] += size * _count_regs(regs)
        elif op.startswith("sub") and re.match(r"sp,\s*(sp,\s*)?#", args):
            frames[cur] += int(args.split("#")[1].split()[0], 0)
        elif op.startswith("str") and re.search(r"\[sp, #-(\d+)\]!", args):
            frames[cur] += int(re.search(r"\[sp, #-(\d+)\]!", args).group(1))
        elif op in ("bl", "blx") or op.startswith("b"):
            t = re.search(r"<([^>+]+)(\+0x[0-9a-f]+)?>", args)
            if t and t.group(1) != cur and (op in ("bl", "blx") or t.group(2) is None):
                calls[cur].add(t.group(1))
    # aliases (memcpy = __aeabi_memcpy, cosf = _cosf ...): objdump labels each address
    # with one of its names; map every name nm knows to that label.
    labels = {}
    for line in out.splitlines():
        m = fn_re.match(line)
        if m:
            labels[int(line.split()[0], 16)] = m.group(1)
    nm = objdump[: -len("objdump")] + "nm" if objdump.endswith("objdump") else "nm"
    for line in subprocess.run([nm, elf], check=True, capture_output=True, text=True).stdout.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1] in "TtWw":
            label = labels.get(int(parts[0], 16) & ~1)
            if label is not None and parts[2] not in frames:
                frames[parts[2]] = frames[label]
                calls[parts[2]] = calls[label]
    return frames, calls


def _count_regs(regs: str) -> int:
    n = 0
    for part in regs.split(","):
        part = part.strip()
        if not part:
            continue
        if "-" in part:
            a, b = part.split("-")
            n += int(re.sub(r"\D", "", b)) - int(re.sub(r"\D", "", a)) + 1
        else:
            n += 1
    return n


def expand_indirect(graph: Graph, indirect: list[str]) -> list[str]:
    """--indirect names; one with a * or ? stands for every function of the graph whose name
    (a static function's title without its "file.c:") matches it (fnmatch), e.g. the
    generated DLS kernels `xu2008_qr_*`."""
    out: list[str] = []
    for pat in indirect:
        if any(ch in pat for ch in "*?["):
            out += sorted(t for t in graph.frame if fnmatch.fnmatchcase(t.rsplit(":", 1)[-1], pat))
        else:
            out.append(pat)
    return out


def worst(graph: Graph, root: str, indirect: list[str], elf: tuple | None):
    indirect = expand_indirect(graph, indirect)
    unknown: set[str] = set()
    problems: list[str] = []
    memo: dict[str, tuple[int, list[str]]] = {}

    def resolve(name: str) -> str | None:
        if name in graph.frame:
            return name
        for t in graph.frame:  # a static function seen by title "file.c:name"
            if t.endswith(":" + name):
                return t
        return None

    def elf_worst(name: str, stack: tuple) -> tuple[int, list[str]]:
        frames, calls = elf
        if name not in frames:
            unknown.add(name)
            return 0, [name + " (?)"]
        if name in stack:
            problems.append("recursion in library code: " + " -> ".join(stack + (name,)))
            return 0, [name]
        best, path = 0, []
        for c in calls[name]:
            d, p = elf_worst(c, stack + (name,))
            if d > best:
                best, path = d, p
        return frames[name] + best, [f"{name} ({frames[name]}, disasm)"] + path

    def go(title: str, stack: tuple) -> tuple[int, list[str]]:
        if title in memo:
            return memo[title]
        if title in stack:
            problems.append("recursion: " + " -> ".join(stack + (title,)))
            return 0, [title]
        own = graph.frame[title]
        if graph.kind[title] != "static":
            problems.append(f"{title}: frame is {graph.kind[title]}")
        best, path = 0, []
        for callee in sorted(graph.calls.get(title, ())):
            targets = indirect if callee == "__indirect_call" else [callee]
            if callee == "__indirect_call" and not indirect:
                unknown.add(f"indirect call in {title}")
            for t in targets:
                r = resolve(t)
                if r is not None:
                    d, p = go(r, stack + (title,))
                elif elf is not None:
                    d, p = elf_worst(t, ())
                else:
                    unknown.add(t)
                    d, p = 0, [t + " (?)"]
                if d > best:
                    best, path = d, p
        memo[title] = (own + best, [f"{title} ({own})"] + path)
        return memo[title]

    r = resolve(root)
    if r is None:
        raise SystemExit(f"stack_usage.py: no .ci node for {root}")
    depth, path = go(r, ())
    return depth, path, sorted(unknown), problems


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ci", nargs="+", type=Path)
    ap.add_argument("--root", required=True, action="append")
    ap.add_argument("--indirect", action="append", default=[])
    ap.add_argument("--elf")
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    g = Graph()
    for p in a.ci:
        g.load_ci(p)
    elf = elf_frames(a.elf, a.objdump) if a.elf else None
    result = {}
    rc = 0
    for root in a.root:
        depth, path, unknown, problems = worst(g, root, a.indirect, elf)
        result[root] = {"bytes": depth, "path": path, "unknown": unknown, "problems": problems}
        if problems:
            rc = 4
        elif unknown and rc == 0:
            rc = 3
    if a.json:
        print(json.dumps(result, indent=2))
    else:
        for root, r in result.items():
            print(f"{root}: {r['bytes']} bytes worst case")
            for step in r["path"]:
                print("   ", step)
            for u in r["unknown"]:
                print("    unknown:", u)
            for p in r["problems"]:
                print("    PROBLEM:", p)
    return rc


if __name__ == "__main__":
    sys.exit(main())
