"""Writing matplotlib figures: the format from the file's extension, the file atomically."""
from __future__ import annotations

import os

from visilab.files import atomic_path

__all__ = ["PLOT_FORMATS", "plot_format", "new_figure", "save_figure"]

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


def save_figure(fig, path) -> None:
    """Write ``fig`` as PNG, PDF or SVG by the path's extension, atomically."""
    fmt = plot_format(path)
    with atomic_path(path, suffix="." + fmt) as tmp:
        fig.savefig(tmp, format=fmt)
