"""Velocity-level Cartesian path planning (docs/planner.md): scenario files, the mode table,
running a scenario with the C runtime or the numpy reference (backends), outputs, figures
and the recorded C results (golden)."""
from .scenario import Scenario, ScenarioError, load_scenario  # noqa: F401
