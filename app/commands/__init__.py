"""Sub-commands of ``visilab``; each module has ``register(subparsers)``."""
from visilab.app.commands import bench, dataset, explain, gui, localization, probe, render, window

COMMAND_MODULES = [render, probe, localization, explain, dataset, bench, gui, window]
