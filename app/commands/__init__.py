"""Sub-commands of ``visilab``; each module has ``register(subparsers)``."""
from visilab.app.commands import bench, dataset, gui, localization, render, window

COMMAND_MODULES = [render, localization, dataset, bench, gui, window]
