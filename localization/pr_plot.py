"""The precision/recall curve as a picture, with the table's thresholds marked and labelled."""
from __future__ import annotations

import itertools

import numpy as np

from .figures import new_figure, save_figure

__all__ = ["pr_figure", "plot_pr"]

AXIS_MAX = 1.02

# Label geometry in data units of the 6 x 4.5 inch figure: a 7 pt character is about
# 0.012 of recall wide, a row of labels 0.05 of precision high.
CHAR_WIDTH = 0.012
ROW_HEIGHT = 0.05
FIRST_OFFSET = 0.07


def plot_pr(curves: dict, path, title: str = "Precision / recall") -> None:
    """Write the PR curve(s) atomically, as PNG, PDF or SVG by the path's extension.

    Parameters
    ----------
    curves : dict of str to Evaluation
        Label -> evaluation; each is drawn as its full curve plus the table's thresholds.
    """
    save_figure(pr_figure(curves, title), path)


def pr_figure(curves: dict, title: str = "Precision / recall"):
    """The matplotlib Figure of :func:`plot_pr` (no window, no pyplot state)."""
    fig = new_figure(6, 4.5)
    ax = fig.add_subplot()
    taken: list[tuple[float, float, float]] = []  # (x, y, width) of every label placed so far
    curve_points = np.concatenate([_step_points(*ev.curve[1:]) for ev in curves.values()])
    for k, (label, ev) in enumerate(curves.items()):
        _, recall, precision = ev.curve
        auc = "-" if ev.auc is None else f"{ev.auc:.3f}"
        # "pre": precision P_k holds on (R_{k-1}, R_k], the steps the AUC sums.
        line, = ax.step(recall, precision, where="pre", label=f"{label} (AUC {auc})")
        color = line.get_color()
        points = operating_points(ev.table)
        ax.plot([p[0] for p in points], [p[1] for p in points], "o", color=color, ms=4)
        for (x, y, thetas), (lx, ly) in zip(points, place_labels(points, taken, curve_points, below=k % 2 == 0)):
            ax.annotate(_label_text(thetas), (x, y), xytext=(lx, ly), ha="center", va="center", fontsize=7, color=color,
                        arrowprops=dict(arrowstyle="-", lw=0.5, color=color, alpha=0.6, shrinkA=1, shrinkB=2))
    ax.set_xlabel("recall")
    ax.set_ylabel("precision")
    ax.set_xlim(0, AXIS_MAX)
    ax.set_ylim(0, AXIS_MAX)
    ax.grid(True, alpha=0.3)
    ax.set_title(title)
    # Under the axes, so that it covers neither curve nor labels.
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=len(curves), frameon=False)
    fig.tight_layout()
    return fig


def operating_points(table: list[dict]) -> list[tuple[float, float, list[float]]]:
    """(recall, precision, thresholds) of each distinct operating point of the table, by
    recall: thresholds that give the same point share it ("0.6-0.9")."""
    points: dict[tuple[float, float], list[float]] = {}
    for row in table:
        if row["recall"] is not None and row["precision"] is not None:
            points.setdefault((row["recall"], row["precision"]), []).append(row["threshold"])
    return sorted((r, p, sorted(t)) for (r, p), t in points.items())


def _label_text(thetas: list[float]) -> str:
    return f"{thetas[0]:g}" if len(thetas) == 1 else f"{thetas[0]:g}-{thetas[-1]:g}"


def _label_width(thetas: list[float]) -> float:
    return CHAR_WIDTH * (len(_label_text(thetas)) + 1)


# (rows away, label widths sideways) to try, nearest first: a step sideways costs a row and a half.
# Up to 5 widths sideways, so that near the top of the axes (two rows above a curve at
# precision 0.85) nine bunched labels still fit on their curve's own side.
_OFFSETS = sorted(((row, shift) for row in range(20) for shift in range(-5, 6)),
                  key=lambda o: o[0] + 1.5 * abs(o[1]))


def _candidates(x, y, width, side):
    """Label centres by distance from the point, on one side of it, inside the axes."""
    for row, shift in _OFFSETS:
        lx, ly = x + shift * width, y + side * (FIRST_OFFSET + ROW_HEIGHT * row)
        if _inside_axes((lx, ly), width):
            yield lx, ly


def _inside_axes(spot, width) -> bool:
    x, y = spot
    return width / 2 <= x <= AXIS_MAX - width / 2 and ROW_HEIGHT / 2 <= y <= AXIS_MAX - ROW_HEIGHT / 2


def _step_points(recall, precision, step: float = 0.004) -> np.ndarray:
    """Points every ``step`` along the drawn step curve (and its start), shape (P, 2)."""
    corners = np.column_stack([np.repeat(np.r_[recall[:1], recall], 2)[1:-1], np.repeat(precision, 2)])
    pieces = [corners[:1]]
    for a, b in zip(corners[:-1], corners[1:]):
        n = max(2, int(np.hypot(*(b - a)) / step) + 1)
        pieces.append(np.linspace(a, b, n))
    return np.concatenate(pieces)


def _free(spot, width, taken, curve_points) -> bool:
    """No curve passes through the label's box and no earlier label overlaps it."""
    x, y = spot
    inside = (np.abs(curve_points[:, 0] - x) < width / 2) & (np.abs(curve_points[:, 1] - y) < ROW_HEIGHT / 2)
    return not inside.any() and all(abs(x - tx) >= (width + tw) / 2 or abs(y - ty) >= ROW_HEIGHT
                                    for tx, ty, tw in taken)


def place_labels(points, taken: list, curve_points: np.ndarray, below: bool) -> list[tuple[float, float]]:
    """Where each point's label goes: the spot nearest the point, below (or above) it,
    whose box overlaps no label placed before and no curve, inside the axes; operating
    points bunched together get their labels stacked beside each other, each with a
    leader line to its point, and labels are then swapped until no two of these lines cross.

    ``taken`` holds (x, y, width) of earlier labels (other curves too) and is extended;
    ``curve_points`` are points along every curve drawn, which no label may cover.
    """
    first = len(taken)
    for x, y, thetas in points:
        width = _label_width(thetas)
        spot = None
        for side in ((-1, 1) if below else (1, -1)):
            spot = next((c for c in _candidates(x, y, width, side) if _free(c, width, taken, curve_points)), None)
            if spot:
                break
        spot = spot or (x, y)  # both sides full: more points than the plot can label
        taken.append((*spot, width))
    _uncross([p[:2] for p in points], taken, first, curve_points)
    return [(lx, ly) for lx, ly, _ in taken[first:]]


def _uncross(anchors, taken, first: int, curve_points) -> None:
    """Swap the labels of two points whose leader lines cross, where both still fit.

    Greedy placement can put a later point's label on the far side of an earlier one's.
    Each swap shortens the two lines together (the diagonals of a quadrilateral are longer
    than either pair of its opposite sides), so the loop ends.
    """
    swapped = True
    while swapped:
        swapped = False
        for i, j in itertools.combinations(range(len(anchors)), 2):
            (xi, yi, wi), (xj, yj, wj) = taken[first + i], taken[first + j]
            if not _segments_cross(anchors[i], (xi, yi), anchors[j], (xj, yj)):
                continue
            others = [t for k, t in enumerate(taken) if k not in (first + i, first + j)]
            fits = _inside_axes((xj, yj), wi) and _inside_axes((xi, yi), wj)
            if fits and _free((xj, yj), wi, others, curve_points) and \
                    _free((xi, yi), wj, others + [(xj, yj, wi)], curve_points):
                taken[first + i], taken[first + j] = (xj, yj, wi), (xi, yi, wj)
                swapped = True


def _segments_cross(a, b, c, d) -> bool:
    """Whether segments ab and cd cross at a point inside both (touching does not count)."""
    def turn(p, q, r):
        return np.sign((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))
    return turn(a, b, c) * turn(a, b, d) < 0 and turn(c, d, a) * turn(c, d, b) < 0
