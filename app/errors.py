"""The error the command line reports as one line (exit status 2), never a traceback."""


class CliError(Exception):
    """A problem with what the user asked for, or with what their machine offers."""
