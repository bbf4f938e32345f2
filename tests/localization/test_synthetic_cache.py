"""The cache of built-in data: built once, a half-written entry rebuilt, never loaded."""
import json

import pytest

from visilab.localization.synthetic import SynthConfig, cache, read_poses


@pytest.fixture(autouse=True)
def cache_dir(tmp_path, monkeypatch):
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "cache"))
    return tmp_path / "cache"


def writer(calls, text="ok"):
    def build(folder):
        calls.append(folder)
        (folder / "data.txt").write_text(text)

    return build


def test_cache_dir_follows_the_environment(cache_dir):
    assert cache.cache_root() == cache_dir
    assert cache.default_dataset_path() == cache_dir / "synthetic-library"


def test_an_entry_is_built_once_then_loaded():
    calls = []
    first = cache.ensure_cached("thing", writer(calls), key={"v": 1})
    second = cache.ensure_cached("thing", writer(calls), key={"v": 1})
    assert first == second and len(calls) == 1
    assert (first / "data.txt").read_text() == "ok"
    assert json.loads((first / cache.MARKER).read_text())["key"] == {"v": 1}


def test_an_interrupted_build_leaves_nothing_complete_and_is_rebuilt(cache_dir):
    def dies(folder):
        (folder / "data.txt").write_text("half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        cache.ensure_cached("thing", dies, key={"v": 1})
    assert not (cache_dir / "thing").exists()
    assert [p.name for p in cache_dir.iterdir()] == [".thing.lock"]
    calls = []
    path = cache.ensure_cached("thing", writer(calls), key={"v": 1})
    assert len(calls) == 1 and (path / "data.txt").read_text() == "ok"


def test_a_folder_without_its_marker_is_rebuilt_not_loaded(cache_dir):
    # What a process killed before the rename (or an older visilab) could leave.
    half = cache_dir / "thing"
    half.mkdir(parents=True)
    (half / "data.txt").write_text("half")
    (cache_dir / ".thing.partial-abc").mkdir()
    calls = []
    path = cache.ensure_cached("thing", writer(calls), key={"v": 1})
    assert len(calls) == 1 and (path / "data.txt").read_text() == "ok"
    assert not (cache_dir / ".thing.partial-abc").exists()


def test_a_different_key_rebuilds():
    calls = []
    cache.ensure_cached("thing", writer(calls, "one"), key={"v": 1})
    path = cache.ensure_cached("thing", writer(calls, "two"), key={"v": 2})
    assert len(calls) == 2 and (path / "data.txt").read_text() == "two"


@pytest.mark.parametrize("name", ["", "a/b", ".hidden"])
def test_entry_names_are_plain(name):
    with pytest.raises(ValueError, match="plain folder names"):
        cache.ensure_cached(name, writer([]), key={})


def test_default_dataset_is_rendered_once_with_progress(ctx, monkeypatch):
    tiny = SynthConfig(seed=1, frames=3, size=(32, 24))
    seen = []
    path = cache.ensure_default_dataset(progress=lambda done, total: seen.append((done, total)), config=tiny)
    assert seen[0] == (0, 6) and seen[-1] == (6, 6) and [d for d, _ in seen] == sorted(d for d, _ in seen)
    names, poses = read_poses(path / "query")
    assert len(names) == 3
    # Loaded the second time: rendering is not even attempted.
    monkeypatch.setattr(cache, "write_dataset_into", lambda *a, **k: pytest.fail("rendered again"))
    assert cache.ensure_default_dataset(config=tiny) == path


def test_default_dataset_interrupted_mid_render_is_rebuilt(ctx, cache_dir):
    tiny = SynthConfig(seed=1, frames=3, size=(32, 24))

    def stop(done, total):
        if done == 4:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        cache.ensure_default_dataset(progress=stop, config=tiny)
    assert not cache.default_dataset_path().exists()
    path = cache.ensure_default_dataset(config=tiny)
    assert cache.is_complete(path, cache.default_dataset_key(tiny))
    assert len(read_poses(path / "map")[0]) == 3
