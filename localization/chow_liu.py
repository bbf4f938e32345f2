"""Chow-Liu tree over binary word presences.

Mutual information between every pair of words (from smoothed co-occurrence counts),
the maximum-weight spanning tree (Prim's algorithm on the dense MI matrix), and the
conditionals ``p(z_q = 1 | z_parent(q))``.
"""
from __future__ import annotations

import numpy as np

__all__ = ["ChowLiuTree", "mutual_information", "learn_chow_liu"]


def _joint_tables(z: np.ndarray, alpha: float, rows: slice | None = None):
    """Smoothed joint probabilities p(z_i = a, z_j = b) for rows i in ``rows``, all j."""
    n = z.shape[0]
    zf = z.astype(np.float32)
    n1 = zf.sum(axis=0)
    sel = slice(None) if rows is None else rows
    n11 = zf[:, sel].T @ zf  # (R, K) co-occurrence counts, exact in float32 for n < 2**24
    n1_i = n1[sel][:, None]
    n10 = n1_i - n11
    n01 = n1[None, :] - n11
    n00 = n - n1_i - n1[None, :] + n11
    denom = np.float32(n + 4.0 * alpha)
    a = np.float32(alpha)
    return [(c + a) / denom for c in (n00, n01, n10, n11)], (n1 + 2 * a) / denom


def mutual_information(z: np.ndarray, alpha: float = 1.0, block: int = 1024) -> np.ndarray:
    """Mutual information (nats) between the word presences, with Lidstone smoothing.

    Each of the four joint cells gets ``alpha`` pseudo-counts, so
    ``p(a, b) = (n_ab + alpha) / (n + 4 alpha)`` and the marginals follow from it.

    Parameters
    ----------
    z : ndarray of shape (n, K), bool
        Word presences of n training frames.

    Returns
    -------
    mi : ndarray of shape (K, K), float32
        Symmetric; the diagonal is set to 0.
    """
    z = _check(z)
    k = z.shape[1]
    mi = np.empty((k, k), dtype=np.float32)
    for start in range(0, k, block):
        rows = slice(start, min(k, start + block))
        (p00, p01, p10, p11), p1 = _joint_tables(z, alpha, rows)
        pi1 = p1[rows][:, None]
        pi0 = 1 - pi1
        pj1 = p1[None, :]
        pj0 = 1 - pj1
        mi[rows] = (p00 * np.log(p00 / (pi0 * pj0)) + p01 * np.log(p01 / (pi0 * pj1))
                    + p10 * np.log(p10 / (pi1 * pj0)) + p11 * np.log(p11 / (pi1 * pj1)))
    np.fill_diagonal(mi, 0.0)
    return mi


def maximum_spanning_tree(weights: np.ndarray, root: int = 0) -> np.ndarray:
    """Prim's algorithm on a dense symmetric weight matrix.

    Parameters
    ----------
    weights : ndarray of shape (K, K)

    Returns
    -------
    parents : ndarray of shape (K,), int64
        ``parents[root] == -1``; every other node's neighbour towards the root.
    """
    k = weights.shape[0]
    parents = np.full(k, root, dtype=np.int64)
    parents[root] = -1
    best = weights[root].astype(np.float64)
    done = np.zeros(k, dtype=bool)
    done[root] = True
    best[root] = -np.inf
    for _ in range(k - 1):
        v = int(np.argmax(best))
        done[v] = True
        best[v] = -np.inf
        row = weights[v]
        better = (row > best) & ~done
        best[better] = row[better]
        parents[better] = v
    return parents


class ChowLiuTree:
    """A tree-structured distribution over K binary word presences.

    Parameters
    ----------
    parents : ndarray of shape (K,), int
        Parent of each word; -1 for the root (exactly one).
    marginals : ndarray of shape (K,)
        ``p(z_q = 1)``.
    conditionals : ndarray of shape (K, 2)
        ``conditionals[q, b] = p(z_q = 1 | z_parent(q) = b)``; for the root both equal
        its marginal.
    """

    def __init__(self, parents, marginals, conditionals):
        parents = np.asarray(parents, dtype=np.int64)
        marginals = np.asarray(marginals, dtype=np.float64)
        conditionals = np.asarray(conditionals, dtype=np.float64)
        k = parents.shape[0] if parents.ndim == 1 else -1
        if parents.ndim != 1 or marginals.shape != (k,) or conditionals.shape != (k, 2):
            raise ValueError(
                f"tree arrays disagree: parents {parents.shape}, marginals {marginals.shape}, "
                f"conditionals {conditionals.shape} (expected (K,), (K,), (K, 2))"
            )
        if np.count_nonzero(parents < 0) != 1 or parents.max(initial=-1) >= k or parents.min() < -1:
            raise ValueError("tree parents must name exactly one root (-1) and valid word indices")
        for name, p in (("marginals", marginals), ("conditionals", conditionals)):
            if not (np.isfinite(p).all() and (p > 0).all() and (p < 1).all()):
                raise ValueError(f"tree {name} must be probabilities strictly between 0 and 1")
        self.parents_ = parents
        self.marginals_ = marginals
        self.conditionals_ = conditionals
        self.root_ = int(np.flatnonzero(parents < 0)[0])
        self.order_ = self._topological_order()

    @property
    def n_words(self) -> int:
        return self.parents_.shape[0]

    def _topological_order(self) -> np.ndarray:
        k = self.n_words
        children = [[] for _ in range(k)]
        for q, p in enumerate(self.parents_):
            if p >= 0:
                children[p].append(q)
        order, stack = [], [self.root_]
        while stack:
            v = stack.pop()
            order.append(v)
            stack.extend(children[v])
        if len(order) != k:
            raise ValueError("tree parents contain a cycle or a disconnected word")
        return np.asarray(order, dtype=np.int64)

    def edges(self) -> set[frozenset]:
        """The undirected edges, as a set of frozenset({q, parent})."""
        return {frozenset((int(q), int(p))) for q, p in enumerate(self.parents_) if p >= 0}

    def log_prob(self, z: np.ndarray) -> np.ndarray:
        """log p(Z) under the tree.

        Parameters
        ----------
        z : ndarray of shape (n, K), bool

        Returns
        -------
        log_p : ndarray of shape (n,)
        """
        z = _check(z)
        parent_state = np.where(self.parents_ >= 0, z[:, np.maximum(self.parents_, 0)], False)
        p1 = self.conditionals_[np.arange(self.n_words), parent_state.astype(np.int64)]
        return np.where(z, np.log(p1), np.log1p(-p1)).sum(axis=1)

    def sample(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """Draw n presence vectors by ancestral sampling.

        Returns
        -------
        z : ndarray of shape (n, K), bool
        """
        z = np.zeros((n, self.n_words), dtype=bool)
        u = rng.random((n, self.n_words))
        for q in self.order_:
            p = self.parents_[q]
            p1 = self.conditionals_[q, 1] if p < 0 else np.where(z[:, p], self.conditionals_[q, 1], self.conditionals_[q, 0])
            z[:, q] = u[:, q] < p1
        return z


def learn_chow_liu(z: np.ndarray, alpha: float = 1.0, root: int = 0) -> ChowLiuTree:
    """Fit a Chow-Liu tree to binary observations.

    Parameters
    ----------
    z : ndarray of shape (n, K), bool
        Word presences of the training frames (n >= 1, K >= 2).
    alpha : float
        Lidstone pseudo-count per joint cell (1 = Laplace), used for both the mutual
        information and the conditionals, so no probability is 0 or 1.
    root : int
        The root word (the distribution does not depend on it).

    Returns
    -------
    tree : ChowLiuTree
    """
    z = _check(z)
    if not alpha > 0:
        raise ValueError(f"smoothing alpha must be > 0, got {alpha}")
    k = z.shape[1]
    if not 0 <= root < k:
        raise ValueError(f"root must be a word index in 0..{k - 1}, got {root}")
    parents = maximum_spanning_tree(mutual_information(z, alpha), root)
    n = z.shape[0]
    zf = z.astype(np.float64)
    n1 = zf.sum(axis=0)
    marg = (n1 + 2 * alpha) / (n + 4 * alpha)
    cond = np.empty((k, 2))
    safe = np.maximum(parents, 0)
    n11 = np.einsum("ij,ij->j", zf, zf[:, safe])  # count(z_q = 1, z_p = 1)
    n1p = n1[safe]
    cond[:, 1] = (n11 + alpha) / (n1p + 2 * alpha)
    cond[:, 0] = (n1 - n11 + alpha) / (n - n1p + 2 * alpha)
    cond[parents < 0] = marg[parents < 0]
    return ChowLiuTree(parents, marg, cond)


def _check(z) -> np.ndarray:
    z = np.asarray(z)
    if z.ndim != 2 or z.shape[0] < 1 or z.shape[1] < 2:
        raise ValueError(f"observations must have shape (n >= 1, K >= 2), got {z.shape}")
    if z.dtype != bool:
        if not np.isin(z, (0, 1)).all():
            raise ValueError("observations must be binary (0/1 or bool)")
        z = z.astype(bool)
    return z
