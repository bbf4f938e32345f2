"""Pictures out of the study app: the whole window (``--screenshot``), one lab's
picture alone ("save picture"), and short clips ("record")."""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import cv2
import dearpygui.dearpygui as dpg
import numpy as np

from visilab.files import write_image

CLIP_SUFFIXES = (".gif", ".mp4")


def capture_window(path) -> None:
    """Save what the window shows as PNG or JPEG (by the suffix of ``path``)."""
    path = Path(path)
    # A texture set in one frame reaches the screen in the next, and the capture reads
    # the frame drawn before it: draw twice so the capture holds the last frame set.
    dpg.render_dearpygui_frame()
    dpg.render_dearpygui_frame()
    descriptor, png = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".png")
    os.close(descriptor)
    try:
        os.unlink(png)  # Dear PyGui writes it itself, some frames later
        dpg.output_frame_buffer(file=png)
        for _ in range(10):
            dpg.render_dearpygui_frame()
            if Path(png).exists() and Path(png).stat().st_size > 0:
                break
        image = cv2.imread(png, cv2.IMREAD_COLOR)
        if image is None:
            raise OSError(f"{path}: the window could not be captured")
        write_image(path, image[:, :, ::-1])
    finally:
        if Path(png).exists():
            os.unlink(png)


def write_clip(path, frames: list[np.ndarray], fps: float) -> None:
    """Save (H, W, 3) uint8 RGB frames as an animated GIF or an MP4 (by the suffix)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in CLIP_SUFFIXES or not frames:
        raise ValueError(f"{path}: a clip is .gif or .mp4, of at least one frame")
    descriptor, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix)
    os.close(descriptor)
    try:
        if suffix == ".gif":
            from PIL import Image

            images = [Image.fromarray(frame) for frame in frames]
            images[0].save(temporary, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0)
        else:
            height, width = frames[0].shape[:2]
            writer = cv2.VideoWriter(temporary, cv2.VideoWriter_fourcc(*"mp4v"), fps, (width, height))
            if not writer.isOpened():
                raise OSError(f"{path}: this OpenCV cannot write MP4; save a .gif instead")
            for frame in frames:
                writer.write(np.ascontiguousarray(frame[:, :, ::-1]))
            writer.release()
        os.replace(temporary, path)
    finally:
        if Path(temporary).exists():
            os.unlink(temporary)


def picture_path(what: str, suffix: str, folder=".") -> Path:
    """A new file name for a saved picture or clip: ``visilab-WHAT-YYYYmmdd-HHMMSS[-N].SUFFIX`` in ``folder``."""
    import time

    stem = f"visilab-{what}-{time.strftime('%Y%m%d-%H%M%S')}"
    path = Path(folder) / f"{stem}{suffix}"
    n = 1
    while path.exists():
        n += 1
        path = Path(folder) / f"{stem}-{n}{suffix}"
    return path


class Recorder:
    """Frames of a lab while "record" is on, written as a clip when it stops.

    Frames are kept at most ``max_width`` wide and for at most ``max_seconds``: a GIF
    for a slide, not a film.
    """

    def __init__(self, fps: float = 15.0, max_seconds: float = 10.0, max_width: int = 640):
        self.fps, self.max_frames, self.max_width = fps, int(fps * max_seconds), max_width
        self.frames: list[np.ndarray] = []
        self.recording = False
        self._clock = 0.0

    def start(self) -> None:
        self.frames, self.recording, self._clock = [], True, 0.0

    def add(self, frame: np.ndarray, seconds: float) -> None:
        """Offer the frame shown for ``seconds``; kept at the clip's own rate."""
        if not self.recording or len(self.frames) >= self.max_frames:
            return
        self._clock += seconds
        if self.frames and self._clock < 1 / self.fps:
            return
        self._clock = 0.0
        if frame.shape[1] > self.max_width:
            height = round(frame.shape[0] * self.max_width / frame.shape[1])
            frame = cv2.resize(frame, (self.max_width, height), interpolation=cv2.INTER_AREA)
        self.frames.append(np.ascontiguousarray(frame))

    def stop(self, path) -> Path:
        self.recording = False
        if not self.frames:
            raise ValueError("nothing was recorded: record, let the lab run a moment, then stop")
        write_clip(path, self.frames, self.fps)
        return Path(path)
