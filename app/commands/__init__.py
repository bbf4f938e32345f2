"""Sub-commands of ``visilab``; each module has ``register(subparsers)``."""
from app.commands import bench, render

COMMAND_MODULES = [render, bench]
