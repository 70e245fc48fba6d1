"""Replay settings shared by the simulator and the command line (no MuJoCo import here, so
`symgen` starts without it)."""

INTEGRATORS = ("rk4", "mujoco")
DEFAULT_PHYSICS_DT = 1e-3
# light PD loop on top of the computed torque (acceleration units: 1/s^2 and 1/s),
# natural frequency 10 rad/s, critically damped
DEFAULT_KP = 100.0
DEFAULT_KD = 20.0
