"""A tqdm progress bar on stderr behind a ``progress(done, total)`` callback.

The library code (``visilab.localization.synthetic``, and later model training) reports
progress through such callbacks and knows nothing of tqdm; commands wrap them::

    with progress_bar("rendering") as progress:
        ensure_default_dataset(progress=progress)
"""
from __future__ import annotations

import contextlib
import sys


@contextlib.contextmanager
def progress_bar(desc: str, unit: str = "frame"):
    """One bar behind a ``progress(done, total)`` callback, opened on its first report
    (nothing is drawn when nothing needs doing)."""
    with staged_progress(unit) as update:
        yield lambda done, total: update(desc, done, total)


@contextlib.contextmanager
def staged_progress(unit: str = "step"):
    """One tqdm bar per stage behind a ``progress(stage, done, total)`` callback."""
    from tqdm import tqdm

    bar, current = None, None

    def update(stage: str, done: int, total: int) -> None:
        nonlocal bar, current
        if stage != current:
            if bar is not None:
                bar.close()
            bar, current = tqdm(total=total, desc=stage, unit=unit, file=sys.stderr, dynamic_ncols=True), stage
        bar.total = total
        bar.update(done - bar.n)

    try:
        yield update
    finally:
        if bar is not None:
            bar.close()
