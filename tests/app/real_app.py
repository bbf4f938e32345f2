"""A running ``visilab gui`` driven by real input events (xdotool on Xvfb), reading what is where
from ``--describe``: shared by the real-click and the lecture tests."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import numpy as np
from PIL import ImageGrab


class App:
    """A running ``visilab gui`` on the test display, its description, and a mouse."""

    def __init__(self, display, tmp_path, *args, cache=None):
        """``cache``: the folder trained models are kept in (default: one of this test's own)."""
        self.display, self.describe = display, tmp_path / "describe.json"
        env = dict(os.environ, DISPLAY=display, VISILAB_CACHE_DIR=str(cache or tmp_path / "cache"))
        self.process = subprocess.Popen([sys.executable, "-m", "visilab", "gui", "--describe", str(self.describe), *args],
                                        env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path)
        self.wait_for(lambda d: True, what="the first description", timeout=120)

    def read(self) -> dict | None:
        try:
            return json.loads(self.describe.read_text())
        except (OSError, ValueError):
            return None

    def wait_for(self, condition, what: str, timeout: float = 20.0) -> dict:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            assert self.process.poll() is None, f"the app ended: {self.process.stderr.read()[-2000:]}"
            description = self.read()
            if description is not None and condition(description):
                return description
            time.sleep(0.1)
        raise AssertionError(f"timed out waiting for {what}; last description: {self.read() and self.read()['labs']}")

    def widget(self, label: str, kind: str) -> dict:
        matches = [w for w in self.read()["widgets"] if w["label"] == label and w["kind"] == kind]
        assert matches, f"no {kind} {label!r} on screen"
        return matches[0]

    def click(self, label: str, kind: str, at: float | None = None) -> None:
        """Click a widget as a person would: its box, the centre of its rect, or ``at`` of a slider's length."""
        widget = self.widget(label, kind)
        assert widget["visible"] or kind == "combo item", f"{kind} {label!r} is not visible"
        window = self.read()["window"]
        x, y, w, h = widget.get("frame", widget["rect"])
        if at is not None:
            point = (x + at * w, y + h / 2)
        else:
            point = widget.get("click") or (x + w / 2, y + h / 2)
        screen = (int(window["x"] + point[0]), int(window["y"] + point[1]))
        # Hover first (a list item takes a click only once the pointer is over it for a frame), click,
        # then move off to a corner so no hover help lies over the pictures compared.
        corner = (window["x"] + window["width"] - 3, window["y"] + window["height"] - 3)
        self.move_to(*screen)
        time.sleep(0.25)
        self.xdotool("click", "1")
        time.sleep(0.15)
        self.xdotool("mousemove", *corner)
        time.sleep(0.2)

    def wait_for_file(self, folder, pattern: str, timeout: float = 20.0):
        """The one file matching ``pattern`` in ``folder`` once the app has written it."""
        deadline = time.monotonic() + timeout
        while not list(folder.glob(pattern)) and time.monotonic() < deadline:
            time.sleep(0.2)
        (found,) = folder.glob(pattern)
        return found

    def key(self, name: str) -> None:
        """Press key ``name`` (an X keysym: Next, Prior, Right, b, period, F1) with the pointer over the window."""
        window = self.read()["window"]
        self.move_to(window["x"] + window["width"] // 2, window["y"] + 8)
        self.xdotool("key", name)
        time.sleep(0.2)

    def move_to(self, x: int, y: int) -> None:
        """Move the pointer to (x, y) and wait till it is there. ``mousemove --sync`` to where the
        pointer already is waits for a move that never comes (15 s a key press, half the suite once)."""
        where = subprocess.run(["xdotool", "getmouselocation", "--shell"], env=dict(os.environ, DISPLAY=self.display),
                               check=True, capture_output=True, text=True).stdout
        if f"X={x}\nY={y}\n" not in where:
            self.xdotool("mousemove", "--sync", x, y)

    def xdotool(self, *args) -> None:
        subprocess.run(["xdotool", *map(str, args)], env=dict(os.environ, DISPLAY=self.display), check=True)

    def grab(self, rect) -> np.ndarray:
        window = self.read()["window"]
        x, y, w, h = rect
        left, top = window["x"] + x, window["y"] + y
        return np.asarray(ImageGrab.grab(bbox=(left, top, left + w, top + h), xdisplay=self.display)).astype(int)

    def picture(self, rect, timeout: float = 15.0) -> np.ndarray:
        """What ``rect`` shows once it stops changing (the scene is paused; a loaded machine draws slowly)."""
        last = self.grab(rect)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            time.sleep(0.4)
            now = self.grab(rect)
            if np.array_equal(now, last):
                return now
            last = now
        return last

    def shows(self, rect, condition, timeout: float = 15.0) -> bool:
        """Whether ``rect`` comes to satisfy ``condition(picture)`` within ``timeout`` (frames lag on a busy machine)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if condition(self.grab(rect)):
                return True
            time.sleep(0.3)
        return False

    def close(self) -> str:
        alive = self.process.poll() is None
        self.process.terminate()
        _, stderr = self.process.communicate(timeout=30)
        assert alive, stderr
        return stderr


def changed(before: np.ndarray, after: np.ndarray) -> bool:
    return np.mean(np.abs(before - after).max(axis=2) > 30) > 0.001


def eventually(condition, timeout: float = 20.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.3)
    return False
