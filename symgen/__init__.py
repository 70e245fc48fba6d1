"""symgen: symbolic free-floating space-robot models exported as flight-style C.

`symgen.Robot`, `RobotError`, `load_robot` (symgen.robot) and `Model`, `build`
(symgen.model) are imported on first use: the `symgen` command starts with nothing heavier
than its own module loaded, so a Ctrl-C while numpy and CasADi load is its one-line
"interrupted" (symgen.cli.main), not an import traceback."""
import importlib
import importlib.util

__version__ = "0.1.0"

_LAZY = {"Robot": ".robot", "RobotError": ".robot", "load_robot": ".robot", "Model": ".model", "build": ".model"}
__all__ = sorted(_LAZY) + ["__version__"]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name], __name__), name)
        globals()[name] = value
        return value
    # a submodule (symgen.robot, symgen.errors, ...): `import symgen` then `symgen.robot.X`
    # works as it did when this module imported them
    if not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
