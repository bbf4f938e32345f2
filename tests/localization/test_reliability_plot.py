"""The reliability diagram: one bar per non-empty bin and method, its count written on it."""
from __future__ import annotations

from visilab.localization import plot_reliability, summarize
from visilab.localization.figures import new_figure
from visilab.localization.reliability_plot import draw_reliability

PROB = [0.95, 0.92, 1.0, 0.3, 0.05]
CORRECT = [True, False, True, False, True]


def test_bars_are_the_bins_accuracy_and_carry_their_counts():
    ev = summarize(PROB, CORRECT)
    ax = new_figure(4, 3).add_subplot()
    draw_reliability(ax, {"A": ev, "B": summarize([0.55], [True])})
    heights = sorted(round(p.get_height(), 6) for p in ax.patches)
    assert heights == sorted([0.0, 1.0, round(2 / 3, 6), 1.0])  # A's bins 0.0-0.1, 0.3-0.4, 0.9-1.0; B's 0.5-0.6
    assert sorted(t.get_text() for t in ax.texts) == ["1", "1", "1", "3"]
    assert any("ECE" in t.get_text() for t in ax.get_legend().get_texts())


def test_plot_is_written(tmp_path):
    path = tmp_path / "reliability.png"
    plot_reliability({"FAB-MAP": summarize(PROB, CORRECT)}, path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
