"""A private Xvfb display, for running the real GUI where there is no screen (CI, benchmarks)."""
from __future__ import annotations

import contextlib
import os
import shutil
import subprocess

from .errors import CliError


@contextlib.contextmanager
def xvfb_display(screen: str = "1600x1000x24"):
    """Start Xvfb on a free display number; yields the ``DISPLAY`` value (e.g. ``":3"``)."""
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        raise CliError("Xvfb is not installed (Debian: apt-get install xvfb), and there is no display")
    read_end, write_end = os.pipe()
    # -noreset: an X server resets when its last client leaves, and a window opened during
    # the reset fails ("Failed to open display"): one GUI run after another hit it.
    server = subprocess.Popen([xvfb, "-displayfd", str(write_end), "-screen", "0", screen, "-nolisten", "tcp", "-noreset"],
                              pass_fds=(write_end,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_end)
    with os.fdopen(read_end) as pipe:
        number = pipe.readline().strip()
    try:
        if not number:
            raise CliError("Xvfb did not start")
        yield f":{number}"
    finally:
        server.terminate()
        server.wait(timeout=10)
