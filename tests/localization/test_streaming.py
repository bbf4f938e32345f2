"""Training and localising stream the images: memory grows with the places, not the frames."""
import shutil
import tracemalloc

import numpy as np
import pytest

import visilab.localization.pipeline as pipeline
from visilab.localization.pipeline import FabMapLocalizer, extract_frames

DISTINCT = 6  # different views in a folder of repeated frames


@pytest.fixture(scope="module")
def views(small_library):
    frames = sorted((small_library(7, 12) / "map").glob("*.png"))
    return frames[::2][:DISTINCT]


def repeated_folder(views, folder, repeats):
    """Each view ``repeats`` times in a row, as a robot standing still would record it."""
    folder.mkdir()
    for i, view in enumerate(v for v in views for _ in range(repeats)):
        shutil.copy(view, folder / f"{i:06d}.png")
    return sorted(folder.glob("*.png"))


def peak_training_memory(paths) -> int:
    tracemalloc.start()
    try:
        FabMapLocalizer(method="fabmap-star", n_words=40, calibration="none").fit(paths)
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_fabmap_star_memory_does_not_grow_with_repeated_frames(views, tmp_path, monkeypatch):
    monkeypatch.setattr(pipeline, "FRAME_CHUNK", 16)
    few = repeated_folder(views, tmp_path / "few", 4)
    many = repeated_folder(views, tmp_path / "many", 40)
    peak_training_memory(repeated_folder(views, tmp_path / "warm", 2))  # caches, filter banks
    small, large = peak_training_memory(few), peak_training_memory(many)
    extra = len(many) - len(few)
    descriptor_bytes = np.mean([d.nbytes for d in extract_frames(views, FabMapLocalizer().extractor, False).descriptors])
    # Each extra frame may add its GIST (2 KB, kept for theta_GIST) and some bookkeeping;
    # holding its local descriptors too (FAB-MAP* needs its places' only) would add more.
    assert descriptor_bytes > 16_000
    assert large - small < extra * 8_000, (small, large, extra)


def test_streamed_fabmap_star_is_the_one_trained_in_memory(views, tmp_path, monkeypatch):
    monkeypatch.setattr(pipeline, "FRAME_CHUNK", 8)
    paths = repeated_folder(views, tmp_path / "map", 5)
    streamed = FabMapLocalizer(method="fabmap-star", n_words=40).fit(paths)
    frames = extract_frames(paths, streamed.extractor, True)
    in_memory = FabMapLocalizer(method="fabmap-star", n_words=40).fit(paths, frames=frames)
    assert streamed.place_frames_.tolist() == in_memory.place_frames_.tolist() == list(range(0, len(paths), 5))
    np.testing.assert_array_equal(streamed.vocabulary_.centers_, in_memory.vocabulary_.centers_)
    np.testing.assert_array_equal(streamed.places_, in_memory.places_)
    assert streamed.calibration_ == in_memory.calibration_


def test_localize_batch_streams_and_can_keep_only_the_best_places(views, monkeypatch):
    monkeypatch.setattr(pipeline, "FRAME_CHUNK", 2)
    model = FabMapLocalizer(method="fabmap", n_words=40).fit(views)
    whole, _ = model.localize_batch(views)
    trimmed, _ = model.localize_batch(views, keep_top=3)
    assert [r.query for r in trimmed] == [p.name for p in views]
    for a, b in zip(whole, trimmed):
        assert b.posterior is None and b.top(3) == a.top(3) and b.top(5) == a.top(3)
        assert (b.best_place, b.probability) == (a.best_place, a.probability)
