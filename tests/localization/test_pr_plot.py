"""The PR plot: every threshold labelled, no label over another label or over a curve."""
from __future__ import annotations

import itertools

import numpy as np
import pytest
from matplotlib.cbook import STEP_LOOKUP_MAP
from matplotlib.text import Text

from visilab.localization import plot_pr, summarize
from visilab.localization.pr_plot import pr_figure


def _bunched(seed: int):
    """Like Gardens Point: most answers near 0 or 1, so the nine thresholds' operating
    points fall within a few hundredths of each other."""
    rng = np.random.default_rng(seed)
    probability = np.where(rng.random(200) < 0.8, rng.random(200) * 1e-3, 1 - rng.random(200) * 0.2)
    probability[:12] = np.linspace(0.12, 0.92, 12)
    correct = rng.random(200) < 0.75
    return summarize(probability, correct)


def _label_boxes(fig):
    renderer = fig.canvas.get_renderer()
    ax = fig.axes[0]
    # Text's own extent: an Annotation's would include its leader line.
    return ax, [(t.get_text(), Text.get_window_extent(t, renderer)) for t in ax.texts]


def test_labels_cover_every_threshold_and_never_overlap():
    curves = {"FAB-MAP": _bunched(0), "FAB-MAP*": _bunched(1)}
    fig = pr_figure(curves)
    fig.canvas.draw()
    ax, boxes = _label_boxes(fig)
    for ev in curves.values():
        thresholds = {round(r["threshold"], 3) for r in ev.table if r["precision"] is not None}
        labelled = set()
        for text in (t for t, _ in boxes):
            low, _, high = text.partition("-")
            labelled.update(t for t in thresholds if float(low) <= t <= float(high or low))
        assert thresholds <= labelled
    for (a, box_a), (b, box_b) in itertools.combinations(boxes, 2):
        assert not box_a.overlaps(box_b), (a, b)
    axes_box = ax.get_window_extent(fig.canvas.get_renderer())
    for text, box in boxes:
        assert axes_box.contains(box.x0, box.y0) and axes_box.contains(box.x1, box.y1), text
    for line in ax.lines:
        xy = _drawn_points(line)
        for text, box in boxes:
            inside = (xy[:, 0] > box.x0) & (xy[:, 0] < box.x1) & (xy[:, 1] > box.y0) & (xy[:, 1] < box.y1)
            assert not inside.any(), f"a curve runs under label {text}"


def _drawn_points(line) -> np.ndarray:
    """Display points every few pixels along the line as drawn (steps included)."""
    x, y = line.get_xdata(), line.get_ydata()
    if line.get_drawstyle() != "default":
        x, y = STEP_LOOKUP_MAP[line.get_drawstyle()](x, y)
    xy = line.get_transform().transform(np.column_stack([x, y]))
    return np.concatenate([np.linspace(a, b, 20) for a, b in zip(xy[:-1], xy[1:])] or [xy])


@pytest.mark.parametrize("name, magic", [("pr.png", b"\x89PNG"), ("pr.pdf", b"%PDF"), ("pr.svg", b"<?xml")])
def test_the_extension_chooses_the_format(tmp_path, name, magic):
    plot_pr({"FAB-MAP": _bunched(0)}, tmp_path / name)
    assert (tmp_path / name).read_bytes()[:len(magic)] == magic


def test_an_unknown_extension_is_refused_naming_the_file(tmp_path):
    with pytest.raises(ValueError, match=r"pr\.txt.*\.png, \.pdf or \.svg"):
        plot_pr({"FAB-MAP": _bunched(0)}, tmp_path / "pr.txt")
    assert not list(tmp_path.iterdir())


def test_leader_lines_of_one_curve_never_cross():
    fig = pr_figure({"FAB-MAP": _bunched(0), "FAB-MAP*": _bunched(1)})
    by_curve = {}
    for t in fig.axes[0].texts:
        by_curve.setdefault(t.get_color(), []).append((t.get_text(), t.xy, t.xyann))
    assert len(by_curve) == 2
    for lines in by_curve.values():
        for (a, p, q), (b, r, s) in itertools.combinations(lines, 2):
            assert not _cross(p, q, r, s), (a, b)


def _cross(a, b, c, d) -> bool:
    """Segments ab and cd intersect in their interiors (written apart from pr_plot's own test)."""
    m = np.array([[b[0] - a[0], c[0] - d[0]], [b[1] - a[1], c[1] - d[1]]])
    if abs(np.linalg.det(m)) < 1e-12:
        return False
    s, t = np.linalg.solve(m, [c[0] - a[0], c[1] - a[1]])
    return 1e-9 < s < 1 - 1e-9 and 1e-9 < t < 1 - 1e-9
