"""Sub-commands of ``visilab``; each module has ``register(subparsers)``."""
from visilab.app.commands import bench, dataset, gui, localization, probe, render, window

COMMAND_MODULES = [render, probe, localization, dataset, bench, gui, window]
