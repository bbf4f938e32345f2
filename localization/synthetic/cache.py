"""visilab's cache of built-in data: built once, found complete or rebuilt.

Each entry is a folder ``<cache>/<name>/`` built by a function into a hidden
temporary sibling, given a completion marker ``.complete.json`` (written last,
holding the entry's key and the size of every file in it), then renamed into place.
An entry counts as present only when its marker exists, its key matches and every
file it lists is there with its size; a half-written entry (an interrupted run, a
different generator version) is removed and rebuilt, never loaded, and a damaged one
(a file deleted or truncated) is named in a :class:`CacheWarning` and rebuilt. A
loader that finds a file corrupt inside (same size) calls :func:`invalidate` and
builds again.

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
import warnings
from collections.abc import Callable
from pathlib import Path

from visilab.files import write_text

from .config import GENERATOR_VERSION, SynthConfig
from .traversal import OnFrame, Progress, write_dataset_into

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


class CacheWarning(UserWarning):
    """A cache entry was found damaged (a file missing or changed) and is rebuilt."""


def is_complete(path, key: dict) -> bool:
    """True when ``path`` holds a finished, undamaged entry built with ``key``."""
    return _problem(Path(path), key) is None


def _problem(path: Path, key: dict) -> tuple[str, bool] | None:
    """Why ``path`` is not a usable entry, and whether that is damage (worth a warning)."""
    try:
        with open(path / MARKER, encoding="utf-8") as f:
            marker = json.load(f)
        if marker.get("key") != _jsonable(key):
            return "built with another key", False
        files = marker["files"]  # KeyError: a marker from before file lists, rebuilt once
    except (OSError, ValueError, AttributeError, KeyError, TypeError):
        return "not complete", False
    for name, size in files.items():
        try:
            actual = (path / name).stat().st_size
        except OSError:
            return f"{name} is missing", True
        if actual != size:
            return f"{name} has {actual} bytes, not the {size} it was written with", True
    return None


def invalidate(path) -> None:
    """Mark the entry at ``path`` as not complete (a loader found it corrupt): the next
    :func:`ensure_cached` rebuilds it."""
    with contextlib.suppress(FileNotFoundError):
        (Path(path) / MARKER).unlink()


def _file_sizes(folder: Path) -> dict:
    return {p.relative_to(folder).as_posix(): p.stat().st_size for p in sorted(folder.rglob("*")) if p.is_file()}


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
    problem = _problem(path, key)
    if problem is None:
        return path
    with _locked(root / f".{name}.lock"):
        if is_complete(path, key):  # another process finished it while we waited
            return path
        if problem[1]:
            warnings.warn(f"cache entry {path}: {problem[0]}; rebuilding the entry", CacheWarning, stacklevel=2)
        for stale in root.glob(f".{name}.partial-*"):
            shutil.rmtree(stale, ignore_errors=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{name}.partial-", dir=root))
        try:
            build(tmp)
            marker = {"name": name, "key": _jsonable(key), "files": _file_sizes(tmp)}
            write_text(tmp / MARKER, json.dumps(marker, indent=2) + "\n")
            if path.exists() or path.is_symlink():
                _remove(path, root, name)
            os.replace(tmp, path)
        except OSError as exc:
            shutil.rmtree(tmp, ignore_errors=True)
            if exc.errno and not exc.filename:  # a write that failed inside a library (a full disk): say where
                raise OSError(f"cannot write the cache entry {path}: {exc.strerror}") from None
            raise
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


def ensure_default_dataset(progress: Progress | None = None, config: SynthConfig | None = None,
                           on_frame: OnFrame | None = None) -> Path:
    """The built-in synthetic library (``map/``, ``query/``, ``metadata.json``), rendered
    into the cache the first time and loaded from it afterwards.

    ``progress(done, total)`` and ``on_frame`` (see :func:`write_dataset_into`) are called
    only while rendering. ``config`` defaults to :data:`DEFAULT_CONFIG`; another config
    replaces the cached dataset.
    """
    config = DEFAULT_CONFIG if config is None else config
    return ensure_cached(DEFAULT_DATASET, lambda folder: write_dataset_into(folder, config, progress, on_frame),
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
