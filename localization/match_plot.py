"""Each query's answer against the truth, as a picture.

Across: the query frames in order; up: the map frame of the chosen place. Every query's
correct places are shaded, so a good run is a line of filled dots along the shaded band.
A dot beside the band is a wrong answer; a hollow mark was rejected (best probability
below theta_FABMAP: "not in the map"), right or wrong.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from visilab import colours
from visilab.colours import hex_colour

from .evaluation import correct_places
from .figures import new_figure, save_figure

__all__ = ["MatchPanel", "match_panel", "match_figure", "plot_matches"]

RIGHT, WRONG, TRUTH = hex_colour(colours.RIGHT), hex_colour(colours.WRONG), "0.80"  # truth: grey under the answers
STYLES = {
    "accepted, right": dict(marker="o", s=12, c=RIGHT),
    "accepted, wrong": dict(marker="X", s=22, c=WRONG),
    "rejected, was right": dict(marker="o", s=12, facecolors="none", edgecolors=RIGHT),
    "rejected, was wrong": dict(marker="x", s=12, c=WRONG, alpha=0.55),
}


@dataclass
class MatchPanel:
    """What one method answered, in frame indices (the data of one panel)."""

    label: str
    query_frames: np.ndarray  # (Q,) each answered query's index in the query traversal
    chosen_frames: np.ndarray  # (Q,) map frame index of its best place
    probability: np.ndarray  # (Q,) of the best place
    correct: np.ndarray  # (Q,) bool: the best place is correct
    truth: np.ndarray  # (T, 2) (query frame, map frame) of every correct place
    theta: float  # answers with probability >= theta are accepted (dataclasses.replace to move it)
    n_queries: int
    n_map_frames: int

    @property
    def accepted(self) -> np.ndarray:
        return self.probability >= self.theta

    @property
    def in_map(self) -> np.ndarray:
        """(Q,) bool: the query has a correct place in the map at all."""
        return np.isin(self.query_frames, self.truth[:, 0])

    def groups(self) -> dict[str, np.ndarray]:
        """Label -> mask of the answers drawn in that style: accepted or rejected, right or wrong."""
        accepted, correct = self.accepted, self.correct
        return {"accepted, right": accepted & correct, "accepted, wrong": accepted & ~correct,
                "rejected, was right": ~accepted & correct, "rejected, was wrong": ~accepted & ~correct}

    def counts(self) -> tuple[int, int, int]:
        """(accepted and right, accepted and wrong, rejected) answers."""
        accepted = self.accepted
        return int(np.sum(accepted & self.correct)), int(np.sum(accepted & ~self.correct)), int(np.sum(~accepted))

    def summary(self) -> str:
        """"29 right, 5 wrong, 166 rejected": the answers accepted right and wrong, and the rest."""
        return "{} right, {} wrong, {} rejected".format(*self.counts())


def match_panel(label: str, localizer, queries, results, tolerance=None, theta: float | None = None) -> MatchPanel:
    """The panel of ``results`` (Localizations of images of ``queries``) of a fitted localizer.

    ``theta`` defaults to the localizer's theta_FABMAP (``accept_threshold``).
    """
    row_of = {n: i for i, n in enumerate(queries.names)}
    query_frames = np.array([row_of[r.query] for r in results], dtype=np.int64)
    place_frames = np.asarray(localizer.place_frames_)
    places = correct_places(localizer, queries, results, tolerance)
    truth = np.array([(q, f) for q, p in zip(query_frames, places) for f in place_frames[p]],
                     dtype=np.int64).reshape(-1, 2)
    best = np.array([r.best_place for r in results], dtype=np.int64)
    return MatchPanel(
        label=label, query_frames=query_frames, chosen_frames=place_frames[best],
        probability=np.array([r.probability for r in results], dtype=np.float64),
        correct=np.array([r.best_place in p for r, p in zip(results, places)], dtype=bool),
        truth=truth, theta=localizer.accept_threshold if theta is None else float(theta),
        n_queries=len(queries.names), n_map_frames=localizer.n_training_frames_,
    )


def match_figure(panels: list[MatchPanel], title: str = "Answers against the truth"):
    """One panel per method, side by side, sharing the map-frame axis."""
    fig = new_figure(5.2 * len(panels) + 0.8, 5.2)
    axes = fig.subplots(1, len(panels), sharey=True, squeeze=False)[0]
    for ax, panel in zip(axes, panels):
        _draw(ax, panel)
    axes[0].set_ylabel("map frame of the chosen place")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.suptitle(title)
    # Under the panels: one row of five entries, or two rows under a single narrow panel.
    wide = len(panels) > 1
    fig.legend(handles, labels, loc="lower center", ncol=5 if wide else 3, frameon=False, fontsize=8,
               markerscale=1.5)
    fig.tight_layout(rect=(0, 0.07 if wide else 0.1, 1, 1))
    return fig


def _draw(ax, panel: MatchPanel) -> None:
    x, y = panel.query_frames, panel.chosen_frames
    ax.scatter(panel.truth[:, 0], panel.truth[:, 1], marker="s", s=8, c=TRUTH, linewidths=0,
               label="correct places", zorder=1)
    for label, mask in panel.groups().items():
        ax.scatter(x[mask], y[mask], linewidths=0.8, label=label, zorder=2, **STYLES[label])
    ax.set_title(f"{panel.label}: {panel.summary()} (p < {panel.theta:g})", fontsize=9)
    ax.set_xlabel("query frame")
    ax.set_xlim(-0.5, panel.n_queries - 0.5)
    ax.set_ylim(-0.5, panel.n_map_frames - 0.5)
    ax.grid(True, alpha=0.3)


def plot_matches(panels: list[MatchPanel], path, title: str = "Answers against the truth") -> None:
    """Write :func:`match_figure` atomically, as PNG, PDF or SVG by the path's extension."""
    save_figure(match_figure(panels, title), path)
