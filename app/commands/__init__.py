"""Sub-commands of ``visilab``; each module has ``register(subparsers)``."""
from app.commands import bench, gui, render

COMMAND_MODULES = [render, bench, gui]
