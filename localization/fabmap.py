"""FAB-MAP observation likelihoods and the posterior over places (on word presences).

Model (Cummins & Newman 2008). A place L_i has a hidden appearance ``e`` (which words
are really there); an observation ``z`` is what the detector reports:

- detector model ``p(z_q = 1 | e_q = 1)`` (``p_z_given_e``, recall) and
  ``p(z_q = 1 | e_q = 0)`` (``p_z_given_not_e``, false positives);
- location model from one observation ``o`` of the place:
  ``p(e_q = 1 | L_i) = p(o_q | e_q = 1) p_q / sum_e p(o_q | e) p(e)`` with the prior
  ``p(e_q = 1) = p_q`` the word's marginal in the Chow-Liu tree;
- observation likelihood along the Chow-Liu tree,
  ``p(Z | L_i) = prod_q sum_e p(z_q | e_q = e, z_parent(q)) p(e_q = e | L_i)`` with
  ``p(z_q | e_q, z_p)`` proportional to ``p(z_q | e_q) p(z_q | z_p) / p(z_q)`` (normalised
  over ``z_q``; for the root it is the detector model itself);
- new place: ``p(Z | L_new)`` by the mean-field place (``p(e_q = 1) = p_q``) or by the
  average likelihood of place models built from sampled training observations;
- posterior ``p(L_i | Z) = p(Z | L_i) p(L_i) / (sum_j p(Z | L_j) p(L_j) + p(Z | L_new) p(L_new))``
  with the new place's prior ``new_place_prior`` and the rest shared uniformly.

Everything is computed in log space. Because a place model comes from one binary
observation, the per-word term of place i takes one of two values (word seen at the
place or not), so for one query

``log p(Z | L_i) = sum_q T0_q + sum_q o_iq (T1_q - T0_q)``.

The *full* evaluation computes this for every place and every word as one dense
matrix-vector product. The *fast* path (FAB-MAP 2.0 style) keeps an inverted index
word -> places: ``o_iq (T1_q - T0_q)`` for a word q with ``z_q = z_parent(q) = 0`` does not
depend on the query, so its sum per place is precomputed once, and only the words that
the query shows (or whose parent it shows) are visited through the index. FAB-MAP 2.0
needs ``p(z | not e) = 0`` for that; with this location model the identity is exact for
any detector model, and the tests check both paths agree.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse
from scipy.special import logsumexp

from .calibration import Calibration, log_posterior
from .choices import NewPlace
from .chow_liu import ChowLiuTree

__all__ = ["DetectorModel", "FabMap", "NEW_PLACE_METHODS"]

NEW_PLACE_METHODS = tuple(NewPlace)


@dataclass(frozen=True)
class DetectorModel:
    """``p(z = 1 | e = 1)`` and ``p(z = 1 | e = 0)`` (openFABMAP's defaults: 0.39 and 0)."""

    p_z_given_e: float = 0.39
    p_z_given_not_e: float = 0.0

    def __post_init__(self):
        if not 0 < self.p_z_given_e < 1:
            raise ValueError(f"p(z|e) must be in (0, 1), got {self.p_z_given_e}")
        if not 0 <= self.p_z_given_not_e < self.p_z_given_e:
            raise ValueError(f"p(z|not e) must be in [0, p(z|e)), got {self.p_z_given_not_e}")


class FabMap:
    """FAB-MAP over a fixed map of places, each learned from one observation.

    Parameters
    ----------
    tree : ChowLiuTree
        Over K words.
    places : ndarray of shape (N, K), bool
        One observation per place.
    detector : DetectorModel
    new_place : {"mean-field", "sampling"}
    samples : ndarray of shape (S, K), bool, optional
        Training observations for ``new_place="sampling"``.
    new_place_prior : float
        ``p(L_new)`` in (0, 1); the N places share ``1 - new_place_prior``.
    calibration : Calibration
        Temperature and new-place offset applied by :meth:`posterior` (default: none).
    """

    def __init__(self, tree: ChowLiuTree, places: np.ndarray, detector: DetectorModel = DetectorModel(),
                 new_place: str = "mean-field", samples: np.ndarray | None = None,
                 new_place_prior: float = 0.1, calibration: Calibration = Calibration()):
        places = np.asarray(places)
        if places.ndim != 2 or places.shape[1] != tree.n_words or places.shape[0] < 1:
            raise ValueError(f"places must have shape (N >= 1, {tree.n_words}), got {places.shape}")
        if new_place not in NEW_PLACE_METHODS:
            raise ValueError(f"new_place must be one of {NEW_PLACE_METHODS}, got {new_place!r}")
        if new_place == "sampling":
            if samples is None or np.asarray(samples).ndim != 2 or len(samples) == 0:
                raise ValueError("new_place='sampling' needs samples of shape (S >= 1, K)")
            samples = np.asarray(samples, dtype=bool)
            if samples.shape[1] != tree.n_words:
                raise ValueError(f"samples must have {tree.n_words} columns, got {samples.shape}")
        if not 0 < new_place_prior < 1:
            raise ValueError(f"new_place_prior must be in (0, 1), got {new_place_prior}")
        self.tree = tree
        self.places = places.astype(bool)
        self.detector = detector
        self.new_place = new_place
        self.samples = samples
        self.new_place_prior = float(new_place_prior)
        self.calibration = calibration
        self._precompute()

    # -- precomputation -------------------------------------------------------
    def _precompute(self):
        t = self.tree
        k = t.n_words
        d1, d0 = self.detector.p_z_given_e, self.detector.p_z_given_not_e
        m = t.marginals_
        # p(z_q = 1 | e_q = e, z_p = b): table (K, 2 [e], 2 [b]).
        c = t.conditionals_  # (K, 2): p(z_q = 1 | z_p = b)
        det = np.array([d0, d1])  # p(z = 1 | e)
        r1 = det[None, :, None] * c[:, None, :] / m[:, None, None]
        r0 = (1 - det[None, :, None]) * (1 - c[:, None, :]) / (1 - m[:, None, None])
        p1 = r1 / (r0 + r1)
        root = t.root_
        p1[root] = det[:, None]  # the root has no parent: the detector model alone
        self._p1 = p1
        # Location model from one observation: p(e = 1 | o) for o = 0 and o = 1. (K, 2)
        pe = np.empty((k, 2))
        for o in (0, 1):
            lik1 = d1 if o else 1 - d1
            lik0 = d0 if o else 1 - d0
            pe[:, o] = lik1 * m / (lik1 * m + lik0 * (1 - m))
        self._pe = pe
        self._safe_parents = np.maximum(t.parents_, 0)
        self._has_parent = t.parents_ >= 0
        n = self.places.shape[0]
        self._log_place_prior = np.log((1 - self.new_place_prior) / n)
        self._log_new_prior = np.log(self.new_place_prior)
        # Every per-word log term depends only on the word's state s = 2 z_q + z_parent:
        # tabulate them once, (K, 4) each, so a query is a gather (and, on the fast path,
        # a correction of the all-zero state's sums for the touched words only).
        self._t0_tab = np.empty((k, 4))
        self._t1_tab = np.empty((k, 4))
        self._mf_tab = np.empty((k, 4))
        for zq in (0, 1):
            for zp in (0, 1):
                state = 2 * zq + zp
                zq_v = np.full(k, zq, dtype=np.int64)
                zp_v = np.full(k, zp, dtype=np.int64)
                self._t0_tab[:, state], self._t1_tab[:, state] = self._terms_for_state(zq_v, zp_v)
                self._mf_tab[:, state] = self._terms_for_state(zq_v, zp_v, self.tree.marginals_)
        self._t0_sum00 = self._t0_tab[:, 0].sum()
        self._mf_sum00 = self._mf_tab[:, 0].sum()
        self._d00 = self._t1_tab[:, 0] - self._t0_tab[:, 0]
        self._dense = None
        self._index = None
        self._place_const = None

    def _terms_for_state(self, zq: np.ndarray, zp: np.ndarray, p_e: np.ndarray | None = None):
        """Per-word log terms for a place that did not (T0) / did (T1) see the word. (K,), (K,)

        With ``p_e`` (K,), the one term of a place model with ``p(e_q = 1) = p_e``.
        """
        q = np.arange(self.tree.n_words)
        a = self._p1[q, 1, zp]  # p(z_q = 1 | e = 1, z_p)
        b = self._p1[q, 0, zp]  # p(z_q = 1 | e = 0, z_p)
        a = np.where(zq == 1, a, 1 - a)  # p(z_q = observed | e = 1, z_p)
        b = np.where(zq == 1, b, 1 - b)
        if p_e is not None:
            return np.log(b + (a - b) * p_e)
        t0 = np.log(b + (a - b) * self._pe[:, 0])
        t1 = np.log(b + (a - b) * self._pe[:, 1])
        return t0, t1

    def _states(self, z: np.ndarray) -> np.ndarray:
        zi = z.astype(np.int64)
        return 2 * zi + np.where(self._has_parent, zi[self._safe_parents], 0)

    def _build_index(self):
        """Inverted index word -> places that saw it (CSR arrays), and the per-place constant."""
        word_major = scipy.sparse.csr_matrix(self.places.T)
        self._postings_ptr = word_major.indptr.astype(np.int64)
        self._postings = word_major.indices.astype(np.int64)
        self._place_const = np.bincount(self._postings, weights=np.repeat(self._d00, np.diff(self._postings_ptr)),
                                        minlength=self.places.shape[0])
        self._index = True

    def query_terms(self, z: np.ndarray):
        """T0 and T1 of one query, see the module docstring. Both of shape (K,)."""
        state = self._states(self._check_query(z))
        q = np.arange(self.tree.n_words)
        return self._t0_tab[q, state], self._t1_tab[q, state]

    def _check_query(self, z) -> np.ndarray:
        z = np.asarray(z)
        if z.shape != (self.tree.n_words,):
            raise ValueError(f"an observation must have shape ({self.tree.n_words},), got {z.shape}")
        return z.astype(bool)

    # -- likelihoods ----------------------------------------------------------
    def log_likelihoods(self, z: np.ndarray, path: str = "full") -> np.ndarray:
        """``log p(Z | L_i)`` for every place.

        Parameters
        ----------
        z : ndarray of shape (K,), bool
        path : {"full", "fast"}

        Returns
        -------
        log_lik : ndarray of shape (N,), float64
        """
        if path == "full":
            t0, t1 = self.query_terms(z)
            if self._dense is None:
                self._dense = self.places.astype(np.float32)
            return t0.sum() + self._dense @ (t1 - t0).astype(np.float32)
        if path == "fast":
            if self._index is None:
                self._build_index()
            z = self._check_query(z)
            touched = z | np.where(self._has_parent, z[self._safe_parents], False)
            words = np.flatnonzero(touched)
            state = self._states(z)[words]
            t0 = self._t0_tab[words, state]
            delta = (self._t1_tab[words, state] - t0) - self._d00[words]
            scores = (self._t0_sum00 + (t0 - self._t0_tab[words, 0]).sum()) + self._place_const
            # Walk the posting lists of the touched words, all at once.
            starts = self._postings_ptr[words]
            lengths = self._postings_ptr[words + 1] - starts
            total = int(lengths.sum())
            if total:
                offsets = np.repeat(starts - np.cumsum(lengths) + lengths, lengths) + np.arange(total)
                scores = scores + np.bincount(self._postings[offsets], weights=np.repeat(delta, lengths),
                                              minlength=len(scores))
            return scores
        raise ValueError(f"path must be 'full' or 'fast', got {path!r}")

    def log_likelihood_of_models(self, z: np.ndarray, observations: np.ndarray) -> np.ndarray:
        """``log p(Z | L)`` for place models built from other observations (S, K) -> (S,)."""
        t0, t1 = self.query_terms(z)
        obs = np.asarray(observations, dtype=np.float32)
        return t0.sum() + obs @ (t1 - t0).astype(np.float32)

    def new_place_log_likelihood(self, z: np.ndarray) -> float:
        """``log p(Z | L_new)`` by the configured method."""
        z = self._check_query(z)
        if self.new_place == "sampling":
            ll = self.log_likelihood_of_models(z, self.samples)
            return float(logsumexp(ll) - np.log(len(ll)))
        states = self._states(z)
        words = np.flatnonzero(states)
        state = states[words]
        return float(self._mf_sum00 + (self._mf_tab[words, state] - self._mf_tab[words, 0]).sum())

    def mean_field_terms(self, z: np.ndarray) -> np.ndarray:
        """The mean-field new place's log term of each word for query ``z``, shape (K,).

        They sum to ``log p(Z | L_new)`` by the mean-field method (what
        :meth:`new_place_log_likelihood` computes from the all-zero state's sum)."""
        states = self._states(self._check_query(z))
        return self._mf_tab[np.arange(self.tree.n_words), states]

    def posterior(self, z: np.ndarray, path: str = "full") -> np.ndarray:
        """``p(L_i | Z)`` for the N places, then the new place (calibrated, see
        :mod:`visilab.localization.calibration`).

        Returns
        -------
        posterior : ndarray of shape (N + 1,), float64, sums to 1
        """
        return np.exp(log_posterior(self.log_likelihoods(z, path), self.new_place_log_likelihood(z),
                                    self._log_place_prior, self._log_new_prior, self.calibration))
