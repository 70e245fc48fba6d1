"""Write the seed corpus of fuzz/fuzz_planner.c into fuzz/corpus/ (committed).

    .venv/bin/python fuzz/make_seeds.py

One seed per paper scenario (the real configuration, 60 steps, with observe/path calls),
several planners stepped together (with a re-init mode switch, and with a model fault),
each also with RK4, with feedback, and with a model fault; plus edge cases: dt <= 0, bad
modes, NaN/Inf in the config, a singular pose (arm stretched: theta = 0) with the exact
solve, an unnormalised quaternion, a short path that runs to SYMGEN_ERR_DONE, NULL checks.
The format is documented at the top of fuzz_planner.c.
"""
from __future__ import annotations

import math
import struct
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from symgen.planning.scenario import load_scenario  # noqa: E402

DAMPING = {"constant": 1, "adaptive": 2, "none": 3}
INTEGRATOR = {"euler": 1, "rk4": 2}
NAN_TAG, INF_TAG = 5, 6


def val(x: float) -> bytes:
    return b"\x00" + struct.pack("<d", x)


def tag(t: int) -> bytes:
    return bytes([t])


def seed(sc, *, mode=None, damping=None, integrator=None, n=0, fault=0, steps=60, flags=0x10,
         fault_index=0, dt=None, t_f=None, t_s=None, K=None, theta0=None, quat0=None,
         override: dict | None = None) -> bytes:
    h = bytes([(mode if mode is not None else sc.mode) & 0xFF,
               (damping if damping is not None else DAMPING[sc.damping]) & 0xFF,
               (integrator if integrator is not None else INTEGRATOR[sc.integrator]) & 0xFF,
               n & 0xFF, fault & 0xFF, steps & 0xFF, flags & 0xFF, fault_index & 0xFF])
    vals = [dt if dt is not None else sc.dt, t_f if t_f is not None else sc.t_f,
            t_s if t_s is not None else sc.t_s, sc.lam, sc.epsilon, sc.lambda_max,
            K if K is not None else sc.feedback_gain]
    vals += list(sc.p_target)
    vals += list(sc.R_target.ravel(order="F"))
    vals += list(sc.quat_target)
    vals += list(theta0 if theta0 is not None else sc.theta0)
    vals += list(quat0 if quat0 is not None else sc.quat0)
    vals += list(sc.robot.lower_limits) + list(sc.robot.upper_limits) + list(sc.robot.rate_limits)
    vals += [0.01 * k for k in range(steps)]
    out = []
    for i, v in enumerate(vals):
        if override and i in override:
            out.append(override[i])
        else:
            out.append(val(float(v)))
    return h + b"".join(out)


def main() -> int:
    corpus = HERE / "corpus"
    corpus.mkdir(exist_ok=True)
    seeds: dict[str, bytes] = {}
    for name in ("paper-4.1", "paper-4.2", "paper-4.3", "paper-4.4", "paper-4.5"):
        sc = load_scenario(name)
        seeds[name] = seed(sc)
        seeds[name + "-rk4"] = seed(sc, integrator=2, steps=20)
        seeds[name + "-feedback"] = seed(sc, K=1.0, steps=30)
        seeds[name + "-fault-nan"] = seed(sc, fault=0x22, fault_index=3, steps=10)
    sc = load_scenario("paper-4.1")
    seeds["fault-eval-error"] = seed(sc, fault=0x11, steps=5)
    seeds["fault-huge"] = seed(sc, fault=0x04, steps=5)
    seeds["fault-zero-jacobian"] = seed(sc, fault=0x15, steps=5, damping=3)
    seeds["fault-tiny"] = seed(sc, fault=0x16, steps=5)
    seeds["dt-zero"] = seed(sc, dt=0.0)
    seeds["dt-negative"] = seed(sc, dt=-0.01)
    seeds["dt-nan"] = seed(sc, override={0: tag(NAN_TAG)})
    seeds["tf-inf"] = seed(sc, override={1: tag(INF_TAG)})
    seeds["mode-0"] = seed(sc, mode=0)
    seeds["mode-7"] = seed(sc, mode=7)
    seeds["damping-bad"] = seed(sc, damping=9)
    seeds["integrator-bad"] = seed(sc, integrator=-1)
    seeds["n-bad"] = seed(sc, n=0xFF)
    seeds["n-small"] = seed(sc, n=3)
    seeds["null-args"] = seed(sc, flags=0x18, steps=2)
    seeds["short-path-done"] = seed(sc, t_f=0.04, t_s=0.02, steps=10)
    seeds["quat-unnormalised"] = seed(sc, quat0=[1.0 + 5e-7, 0.0, 0.0, 0.0])
    seeds["quat-normalise-flag"] = seed(sc, quat0=[2.0, 1.0, 0.0, 0.0], flags=0x11)
    seeds["singular-exact"] = seed(sc, damping=3, theta0=[0.0] * 6, steps=10)
    seeds["singular-adaptive"] = seed(load_scenario("paper-4.3"), theta0=[0.0] * 6, steps=10)
    seeds["huge-target"] = seed(sc, override={7: tag(8)})
    # re-init half-way from the planner's own state (flag bit5), mode 1 + fault_index % 5
    seeds["reinit-alias-mode2"] = seed(sc, flags=0x30, steps=40, fault_index=1)
    # several planners (flag bit7): a second and third planner in mode 1 + (index / 5) % 5,
    # with a re-init mode switch of the first (bit5) half-way
    seeds["several-planners"] = seed(sc, flags=0xB0, steps=40, fault_index=1 + 5 * 3)
    seeds["several-planners-fault"] = seed(sc, flags=0x90, steps=20, fault=0x32, fault_index=2 + 5 * 1)
    seeds["reinit-alias-4.5-rk4"] = seed(load_scenario("paper-4.5"), integrator=2, flags=0x20, steps=20,
                                         fault_index=0)
    for k, v in seeds.items():
        (corpus / f"{k}.bin").write_bytes(v)
    print(f"{len(seeds)} seeds in {corpus}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
