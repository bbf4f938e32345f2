"""Both labs in the real window, under Xvfb: the localisation panel shows its data, and
a bad data folder is a message in the window, not a crash."""
import json

import numpy as np

from visilab.files import read_png


def test_both_labs_side_by_side_with_the_localisation_data_loaded(tmp_path, run_visilab, gui_library):
    shot = tmp_path / "both.png"
    result = run_visilab("gui", "--size", "1280x800", "--frames", "5", "--data", str(gui_library),
                         "--screenshot", str(shot))
    assert result.returncode == 0, result.stderr
    state = json.loads(shot.with_suffix(".json").read_text())
    assert set(state["labs"]) == {"render", "localize"}
    assert state["labs"]["localize"]["ready"] and state["labs"]["localize"]["error"] is None
    picture = read_png(shot)
    x, y, width, height = state["labs"]["render"]["rect"]
    assert x + width < 640  # the rendering lab on the left half
    right_half = picture[:, 640:]
    assert right_half.std() > 20  # query and place images, plots
    # The query and chosen-place thumbnails: library frames are colourful, the GUI is grey.
    saturation = right_half.max(axis=2).astype(int) - right_half.min(axis=2)
    assert np.mean(saturation > 60) > 0.02


def test_a_folder_without_images_is_shown_as_an_error_in_the_window(tmp_path, run_visilab):
    (tmp_path / "data" / "map").mkdir(parents=True)
    (tmp_path / "data" / "query").mkdir()
    shot = tmp_path / "error.png"
    result = run_visilab("gui", "--lab", "localize", "--size", "900x700", "--frames", "3",
                         "--data", str(tmp_path / "data"), "--screenshot", str(shot))
    assert result.returncode == 0, result.stderr
    state = json.loads(shot.with_suffix(".json").read_text())["labs"]["localize"]
    assert not state["ready"] and "no images" in state["error"]
    picture = read_png(shot).astype(int)
    red_text = (picture[..., 0] > 200) & (picture[..., 1] < 120) & (picture[..., 2] < 120)
    assert red_text[:120].sum() > 50  # the error line near the top of the panel
