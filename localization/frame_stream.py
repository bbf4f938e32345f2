"""Describe frames while they are being rendered: the built-in library's first start reads
no image back, and its features are ready when its last frame is.

The frames are the ones :func:`~.pipeline.extract_frames` gives for the PNG files (the
images handed over are the BGR arrays those files hold, losslessly).
"""
from __future__ import annotations

from concurrent.futures import Future, ThreadPoolExecutor

import numpy as np

from .pipeline import GIST_CHUNK, FeatureExtractor, Frames, extract_frames, join_frames

WORKERS = 2
CHUNK = GIST_CHUNK  # frames described together: GIST is batched by the same count
AHEAD = 16  # chunks waiting or in work before the renderer waits (16 x 16 frames of 230 KB at 320x240)


class FrameStream:
    """Frames of several traversals, handed over one at a time and in order with :meth:`add`,
    described on background threads a chunk at a time (a context manager: its threads end
    with the ``with``).

    Parameters
    ----------
    extractor : FeatureExtractor
    with_gist : dict
        Traversal name -> whether its frames need their GIST (FAB-MAP*'s map does).
    """

    def __init__(self, extractor: FeatureExtractor, with_gist: dict[str, bool]):
        self.extractor, self.with_gist = extractor, dict(with_gist)
        self._pool = ThreadPoolExecutor(WORKERS, thread_name_prefix="describe")
        self._waiting: dict[str, list[tuple[str, np.ndarray]]] = {name: [] for name in with_gist}
        self._chunks: dict[str, list[Future]] = {name: [] for name in with_gist}
        self.count = 0

    def add(self, traversal: str, name: str, image: np.ndarray) -> None:
        """Take the next frame of ``traversal`` (its file name and its image, uint8)."""
        waiting = self._waiting[traversal]
        waiting.append((name, image))
        self.count += 1
        if len(waiting) == CHUNK:
            self._submit(traversal)

    def _submit(self, traversal: str) -> None:
        names, images = map(list, zip(*self._waiting[traversal]))
        self._waiting[traversal] = []
        busy = [f for chunks in self._chunks.values() for f in chunks if not f.done()]
        if len(busy) >= AHEAD:  # bounded memory: the renderer waits for the oldest chunk
            busy[0].result()
        self._chunks[traversal].append(self._pool.submit(
            extract_frames, images, self.extractor, self.with_gist[traversal], names=names, n_jobs=1))

    def frames(self) -> dict[str, Frames]:
        """Every traversal's frames, once all are described (a describing error is raised here)."""
        for traversal, waiting in self._waiting.items():
            if waiting:
                self._submit(traversal)
        return {traversal: join_frames([f.result() for f in chunks], self.with_gist[traversal])
                for traversal, chunks in self._chunks.items()}

    def __enter__(self) -> FrameStream:
        return self

    def __exit__(self, *exc) -> None:
        self._pool.shutdown(cancel_futures=True)  # a failed render leaves nothing running
