"""``python -m origami_sym.codegen [DESIGN ...] [--quantity NAME ...] [--check]``."""

import sys

from origami_sym.codegen.cli import main

sys.exit(main())
