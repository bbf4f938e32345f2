"""The reliability diagram: in each bin of the best place's probability, the fraction of
answers that were right against the mean probability, with the bin's count on its bar."""
from __future__ import annotations

from .figures import new_figure, save_figure

__all__ = ["draw_reliability", "reliability_figure", "plot_reliability", "plot_reliability_panels",
           "reliability_panels_figure"]


def plot_reliability(evaluations: dict, path, title: str = "Reliability") -> None:
    """Write the reliability diagram of one or more methods atomically (PNG, PDF or SVG).

    Parameters
    ----------
    evaluations : dict of str to Evaluation
        Label -> evaluation; its ``calibration`` bins are drawn.
    """
    save_figure(reliability_figure(evaluations, title), path)


def reliability_figure(evaluations: dict, title: str = "Reliability"):
    """The matplotlib Figure of :func:`plot_reliability` (no window, no pyplot state)."""
    fig = new_figure(6, 4.5)
    draw_reliability(fig.add_subplot(), evaluations, title)
    fig.tight_layout()
    return fig


def plot_reliability_panels(panels: dict, path, title: str = "Reliability") -> None:
    """Several diagrams side by side (the paper's, the calibrated and ``here``), written atomically.

    Parameters
    ----------
    panels : dict of str to dict of str to Evaluation
        Panel title -> (label -> evaluation), one panel each, left to right.
    """
    save_figure(reliability_panels_figure(panels, title), path)


def reliability_panels_figure(panels: dict, title: str = "Reliability"):
    """The matplotlib Figure of :func:`plot_reliability_panels`."""
    fig = new_figure(4.6 * len(panels), 4.8)
    for k, (name, evaluations) in enumerate(panels.items()):
        draw_reliability(fig.add_subplot(1, len(panels), k + 1), evaluations, name)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def draw_reliability(ax, evaluations: dict, title: str = "Reliability") -> None:
    """Draw the diagram into a matplotlib Axes (a GUI panel or a figure of one's own).

    One bar per non-empty bin and method, as high as the bin's accuracy, side by side
    within the bin, its count written above it; a dot at (mean probability, accuracy);
    the diagonal is a calibrated localiser.
    """
    ax.plot([0, 1], [0, 1], "--", color="grey", lw=1, label="calibrated")
    n = max(1, len(evaluations))
    for k, (label, ev) in enumerate(evaluations.items()):
        bins = [b for b in ev.calibration["bins"] if b["count"]]
        width = (bins[0]["hi"] - bins[0]["lo"]) / n if bins else 0.1 / n
        lefts = [b["lo"] + k * width for b in bins]
        bars = ax.bar(lefts, [b["accuracy"] for b in bins], width=width * 0.9, align="edge", alpha=0.45,
                      label=f"{label} (ECE {ev.ece:.3f})")
        color = bars.patches[0].get_facecolor()[:3] if bins else None
        ax.plot([b["confidence"] for b in bins], [b["accuracy"] for b in bins], "o", color=color, ms=4)
        for left, b in zip(lefts, bins):
            ax.annotate(str(b["count"]), (left + width * 0.45, b["accuracy"]), xytext=(0, 2),
                        textcoords="offset points", ha="center", va="bottom", fontsize=6, color=color)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1.08)
    ax.set_xlabel("best place's probability (bins of 0.1; dot: mean)")
    ax.set_ylabel("fraction of answers right")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    # Under the axes, so that it covers no bar.
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=len(evaluations) + 1, fontsize=8, frameon=False)
