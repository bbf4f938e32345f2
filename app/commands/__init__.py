"""Sub-commands of ``visilab``; each module has ``register(subparsers)``."""
from app.commands import dataset

COMMAND_MODULES = [dataset]
