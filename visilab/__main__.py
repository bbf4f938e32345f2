"""``python -m visilab``: the same as the ``visilab`` command."""
import sys

from visilab.app.cli import main

sys.exit(main())
