"""Sub-commands of ``visilab``; each module has ``register(subparsers)``."""
from app.commands import localization

COMMAND_MODULES = [localization]
