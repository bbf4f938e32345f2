"""BLAS and OpenMP held to one thread while any caller needs it.

On a 2-core machine the localisation stack already runs its own threads (describing
images, two methods trained side by side, the GUI); OpenBLAS's and OpenMP's threads on
top of those spin waiting for each other and cost more than they give (measured: one
k-means of the built-in library took 126 CPU s on two threads, 17 on one, with the same
centres; GIST's prefilter 4-6 ms an image with them, 1.7-2.3 ms without).
"""
from __future__ import annotations

import contextlib
import functools
import threading

_lock = threading.Lock()
_users = 0
_limiter = None


@functools.lru_cache(maxsize=1)
def _controller():
    try:
        from threadpoolctl import ThreadpoolController
    except ImportError:  # pragma: no cover - threadpoolctl comes with scikit-learn
        return None
    return ThreadpoolController()


@contextlib.contextmanager
def one_thread():
    """BLAS and OpenMP on one thread inside; the first caller in limits them, the last one
    out restores them, so callers on several threads never undo each other's limit."""
    global _users, _limiter
    controller = _controller()
    if controller is None:
        yield
        return
    with _lock:
        if _users == 0:
            _limiter = controller.limit(limits=1)
        _users += 1
    try:
        yield
    finally:
        with _lock:
            _users -= 1
            if _users == 0:
                _limiter.restore_original_limits()
