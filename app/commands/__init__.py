"""Sub-commands of ``visilab``; each module has ``register(subparsers)``."""
from . import bench, dataset, explain, gui, lessons, localization, probe, render, tree, window

COMMAND_MODULES = [render, probe, localization, explain, tree, dataset, bench, gui, lessons, window]
