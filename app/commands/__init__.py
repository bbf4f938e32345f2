"""Sub-commands of ``visilab``; each module has ``register(subparsers)``."""
from app.commands import bench, gui, render, window

COMMAND_MODULES = [render, bench, gui, window]
