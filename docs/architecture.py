"""Draw the data-flow diagram of docs/architecture.md: docs/architecture.svg and .png.

    .venv/bin/python docs/architecture.py

The picture is the same every run (no dates, fixed SVG ids), so it changes in git only
when this script does. Edit the boxes and arrows below, not the images.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch  # noqa: E402

OUT = Path(__file__).resolve().parent / "architecture"
W, H = 16.0, 10.4          # figure size (inches) = drawing units
BW, BH = 2.5, 1.55         # box size
COL = [0.35 + i * 3.15 for i in range(5)]   # box left edges
ROW = {"A": 7.75, "B": 4.85, "C": 1.95}      # box bottom edges

STAGE, USE, CHECK = "#dbe8f6", "#e3f1dc", "#eeeeee"   # fill: pipeline stage, consumer, check/measure
EDGE = {STAGE: "#3b6ea8", USE: "#4d8a3a", CHECK: "#777777"}

# key: (column, row, width in columns, fill, title, folder, what)
BOXES = {
    "file": (0, "A", 1, STAGE, "robot file", "symgen/robots/*.toml", "TOML: bodies, joints,\nlimits, end effector"),
    "robot": (1, "A", 1, STAGE, "validated robot", "symgen/robot.py + joints.py", "load_robot(): checked\nfields, joint kinds, sha256"),
    "model": (2, "A", 1, STAGE, "symbolic functions", "symgen/model.py", "build(robot): CasADi step\nterms, fk; Jg, Gv ... opt-in"),
    "gen": (3, "A", 1, STAGE, "generated C", "symgen/codegen, templates\n-> generated/<robot>/",
            "symgen generate: expr.c,\nmodel.c/.h, manifest.json"),
    "runtime": (4, "A", 1, STAGE, "C runtime", "runtime_c/", "symgen.h (one header),\ntask table, sources.mk"),
    "replay": (0, "B", 1, USE, "replay", "symgen/replay + mjcf.py", "MuJoCo physics,\ncomputed torque"),
    "nlp": (1, "B", 1, USE, "whole-path NLP", "symgen/nlp", "IPOPT on the CasADi\nfunctions, verified"),
    "plan": (2, "B", 1, USE, "planners", "symgen/planning", "scenarios, `symgen plan`,\nCSV, summary, figures"),
    "bind": (3, "B", 1, USE, "the one binding", "symgen/cbind", "builds + loads the runtime;\nsizes, modes, names from C"),
    "target": (4, "B", 1, USE, "firmware, fuzzing", "target/   fuzz/", "Cortex-M on QEMU,\nlibFuzzer on the API"),
    "runlog": (0, "C", 2, USE, "run log", "symgen/runlog.py",
               "runlog.npz: SI units, quaternions, the robot's path + sha256"),
    "ref": (2, "C", 1, CHECK, "references", "symgen/reference",
            "numpy / Pinocchio / MuJoCo\nmodels, numpy planner"),
    "bench": (3, "C", 2, CHECK, "benchmarks", "bench/  ->  BENCHMARKS.md",
              "the real C step, generated C, references\nand Pinocchio side by side, one process"),
}


def box(ax, key):
    c, r, span, fill, title, folder, what = BOXES[key]
    x, y, w = COL[c], ROW[r], BW + (span - 1) * 3.15
    ax.add_patch(FancyBboxPatch((x, y), w, BH, boxstyle="round,pad=0.02,rounding_size=0.12",
                                fc=fill, ec=EDGE[fill], lw=1.6))
    ax.text(x + w / 2, y + BH - 0.25, title, ha="center", va="center", fontsize=13, weight="bold")
    ax.text(x + w / 2, y + BH - 0.62, folder, ha="center", va="center", fontsize=9.5,
            family="monospace", color="#1d3557", linespacing=1.1)
    ax.text(x + w / 2, y + 0.38, what, ha="center", va="center", fontsize=9.5, color="#333333",
            linespacing=1.15)


def anchor(key, side, frac=0.5):
    c, r, span, *_ = BOXES[key]
    x, y, w = COL[c], ROW[r], BW + (span - 1) * 3.15
    return {"left": (x, y + BH * frac), "right": (x + w, y + BH * frac),
            "top": (x + w * frac, y + BH), "bottom": (x + w * frac, y)}[side]


def arrow(ax, a, b, label="", dashed=False, both=False, rad=0.0, label_at=0.5, dx=0.0, dy=0.12):
    ax.add_patch(FancyArrowPatch(a, b, arrowstyle="<|-|>" if both else "-|>", mutation_scale=16,
                                 lw=1.6, color="#555555" if dashed else "#222222",
                                 ls=(0, (4, 3)) if dashed else "-", connectionstyle=f"arc3,rad={rad}",
                                 shrinkA=2, shrinkB=2))
    if label:
        mx, my = a[0] + (b[0] - a[0]) * label_at + dx, a[1] + (b[1] - a[1]) * label_at + dy
        ax.text(mx, my, label, ha="center", va="bottom", fontsize=9, style="italic", color="#444444",
                bbox=dict(fc="white", ec="none", pad=0.8, alpha=0.85))


def main() -> None:
    plt.rcParams["svg.hashsalt"] = "symgen-architecture"
    plt.rcParams["svg.fonttype"] = "none"   # text stays text: small, searchable, diffable
    fig = plt.figure(figsize=(W, H))
    ax = fig.add_axes([0, 0, 1, 1])
    ax.set_xlim(0, W)
    ax.set_ylim(0, H)
    ax.axis("off")
    ax.text(0.35, H - 0.45, "symgen: data flow, and the folder that owns each stage", fontsize=17, weight="bold",
            va="center")
    ax.text(0.35, H - 0.9, "blue: the pipeline from a robot file to C   green: what uses it   grey: what "
            "checks or measures it   dashed: checks / measures", fontsize=10.5, color="#444444", va="center")
    for key in BOXES:
        box(ax, key)
    # the pipeline
    for a, b in (("file", "robot"), ("robot", "model"), ("model", "gen"), ("gen", "runtime")):
        arrow(ax, anchor(a, "right"), anchor(b, "left"))
    # users of the runtime
    arrow(ax, anchor("runtime", "bottom", 0.3), anchor("bind", "top", 0.7), "built + loaded by", label_at=0.5, dx=-0.75, dy=-0.1)
    arrow(ax, anchor("runtime", "bottom", 0.6), anchor("target", "top", 0.6), "compiled into", dx=0.55, dy=-0.1)
    arrow(ax, anchor("bind", "left"), anchor("plan", "right"), "backend\nc", dy=0.08)
    arrow(ax, anchor("ref", "top"), anchor("plan", "bottom"), "backend python", dx=0.05, dy=-0.05)
    arrow(ax, anchor("model", "bottom", 0.25), anchor("nlp", "top", 0.75), "CasADi functions",
          label_at=0.5, dx=-0.35, dy=0.0)
    arrow(ax, anchor("plan", "bottom", 0.2), anchor("runlog", "top", 0.9), "writes", label_at=0.5, dx=0.35, dy=-0.15)
    arrow(ax, anchor("runlog", "top", 0.55), anchor("nlp", "bottom", 0.35), "warm start / result", both=True,
          dx=0.05, dy=-0.1)
    arrow(ax, anchor("runlog", "top", 0.2), anchor("replay", "bottom", 0.4), "reads", dx=-0.05, dy=-0.1)
    # checks and measurements
    arrow(ax, anchor("bench", "left", 0.5), anchor("ref", "right", 0.5), "runs", dashed=True, dy=0.08)
    arrow(ax, anchor("bench", "top", 0.3), anchor("bind", "bottom", 0.5), "times", dashed=True, dx=0.35, dy=-0.1)
    arrow(ax, anchor("bench", "top", 0.78), anchor("target", "bottom", 0.5), "embeds target numbers", dashed=True,
          dx=0.0, dy=-0.1)
    # tests
    y = 0.45
    ax.add_patch(FancyBboxPatch((0.35, y), W - 0.7, 0.95, boxstyle="round,pad=0.02,rounding_size=0.12",
                                fc="#fff7e0", ec="#b08a2e", lw=1.4))
    ax.text(0.6, y + 0.62, "tests/  by layer", fontsize=12, weight="bold", va="center")
    ax.text(0.6, y + 0.27, "model  |  codegen  |  runtime (+ runtime_c/tests: C unit tests per module)  |  "
            "planner (C vs the numpy reference, golden run logs)  |  nlp  |  replay  |  gates (toolchain: "
            "sanitizers, valgrind, cppcheck, fuzzing, QEMU)", fontsize=9.5, va="center", color="#333333")
    for ext, kw in (("svg", {"metadata": {"Date": None}}), ("png", {"dpi": 100, "metadata": {"Software": None}})):
        fig.savefig(OUT.with_suffix(f".{ext}"), **kw)
    plt.close(fig)
    print(f"wrote {OUT}.svg and {OUT}.png")


if __name__ == "__main__":
    main()
