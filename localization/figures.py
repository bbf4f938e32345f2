"""Writing matplotlib figures: the format from the file's extension, the file atomically
(or the pixels, for a window)."""
from __future__ import annotations

import os

import numpy as np

from visilab.files import atomic_path

__all__ = ["PLOT_FORMATS", "plot_format", "new_figure", "figure_rgb", "save_figure"]

PLOT_FORMATS = ("png", "pdf", "svg")


def plot_format(path) -> str:
    """The file format the path's extension asks for; a clear error for one not offered."""
    extension = os.path.splitext(os.fspath(path))[1].lower().lstrip(".")
    if extension not in PLOT_FORMATS:
        given = f".{extension}" if extension else "no extension"
        raise ValueError(f"{path}: a plot is written as .png, .pdf or .svg, not {given}")
    return extension


def new_figure(width: float, height: float):
    """A Figure with its own Agg canvas: no window, no pyplot state (safe off the main thread)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=100)
    FigureCanvasAgg(fig)
    return fig


def figure_rgb(fig) -> np.ndarray:
    """The figure drawn as pixels, (H, W, 3) uint8 (for a GUI texture)."""
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba())[:, :, :3].copy()


def save_figure(fig, path) -> None:
    """Write ``fig`` as PNG, PDF or SVG by the path's extension, atomically."""
    fmt = plot_format(path)
    with atomic_path(path, suffix="." + fmt) as tmp:
        fig.savefig(tmp, format=fmt)
