"""symgen: symbolic free-floating space-robot models exported as flight-style C."""
from .robot import Robot, RobotError, load_robot  # noqa: F401
from .model import Model, build  # noqa: F401

__version__ = "0.1.0"
