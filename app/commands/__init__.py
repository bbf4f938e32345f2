"""Sub-commands of ``visilab``; each module has ``register(subparsers)``."""
from app.commands import bench, dataset, gui, render, window

COMMAND_MODULES = [render, dataset, bench, gui, window]
