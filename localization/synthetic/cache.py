"""visilab's cache of built-in data: built once, found complete or rebuilt.

Each entry is a folder ``<cache>/<name>/`` built by a function into a hidden
temporary sibling, given a completion marker ``.complete.json`` (written last,
holding the entry's key), then renamed into place. An entry counts as present only
when its marker exists and its key matches; a half-written entry (an interrupted
run, a different generator version) is removed and rebuilt, never loaded.

The cache lives in the user's cache folder (``platformdirs.user_cache_dir("visilab")``,
XDG on Linux) unless ``VISILAB_CACHE_DIR`` names another. The same rule serves the
default dataset here and, later, the default FAB-MAP / FAB-MAP* models::

    ensure_cached("fabmap-default", build=train_into, key={"dataset": ..., "version": 1})
"""
from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

from visilab.files import write_text

from .config import GENERATOR_VERSION, SynthConfig
from .traversal import Progress, write_dataset_into

CACHE_ENV = "VISILAB_CACHE_DIR"
MARKER = ".complete.json"
DEFAULT_DATASET = "synthetic-library"
DEFAULT_CONFIG = SynthConfig()


def cache_root() -> Path:
    """The cache folder: ``$VISILAB_CACHE_DIR`` if set, else the platform's user cache dir."""
    env = os.environ.get(CACHE_ENV)
    if env:
        return Path(env)
    from platformdirs import user_cache_dir

    return Path(user_cache_dir("visilab"))


def is_complete(path, key: dict) -> bool:
    """True when ``path`` holds a finished entry built with ``key``."""
    marker = Path(path) / MARKER
    try:
        with open(marker, encoding="utf-8") as f:
            return json.load(f).get("key") == _jsonable(key)
    except (OSError, ValueError, AttributeError):
        return False


def ensure_cached(name: str, build: Callable[[Path], None], key: dict) -> Path:
    """The cache entry ``name``, built by ``build(folder)`` unless a complete one with
    the same ``key`` is already there. Returns its folder.

    ``build`` writes into the empty folder it is given; if it raises (or the process
    dies), nothing that looks complete is left behind, and the next call rebuilds.
    """
    if not name or "/" in name or name.startswith("."):
        raise ValueError(f"cache entry names are plain folder names, got {name!r}")
    root = cache_root()
    root.mkdir(parents=True, exist_ok=True)
    path = root / name
    if is_complete(path, key):
        return path
    with _locked(root / f".{name}.lock"):
        if is_complete(path, key):  # another process finished it while we waited
            return path
        for stale in root.glob(f".{name}.partial-*"):
            shutil.rmtree(stale, ignore_errors=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{name}.partial-", dir=root))
        try:
            build(tmp)
            write_text(tmp / MARKER, json.dumps({"name": name, "key": _jsonable(key)}, indent=2) + "\n")
            if path.exists() or path.is_symlink():
                _remove(path, root, name)
            os.replace(tmp, path)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
    return path


def default_dataset_key(config: SynthConfig | None = None) -> dict:
    """What a cached default dataset must have been built with to be loaded."""
    config = DEFAULT_CONFIG if config is None else config
    return {"generator_version": GENERATOR_VERSION, "config": config.to_dict()}


def default_dataset_path() -> Path:
    """Where the built-in dataset lives (it may not be built yet)."""
    return cache_root() / DEFAULT_DATASET


def ensure_default_dataset(progress: Progress | None = None, config: SynthConfig | None = None) -> Path:
    """The built-in synthetic library (``map/``, ``query/``, ``metadata.json``), rendered
    into the cache the first time and loaded from it afterwards.

    ``progress(done, total)`` is called only while rendering. ``config`` defaults to
    :data:`DEFAULT_CONFIG`; another config replaces the cached dataset.
    """
    config = DEFAULT_CONFIG if config is None else config
    return ensure_cached(DEFAULT_DATASET, lambda folder: write_dataset_into(folder, config, progress),
                         default_dataset_key(config))


def _remove(path: Path, root: Path, name: str) -> None:
    """Move an old or half-written entry aside, then delete it."""
    if path.is_symlink() or path.is_file():
        path.unlink()
        return
    aside = Path(tempfile.mkdtemp(prefix=f".{name}.old-", dir=root))
    os.replace(path, aside / name)
    shutil.rmtree(aside, ignore_errors=True)


@contextlib.contextmanager
def _locked(lock_path: Path):
    """An exclusive lock between processes building the same entry (where the OS has flock)."""
    try:
        import fcntl
    except ImportError:  # Windows: no cross-process lock; the rename still keeps entries whole
        yield
        return
    with open(lock_path, "a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def _jsonable(value):
    return json.loads(json.dumps(value))
