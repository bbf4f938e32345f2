"""The picture of an explained match: query and chosen place side by side, their
keypoints coloured by word, shared words joined, and the words that moved the decision."""
from __future__ import annotations

import numpy as np

from .explain import Explanation
from .figures import new_figure, save_figure

__all__ = ["explanation_figure", "plot_explanation", "word_colours"]

GOLDEN = 0.618033988749895
TOP_WORDS = 12


def word_colours(words: np.ndarray) -> np.ndarray:
    """One well-spread hue per word index (the golden-ratio sequence), RGBA rows."""
    from matplotlib.colors import hsv_to_rgb

    hues = (np.asarray(words, np.float64) * GOLDEN) % 1.0
    rgb = hsv_to_rgb(np.column_stack([hues, np.full(len(hues), 0.85), np.full(len(hues), 0.95)]))
    return np.column_stack([rgb, np.ones(len(hues))])


def _rgb(image: np.ndarray) -> np.ndarray:
    image = np.asarray(image)
    return np.repeat(image[..., None], 3, axis=2) if image.ndim == 2 else image[..., ::-1]  # BGR as read


def explanation_figure(explanation: Explanation, query_image: np.ndarray, place_image: np.ndarray,
                       query_keypoints: tuple[np.ndarray, np.ndarray], place_keypoints: tuple[np.ndarray, np.ndarray],
                       query_name: str = "query", top: int = TOP_WORDS):
    """The figure; images are uint8 BGR (as ``read_image`` gives) or grey, keypoints
    ``(points (M, 2), words (M,))`` as :func:`visilab.localization.explain.image_words` gives."""
    import cv2

    left, right = _rgb(query_image), _rgb(place_image)
    height = min(left.shape[0], right.shape[0])
    scales = [height / left.shape[0], height / right.shape[0]]
    left, right = (cv2.resize(im, (max(1, round(im.shape[1] * s)), height), interpolation=cv2.INTER_AREA)
                   for im, s in zip((left, right), scales))
    gap = 12
    canvas = np.full((height, left.shape[1] + gap + right.shape[1], 3), 255, np.uint8)
    canvas[:, :left.shape[1]], canvas[:, left.shape[1] + gap:] = left, right
    (qp, qw), (pp, pw) = query_keypoints, place_keypoints
    qp, pp = qp * scales[0], pp * scales[1] + [left.shape[1] + gap, 0]

    fig = new_figure(12, 8.5)
    ax = fig.add_axes([0.02, 0.43, 0.96, 0.52])
    ax.imshow(canvas)
    ax.set_axis_off()
    top_words = {w.word for w in explanation.words[:top]}
    shared = np.intersect1d(qw, pw)
    for word in shared:  # one line a shared word, first keypoint to first keypoint
        a, b = qp[np.flatnonzero(qw == word)[0]], pp[np.flatnonzero(pw == word)[0]]
        emphasis = word in top_words
        ax.plot([a[0], b[0]], [a[1], b[1]], color=word_colours([word])[0], lw=1.6 if emphasis else 0.5,
                alpha=0.95 if emphasis else 0.45)
    for points, words in ((qp, qw), (pp, pw)):
        big = np.isin(words, list(top_words))
        ax.scatter(points[~big, 0], points[~big, 1], s=9, c=word_colours(words[~big]), linewidths=0)
        ax.scatter(points[big, 0], points[big, 1], s=60, c=word_colours(words[big]), edgecolors="black", linewidths=0.8)
    ax.set_title(f"{query_name}  ->  {explanation.best_name} (p = {explanation.probability:.3f});  "
                 f"{len(shared)} shared words joined, the top {top} ringed", fontsize=10)

    bars = fig.add_axes([0.34, 0.07, 0.62, 0.3])
    shown = explanation.words[:top][::-1]
    values = [w.contribution for w in shown]
    bars.barh(range(len(shown)), values, color=[word_colours([w.word])[0] for w in shown], edgecolor="black", lw=0.5)
    mark = {True: "yes", False: "no"}
    bars.set_yticks(range(len(shown)), [f"word {w.word} (parent {w.parent}): query {mark[w.in_query]}, "
                                        f"place {mark[w.in_place]}" for w in shown], fontsize=8)
    bars.axvline(0, color="black", lw=0.8)
    against = explanation.reference + (f" {explanation.reference_name}" if explanation.reference_name else "")
    bars.set_xlabel(f"contribution to log p(Z | best) - log p(Z | {against}) = "
                    f"{explanation.log_likelihood_ratio:.2f} (nats; all {len(explanation.words)} words add up to it)")
    return fig


def plot_explanation(path, *args, **kwargs) -> None:
    """:func:`explanation_figure`, written to ``path`` (.png, .pdf or .svg) atomically."""
    save_figure(explanation_figure(*args, **kwargs), path)
