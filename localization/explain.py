"""A FAB-MAP match explained word by word.

``log p(Z | L)`` factorises along the Chow-Liu tree into one term per word, for a
place model (learned from one observation) and for the mean-field new place alike.
The difference of two such sums, best place against a reference ``L_ref``, is then a
sum of per-word contributions: which words moved the decision, and by how much. A
new place estimated by sampling does not factorise, so it cannot be the reference.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .pipeline import FabMapLocalizer

__all__ = ["REFERENCES", "WordContribution", "Explanation", "explain_observation", "image_words"]

REFERENCES = ("new-place", "runner-up")


@dataclass(frozen=True)
class WordContribution:
    """One word's share of ``log p(Z | L_best) - log p(Z | L_ref)``.

    parent : the word's Chow-Liu parent, -1 for the root
    """

    word: int
    in_query: bool
    in_place: bool
    parent: int
    contribution: float

    def as_dict(self) -> dict:
        return {"word": self.word, "in_query": self.in_query, "in_place": self.in_place, "parent": self.parent,
                "contribution": self.contribution}


@dataclass(frozen=True)
class Explanation:
    """Why the best place won against the reference.

    best_place : index of the best place in the model's map
    reference : "mean-field new place" or "runner-up place"
    reference_place : the runner-up's index, None for the new place
    log_likelihood_ratio : ``log p(Z | L_best) - log p(Z | L_ref)``, the sum of the contributions
    words : every word of the vocabulary, largest contribution (in size) first
    """

    best_place: int
    best_name: str
    probability: float
    reference: str
    reference_place: int | None
    reference_name: str | None
    log_likelihood_ratio: float
    words: tuple[WordContribution, ...]

    def as_dict(self) -> dict:
        return {"best_place": self.best_place, "best_name": self.best_name, "probability": self.probability,
                "reference": self.reference, "reference_place": self.reference_place,
                "reference_name": self.reference_name, "log_likelihood_ratio": self.log_likelihood_ratio,
                "words": [w.as_dict() for w in self.words]}


def explain_observation(localizer: FabMapLocalizer, z: np.ndarray, reference: str = "auto") -> Explanation:
    """Explain the localisation of one word-presence vector.

    Parameters
    ----------
    localizer : FabMapLocalizer, fitted
    z : ndarray of shape (K,), bool
    reference : {"auto", "new-place", "runner-up"}
        "auto": the new place when the model estimates it by mean field, else the runner-up.
    """
    fabmap = localizer.fabmap_
    if reference == "auto":
        reference = "new-place" if fabmap.new_place == "mean-field" else "runner-up"
    if reference not in REFERENCES:
        raise ValueError(f"reference must be auto, {' or '.join(REFERENCES)}, got {reference!r}")
    if reference == "new-place" and fabmap.new_place != "mean-field":
        raise ValueError("this model estimates the new place by sampling, which does not factorise word by word; "
                         "use the runner-up place as the reference")
    answer = localizer.localize_observation(z)
    t0, t1 = fabmap.query_terms(z)
    places = fabmap.places
    best_terms = np.where(places[answer.best_place], t1, t0)
    reference_place = reference_name = None
    if reference == "new-place":
        reference_terms, label = fabmap.mean_field_terms(z), "mean-field new place"
    else:
        if len(places) < 2:
            raise ValueError("the map has one place: there is no runner-up to compare with")
        order = np.argsort(-answer.posterior[:-1], kind="stable")
        reference_place = int(order[1] if order[0] == answer.best_place else order[0])
        reference_name = localizer.place_names_[reference_place]
        reference_terms, label = np.where(places[reference_place], t1, t0), "runner-up place"
    contributions = best_terms - reference_terms
    z = np.asarray(z, bool)
    parents = localizer.tree_.parents_
    order = np.argsort(-np.abs(contributions), kind="stable")
    words = tuple(WordContribution(int(q), bool(z[q]), bool(places[answer.best_place, q]), int(parents[q]),
                                   float(contributions[q])) for q in order)
    return Explanation(answer.best_place, answer.best_name, answer.probability, label, reference_place, reference_name,
                       math.fsum(contributions.tolist()), words)


def explain_image(localizer: FabMapLocalizer, image, reference: str = "auto"):
    """:func:`explain_observation` of an image's word presences, as ``localize`` computes them.

    Returns the explanation and the image's ``(points, words)`` (:func:`image_words`).
    """
    points, words = image_words(localizer, image)
    z = np.zeros(localizer.vocabulary_.n_words, bool)
    z[words] = True
    return explain_observation(localizer, z, reference), (points, words)


def image_words(localizer: FabMapLocalizer, image) -> tuple[np.ndarray, np.ndarray]:
    """Keypoints of an image and the word of each, as the localizer sees the image.

    image : path or ndarray (H, W[, 3]) uint8

    Returns
    -------
    points : ndarray of shape (M, 2), (x, y) pixels of the image as given
    words : ndarray of shape (M,), int64
    """
    from .dataset import read_image
    from .gist import grey_of

    pixels = read_image(image) if not isinstance(image, np.ndarray) else image
    grey = np.clip(np.rint(grey_of(pixels)), 0, 255).astype(np.uint8)  # as extract_frames does
    points, descriptors = localizer.extractor.detect(grey)
    words = localizer.vocabulary_.quantize(descriptors) if len(descriptors) else np.zeros(0, np.int64)
    return points, words
