"""Sub-commands of ``visilab``; each module has ``register(subparsers)``."""

COMMAND_MODULES = []
