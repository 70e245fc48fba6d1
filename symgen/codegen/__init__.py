"""Code generation: CasADi writes the expression code, Jinja2 renders the glue."""
from .generator import generate, GeneratedFile  # noqa: F401
