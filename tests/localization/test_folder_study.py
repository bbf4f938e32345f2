"""A dataset folder's study is trained once and cached by the folder's content; a new
theta_GIST retrains FAB-MAP* alone."""
import numpy as np
import pytest

from visilab.localization import study as study_module
from visilab.localization.study import DEFAULT_TRAINING, build_study, ensure_folder_study, folder_study_key


@pytest.fixture(scope="module")
def folder(small_library):
    return small_library(7, 24)


def test_a_folder_is_trained_once_then_loaded(folder, tmp_path, monkeypatch):
    monkeypatch.setenv("VISILAB_CACHE_DIR", str(tmp_path / "cache"))
    first = ensure_folder_study(folder)

    def no_training(*args, **kwargs):
        raise AssertionError("the cached study was trained again")
    monkeypatch.setattr(study_module, "build_study", no_training)
    again = ensure_folder_study(folder)
    for method in first.methods:
        np.testing.assert_array_equal(again.methods[method].posteriors, first.methods[method].posteriors)


def test_the_cache_key_follows_the_files_bytes(folder, tmp_path):
    copy = tmp_path / "lib"
    import shutil

    shutil.copytree(folder, copy)
    assert folder_study_key(copy)["content"] == folder_study_key(folder)["content"]
    image = sorted((copy / "map").glob("*.png"))[3]
    data = bytearray(image.read_bytes())
    data[-20] ^= 0xFF  # one byte of one image
    image.write_bytes(bytes(data))
    assert folder_study_key(copy)["content"] != folder_study_key(folder)["content"]


def test_a_new_theta_gist_retrains_fabmap_star_alone(folder):
    stages = []
    first = build_study(folder, lambda stage, done, total: stages.append(stage))
    assert any("map features" in s for s in stages)
    threshold = float(first.methods["fabmap-star"].localizer.gist_threshold_) * 1.5
    stages.clear()
    second = build_study(folder, lambda stage, done, total: stages.append(stage),
                         dict(DEFAULT_TRAINING, gist_threshold=threshold), methods=("fabmap-star",), previous=first)
    assert second.methods["fabmap"] is first.methods["fabmap"]  # kept as it was
    assert not any("features" in s for s in stages)  # the descriptors were reused
    assert any("FAB-MAP*" in s for s in stages) and not any(s.startswith("training FAB-MAP:") for s in stages)
    kept_before = len(first.methods["fabmap-star"].localizer.place_names_)
    assert len(second.methods["fabmap-star"].localizer.place_names_) < kept_before
