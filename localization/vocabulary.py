"""Visual vocabulary: seeded k-means over descriptors, fast quantisation, word presence."""
from __future__ import annotations

import warnings

import numpy as np

from .threads import one_thread

__all__ = ["Vocabulary", "learn_vocabulary", "presence_matrix"]

PRESENCE_GROUP = 65536  # descriptors quantised together by presence_matrix


class Vocabulary:
    """K cluster centres in descriptor space; a descriptor's word is its nearest centre.

    Parameters
    ----------
    centers : ndarray of shape (K, D)
    """

    def __init__(self, centers: np.ndarray):
        centers = np.asarray(centers, dtype=np.float32)
        if centers.ndim != 2 or centers.shape[0] < 2 or centers.shape[1] < 1:
            raise ValueError(f"vocabulary centres must have shape (K >= 2, D), got {centers.shape}")
        if not np.isfinite(centers).all():
            raise ValueError("vocabulary centres contain non-finite values")
        self.centers_ = np.ascontiguousarray(centers)
        self._sq_norms = np.einsum("ij,ij->i", self.centers_, self.centers_)

    @property
    def n_words(self) -> int:
        return self.centers_.shape[0]

    @property
    def dimension(self) -> int:
        return self.centers_.shape[1]

    def quantize(self, descriptors: np.ndarray, chunk: int = 4096) -> np.ndarray:
        """Word index of each descriptor (nearest centre, Euclidean).

        Parameters
        ----------
        descriptors : ndarray of shape (M, D)

        Returns
        -------
        words : ndarray of shape (M,), int64
        """
        x = np.asarray(descriptors)
        if x.ndim != 2 or x.shape[1] != self.dimension:
            raise ValueError(f"descriptors must have shape (M, {self.dimension}), got {x.shape}")
        words = np.empty(len(x), dtype=np.int64)
        for start in range(0, len(x), chunk):
            block = x[start:start + chunk].astype(np.float32)  # a block at a time: bytes stay bytes
            # ||x - c||^2 = ||x||^2 - 2 x.c + ||c||^2; ||x||^2 does not change the argmin.
            words[start:start + chunk] = np.argmin(self._sq_norms - 2.0 * block @ self.centers_.T, axis=1)
        return words

    def presence(self, descriptors: np.ndarray) -> np.ndarray:
        """Binary word-presence vector of one image.

        Parameters
        ----------
        descriptors : ndarray of shape (M, D)

        Returns
        -------
        z : ndarray of shape (K,), bool
        """
        z = np.zeros(self.n_words, dtype=bool)
        if len(descriptors):
            z[self.quantize(descriptors)] = True
        return z


def learn_vocabulary(descriptors: np.ndarray, n_words: int, seed: int = 0,
                     max_samples: int = 100_000, max_iter: int = 20) -> Vocabulary:
    """k-means vocabulary (scikit-learn's MiniBatchKMeans, k-means++ seeding on a sample).

    Parameters
    ----------
    descriptors : ndarray of shape (M, D), or a list of (M_i, D) arrays
        The training frames' descriptors, stacked or one array a frame (then only the
        subsample is ever stacked: a 10,000-frame map's descriptors are 3 GB as float32).
    n_words : int
        K, the number of words; needs M >= K.
    seed : int
        Seeds both the subsample (when M > max_samples) and k-means.
    max_samples : int
        At most this many descriptors (a seeded random subset) are clustered.

    Returns
    -------
    vocabulary : Vocabulary
    """
    from sklearn.cluster import MiniBatchKMeans, kmeans_plusplus

    parts = [np.asarray(descriptors)] if isinstance(descriptors, np.ndarray) else [np.asarray(d) for d in descriptors]
    if any(part.ndim != 2 for part in parts):
        raise ValueError(f"descriptors must have shape (M, D), got {[part.shape for part in parts if part.ndim != 2][0]}")
    total = sum(len(part) for part in parts)
    n_words = int(n_words)
    if n_words < 2:
        raise ValueError(f"the vocabulary needs at least 2 words, got {n_words}")
    if total < n_words:
        raise ValueError(
            f"only {total} descriptors for a vocabulary of {n_words} words; use fewer words "
            "(--words) or more/larger training images"
        )
    rng = np.random.default_rng(seed)
    rows = np.sort(rng.choice(total, max_samples, replace=False)) if total > max_samples else np.arange(total)
    x = _rows(parts, rows)
    # k-means++ with one candidate a centre (the original rule) on 2 K + 1024 descriptors:
    # scikit-learn's greedy 2 + ln K candidates made the whole fit 1.6-1.9x as long for the
    # same vocabulary (built-in library, seeds 0-2: held-out quantisation error within 0.5%).
    init_size = min(len(x), 2 * n_words + 1024)
    state = int(rng.integers(2**31 - 1))
    with warnings.catch_warnings(), one_thread():  # 126 CPU s on two threads, 17 on one
        warnings.simplefilter("ignore")  # e.g. convergence chatter; the result is checked below
        sample = x[np.random.default_rng(state).choice(len(x), init_size, replace=False)]
        centres, _ = kmeans_plusplus(sample, n_words, random_state=state, n_local_trials=1)
        kmeans = MiniBatchKMeans(n_clusters=n_words, init=centres, n_init=1, max_iter=max_iter, batch_size=4096,
                                 random_state=state, max_no_improvement=5, reassignment_ratio=0.01,
                                 compute_labels=False)
        kmeans.fit(x)
    return Vocabulary(kmeans.cluster_centers_)


def _rows(parts: list[np.ndarray], rows: np.ndarray) -> np.ndarray:
    """Rows ``rows`` (sorted) of the parts stacked, as float32, without stacking the rest."""
    lengths = np.array([len(part) for part in parts])
    starts = np.cumsum(lengths) - lengths
    which = np.searchsorted(np.cumsum(lengths), rows, side="right")  # the part each row is in
    out = np.empty((len(rows), parts[0].shape[1]), np.float32)
    for chunk in np.split(np.arange(len(rows)), np.flatnonzero(np.diff(which)) + 1):  # a part at a time
        if len(chunk):
            part = which[chunk[0]]
            out[chunk] = parts[part][rows[chunk] - starts[part]]
    return out


def presence_matrix(vocabulary: Vocabulary, descriptor_sets) -> np.ndarray:
    """Binary word presence of several images.

    Parameters
    ----------
    descriptor_sets : sequence of ndarray of shape (M_i, D)

    Returns
    -------
    Z : ndarray of shape (len(descriptor_sets), K), bool
    """
    sets = list(descriptor_sets)
    z = np.zeros((len(sets), vocabulary.n_words), dtype=bool)
    start = 0
    while start < len(sets):
        # Images a group at a time: stacking a 10,000-frame map's descriptors would copy all of them.
        stop, count = start, 0
        while stop < len(sets) and (count == 0 or count + len(sets[stop]) <= PRESENCE_GROUP):
            count += len(sets[stop])
            stop += 1
        group = [s for s in sets[start:stop] if len(s)]
        if group:
            words = vocabulary.quantize(np.concatenate(group))
            rows = np.repeat(np.arange(start, stop), [len(s) for s in sets[start:stop]])
            z[rows, words] = True
        start = stop
    return z
