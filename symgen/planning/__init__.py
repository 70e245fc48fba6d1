"""Velocity-level Cartesian path planning (docs/planner.md): scenario files, the pure-Python
reference planner, the C backend bridge, outputs and figures."""
from .scenario import Scenario, ScenarioError, load_scenario  # noqa: F401
