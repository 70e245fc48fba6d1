"""`python -m symgen ...`: the same as the `symgen` command."""
import sys

from .cli import main

sys.exit(main())
