"""Descriptors read back from the cache are the ones computed; a change of image or extractor recomputes."""
import numpy as np
import pytest

from visilab.localization.features import FeatureExtractor
from visilab.localization.frame_cache import cached_frames
from visilab.localization.pipeline import FabMapLocalizer, extract_frames


@pytest.fixture(scope="module")
def map_paths(small_library):
    folder = small_library(7, 12)
    return sorted((folder / "map").glob("*.png"))


def counting(extractor, with_gist):
    calls = []

    def extract(paths):
        calls.append(len(paths))
        return extract_frames(paths, extractor, with_gist)
    return extract, calls


def assert_same(a, b):
    assert a.names == b.names and a.skipped == b.skipped
    assert len(a.descriptors) == len(b.descriptors)
    for x, y in zip(a.descriptors, b.descriptors):
        np.testing.assert_array_equal(x, y)
    if a.gist is None:
        assert b.gist is None
    else:
        np.testing.assert_array_equal(a.gist, b.gist)


@pytest.mark.parametrize("with_gist", [True, False])
def test_cached_frames_equal_fresh_ones_and_are_computed_once(map_paths, with_gist):
    extractor = FeatureExtractor(max_features=150)
    extract, calls = counting(extractor, with_gist)
    first = cached_frames(map_paths, extractor, with_gist, extract)
    again = cached_frames(map_paths, extractor, with_gist, extract)
    assert calls == [len(map_paths)]  # the second came from the cache
    fresh = extract_frames(map_paths, extractor, with_gist)
    assert_same(first, fresh)
    assert_same(again, fresh)


def test_another_extractor_or_changed_bytes_are_computed_again(map_paths, tmp_path):
    paths = []
    for path in map_paths[:4]:
        copy = tmp_path / path.name
        copy.write_bytes(path.read_bytes())
        paths.append(copy)
    extract, calls = counting(FeatureExtractor(max_features=100), False)
    cached_frames(paths, FeatureExtractor(max_features=100), False, extract)
    cached_frames(paths, FeatureExtractor(max_features=100), False, extract)
    other, other_calls = counting(FeatureExtractor(max_features=80), False)
    cached_frames(paths, FeatureExtractor(max_features=80), False, other)
    paths[0].write_bytes(map_paths[5].read_bytes())  # same name, other image
    changed = cached_frames(paths, FeatureExtractor(max_features=100), False, extract)
    assert calls == [4, 4] and other_calls == [4]
    assert_same(changed, extract_frames(paths, FeatureExtractor(max_features=100), False))


def test_training_twice_with_other_parameters_reads_the_frames_back(map_paths, monkeypatch):
    import visilab.localization.pipeline as pipeline

    FabMapLocalizer(method="fabmap-star", n_words=40, max_features=150).fit(map_paths)
    monkeypatch.setattr(pipeline, "extract_frames", lambda *a, **k: pytest.fail("computed again"))
    model = FabMapLocalizer(method="fabmap-star", n_words=25, max_features=150, gist_threshold=0.02).fit(map_paths)
    assert model.vocabulary_.n_words == 25
