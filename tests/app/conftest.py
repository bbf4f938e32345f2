"""GUI tests run the real app under a private Xvfb display."""
import os
import subprocess
import sys

import pytest

from visilab.app.headless import xvfb_display


@pytest.fixture(scope="session")
def display():
    with xvfb_display() as name:
        yield name


@pytest.fixture(scope="session")
def gui_library(small_library):
    """The synthetic library the GUI tests open (2 x 30 frames at 160x120, seed 5)."""
    return small_library(5, 30)


@pytest.fixture
def run_visilab(display):
    """Run ``visilab ARGS`` as a user would, on the test display."""
    def run(*args, timeout=600):  # a cap for a loaded machine, not a speed check
        env = dict(os.environ, DISPLAY=display)
        return subprocess.run([sys.executable, "-m", "visilab", *args], capture_output=True, text=True,
                              env=env, timeout=timeout)
    return run
