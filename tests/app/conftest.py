"""GUI tests run the real app under a private Xvfb display."""
import os
import shutil
import subprocess
import sys

import pytest


@pytest.fixture(scope="session")
def display():
    """A display for the GUI: a private Xvfb server, started once for the session."""
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        pytest.fail("Xvfb is not installed: the GUI tests need it (bash .ci/setup installs it)")
    read_end, write_end = os.pipe()
    server = subprocess.Popen([xvfb, "-displayfd", str(write_end), "-screen", "0", "1600x1000x24", "-nolisten", "tcp"],
                              pass_fds=(write_end,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_end)
    with os.fdopen(read_end) as pipe:
        number = pipe.readline().strip()
    if not number:
        server.kill()
        pytest.fail("Xvfb did not start")
    yield f":{number}"
    server.terminate()
    server.wait(timeout=10)


@pytest.fixture
def run_visilab(display):
    """Run ``visilab ARGS`` as a user would, on the test display."""
    def run(*args, timeout=180):
        env = dict(os.environ, DISPLAY=display)
        return subprocess.run([sys.executable, "-m", "app.cli", *args], capture_output=True, text=True,
                              env=env, timeout=timeout)
    return run
