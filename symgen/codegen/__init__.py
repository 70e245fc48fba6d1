"""Code generation: CasADi writes the expression code, Jinja2 renders the glue;
`write_folder` writes it without touching files symgen did not write."""
from .generator import CodegenError, GeneratedFile, generate  # noqa: F401
from .output import write_folder  # noqa: F401
