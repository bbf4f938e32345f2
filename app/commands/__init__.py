"""Sub-commands of ``visilab``; each module has ``register(subparsers)``."""
from app.commands import render

COMMAND_MODULES = [render]
