"""``python -m origami_sym.cli``: the ``origami-sym`` command."""

import sys

from origami_sym.cli import main

sys.exit(main())
