"""A campaign's outputs from its part files: DIR/runs.parquet, DIR/summary.json, the figures
(DIR/figures/) and the worst runs (DIR/worst/run-NNNNNNN/scenario.toml, rerun alone with
`symgen plan`)."""
from __future__ import annotations

import functools
import math
import re
from pathlib import Path

import numpy as np
import pyarrow as pa

from ..fileio import read_json, read_regular_bytes, shell_word
from ..joints import display_scales
from ..planning.output import remove_stale
from ..robot import ROBOTS_DIR, load_robot, parse_robot_text
from ..rotations import matrix_to_euler_zyx, quat_to_euler_zyx_deg
from . import store
from .. import tomlw
from .runner import draw_columns, metric_columns, setup

QUANTILES = (0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99)
WORST_PER_KIND = 3
SUCCESS_BINS = 10


def _values(t: pa.Table, col: str) -> np.ndarray:
    return np.asarray(t.column(col).to_numpy(zero_copy_only=False), dtype=float)


def quantiles(t: pa.Table, cols: list[str]) -> dict:
    out = {}
    for c in cols:
        v = _values(t, c)
        v = v[np.isfinite(v)]
        if v.size == 0:
            out[c] = {"count": 0}
            continue
        q = np.quantile(v, QUANTILES)
        out[c] = {"count": int(v.size), "min": float(v.min()),
                  **{f"p{round(100 * p):02d}": float(x) for p, x in zip(QUANTILES, q)},
                  "max": float(v.max()), "mean": float(v.mean())}
    return out


def base_disturbance(t: pa.Table) -> np.ndarray:
    """max_j |base_euler_zyx_max_change_deg[j]| per run (deg): the planner's base-attitude
    disturbance."""
    if t.num_rows == 0:
        return np.zeros(0)
    v = np.abs(np.stack([_values(t, f"base_euler_zyx_max_change_deg[{j}]") for j in range(3)]))
    out = np.full(t.num_rows, np.nan)
    ok = np.isfinite(v).any(axis=0)
    out[ok] = np.nanmax(v[:, ok], axis=0)
    return out


def ee_error(cfg, t: pa.Table) -> tuple[str, np.ndarray]:
    """The end-effector error the campaign ranks by: final position error (m) when the base
    mode tracks position, else final orientation error (deg)."""
    name = "ee_final_position_error_m" if cfg.scenario.tracks_position else "ee_final_orientation_error_deg"
    return name, _values(t, name)


def _scenario_data(cfg, rs, robot_ref: str, default_ees: list[str]) -> dict:
    """The scenario file of run rs; `default_ees`: the end effectors of the robot file it
    names (robot_ref) when a scenario chooses none."""
    sc = rs.scenario
    scale = display_scales(sc.robot.joint_kinds)
    target = {}
    if sc.tracks_position:
        target["position"] = [float(x) for x in sc.p_target]
    if sc.tracks_orientation:
        target["orientation_euler_zyx_deg"] = [math.degrees(x) for x in matrix_to_euler_zyx(sc.R_target)]
    if sc.steers_base:
        target["base_euler_zyx_deg"] = [float(x) for x in quat_to_euler_zyx_deg(sc.quat_target)]
    solver = {"damping": sc.damping, "epsilon": sc.epsilon}
    if sc.damping == "constant":
        solver["lambda"] = sc.lam
    if sc.damping == "adaptive":
        solver["lambda_max"] = sc.lambda_max
    solver.update(integrator=sc.integrator, feedback_gain=sc.feedback_gain)
    # the base scenario's choice of end effectors, when it is not the robot file's own
    ees = {"end_effectors": list(sc.robot.end_effectors)} if list(sc.robot.end_effectors) != default_ees else {}
    return {
        "name": sc.name,
        "description": f"run {rs.index} of campaign {cfg.name} (seed {cfg.seed}), base scenario {cfg.scenario.name}",
        "robot": robot_ref, **ees, "mode": int(sc.mode),
        "initial": {"theta_deg": [float(x) for x in sc.theta0 * scale],
                    "base_euler_zyx_deg": [float(x) for x in quat_to_euler_zyx_deg(sc.quat0)]},
        "target": target,
        "timing": {"t_f": sc.t_f, "t_s": sc.t_s, "dt": sc.dt},
        "solver": solver,
    }


def run_files(cfg, index: int) -> tuple[dict[str, str], object]:
    """What `write_run_files` writes into a worst run's folder for run `index`: ({file name: text},
    the robot of its generated model folder or None when the planner's robot is the base
    robot's file)."""
    from .models import robot_text

    rs = setup(cfg, index)
    base = cfg.scenario.robot
    texts, generated = {}, None
    if rs.planner_robot is base:
        src = Path(str(base.source)).resolve()
        robot_ref = src.stem if src.parent == ROBOTS_DIR.resolve() else str(src)
        default_ees = _file_end_effectors(str(src), base.sha256)
    else:
        robot_ref = "robot.toml"
        texts["robot.toml"] = robot_text(rs.planner_robot)
        default_ees = list(parse_robot_text(texts["robot.toml"], "robot.toml").end_effectors)
        generated = rs.planner_robot
    texts["scenario.toml"] = tomlw.dumps(
        _scenario_data(cfg, rs, robot_ref, default_ees),
        f"symgen campaign {cfg.name}: run {index}, rerun alone with symgen plan")
    return texts, generated


class KeptUserFile(RuntimeError):
    """A worst run's file that the campaign would write holds something else (the user's)."""


@functools.lru_cache(maxsize=8)
def _file_end_effectors(path: str, sha256: str) -> list[str]:
    """The end effectors of the robot file `path` as it is loaded without a choice (sha256:
    the cache key of its content)."""
    return list(load_robot(path).end_effectors)


def check_run_files(cfg, index: int, folder: Path) -> tuple[dict[str, str], object]:
    """run_files(cfg, index); KeptUserFile when a file of them in `folder` holds something
    else than the campaign would write (an earlier write's file changed since: the user's)."""
    texts, robot = run_files(cfg, index)
    if folder.is_symlink() or (folder.exists() and not folder.is_dir()):
        raise KeptUserFile(f"{folder}: not a folder of the campaign's: kept (no rerun command; move it away)")
    for name, text in texts.items():
        p = folder / name
        if (p.exists() or p.is_symlink()) and not (p.is_file() and read_regular_bytes(p) == text.encode("utf-8")):
            raise KeptUserFile(f"{p}: changed since the campaign wrote it, or not the campaign's: kept (no rerun "
                               "command; move it away and write it again for one)")
    return texts, robot


def write_run_files(cfg, index: int, folder: Path, generated: bool = True) -> dict:
    """folder/scenario.toml of run `index` (+ robot.toml and generated/ when the planner's
    robot is not the base robot); returns {"scenario": path, "rerun": command}."""
    from .models import model_folder_name

    texts, robot = check_run_files(cfg, index, folder)
    folder.mkdir(parents=True, exist_ok=True)
    gen_dir = None
    if "robot.toml" in texts:
        store.atomic_write_text(folder / "robot.toml", texts["robot.toml"])
    if robot is not None and generated:
        from ..codegen.generator import generate, write_folder

        gen_dir = folder / model_folder_name(robot)
        write_folder(generate(robot), gen_dir)
    path = store.atomic_write_text(folder / "scenario.toml", texts["scenario.toml"])
    q = shell_word   # a command to paste into a shell: an --out with a space stays one word
    cmd = f"symgen plan --scenario {q(path)} --backend c --out {q(folder / 'plan')}"
    if gen_dir is not None:
        cmd += f" --generated-dir {q(gen_dir)}"
    return {"scenario": str(path), "rerun": cmd}


WORST_FOLDER = re.compile(r"run-(\d{7,})")


def remove_stale_worst(cfg, worst_dir: Path, keep) -> list[Path]:
    """The folders of worst runs an earlier finish wrote (worst/run-NNNNNNN) whose run is not
    among the worst now (`keep`: their indices; a rerun with fewer runs, or more): the files
    the campaign wrote there go, if unchanged (scenario.toml, robot.toml as the run's draw
    makes them again, the generated model folder by its manifest), and the folder if it is
    empty then; a file the user put or changed there (a `plan/` of the rerun command) stays.
    Returns the removed paths."""
    from ..codegen.output import remove_folder
    from .models import model_folder_name

    if worst_dir.is_symlink() or not worst_dir.is_dir():
        return []
    gone = []
    for folder in sorted(worst_dir.iterdir()):
        m = WORST_FOLDER.fullmatch(folder.name)
        if not m or int(m.group(1)) in keep or folder.is_symlink() or not folder.is_dir():
            continue
        try:
            texts, robot = run_files(cfg, int(m.group(1)))
        except Exception:   # the run's draw cannot be made again (its robot is invalid): its files stay
            continue
        for name, text in texts.items():
            p = folder / name
            if p.is_file() and not p.is_symlink() and read_regular_bytes(p) == text.encode("utf-8"):
                p.unlink()
                gone.append(p)
        if robot is not None:
            gone += remove_folder(folder / model_folder_name(robot))
        if not any(p.parent == folder or folder in p.parents for p in gone):
            continue   # nothing of the campaign's was there (a folder the user made): left as it is
        try:
            folder.rmdir()
            gone.append(folder)
        except OSError:
            pass   # it holds the user's files
    return gone


def worst_runs(cfg, t: pa.Table) -> list[dict]:
    """Failed runs first (by index), then the largest end-effector errors, then the largest
    base-attitude disturbances (planner, and replay when enabled): WORST_PER_KIND of each."""
    if t.num_rows == 0:
        return []
    idx = t.column("index").to_pylist()
    status = t.column("status").to_pylist()
    reason = t.column("reason").to_pylist()
    picks = []

    def add(rows, why):
        for r in rows[:WORST_PER_KIND]:
            if all(p["index"] != idx[r] for p in picks):
                picks.append({"index": int(idx[r]), "status": status[r], "reason": reason[r], "why": why})

    add([r for r in range(len(idx)) if status[r] != "OK"], "failed")
    name, err = ee_error(cfg, t)
    ranked = [int(r) for r in np.argsort(-np.nan_to_num(err, nan=-np.inf), kind="stable") if np.isfinite(err[r])]
    add(ranked, f"largest {name}")
    dist = base_disturbance(t)
    ranked = [int(r) for r in np.argsort(-np.nan_to_num(dist, nan=-np.inf), kind="stable") if np.isfinite(dist[r])]
    add(ranked, "largest base attitude disturbance (max |base_euler_zyx_max_change_deg|)")
    if cfg.replay.enabled:
        rep = _values(t, "replay.max_base_attitude_diff_deg")
        ranked = [int(r) for r in np.argsort(-np.nan_to_num(rep, nan=-np.inf), kind="stable") if np.isfinite(rep[r])]
        add(ranked, "largest replay.max_base_attitude_diff_deg (model error)")
    return picks


def previous_figures(out: Path) -> list[str]:
    """The figure files (names in out/figures) the campaign's previous summary.json lists."""
    summary = read_json(out / "summary.json")
    listed = summary.get("figures") if isinstance(summary, dict) else None
    if not isinstance(listed, list):
        return []
    return [Path(p).name for p in listed
            if isinstance(p, str) and Path(p).parent.name == "figures" and Path(p).suffix == ".png"]


def finish(cfg, out: Path, sch, engine: dict, figures: bool = True) -> dict:
    """runs.parquet, summary.json, figures and worst runs from the part files."""
    t = store.read_runs(out, sch, cfg.runs)
    store.write_runs(out, t)
    status = t.column("status").to_pylist()
    counts = {s: status.count(s) for s in sorted(set(status))}
    worst = worst_runs(cfg, t)
    remove_stale_worst(cfg, out / "worst", {w["index"] for w in worst})
    for w in worst:
        try:
            w.update(write_run_files(cfg, w["index"], out / "worst" / f"run-{w['index']:07d}"))
        except KeptUserFile as e:
            w.update(scenario=None, rerun=None, note=str(e))
        except Exception as e:   # e.g. the run's robot itself is invalid: nothing to rerun
            w.update(scenario=None, rerun=None, note=" ".join(f"no scenario file: {type(e).__name__}: {e}".split()))
    summary = {
        "campaign": cfg.name, "description": cfg.description, "config": cfg.source,
        "config_sha256": cfg.text_sha256, "base_scenario": cfg.scenario.name, "seed": cfg.seed,
        "runs_requested": cfg.runs, "runs_completed": t.num_rows,
        "status_counts": counts,
        "success_rate": counts.get("OK", 0) / t.num_rows if t.num_rows else None,
        "dispersed": draw_columns(cfg),
        "quantiles": quantiles(t, metric_columns(cfg)),
        "worst_runs": worst,
        "engine": engine,
    }
    written = []
    if figures and t.num_rows:
        from .figures import write_figures

        written = write_figures(cfg, t, out / "figures")
    remove_stale(out / "figures", previous_figures(out), written)   # e.g. after --no-figures
    summary["figures"] = [str(p) for p in written]
    store.atomic_write_json(out / "summary.json", summary)
    return summary
