"""``visilab window`` as a user runs it, on the test display."""

from visilab.files import read_png


def test_window_draws_the_lab_and_the_keys(tmp_path, run_visilab):
    shot = tmp_path / "window.png"
    result = run_visilab("window", "--size", "640x400", "--frames", "5", "--screenshot", str(shot))
    assert result.returncode == 0, result.stderr
    picture = read_png(shot)
    assert picture.shape == (400, 640, 3)
    band, scene = picture[:60], picture[150:]
    assert scene.std() > 20  # the room, tori and shadows
    assert (band > 200).mean() > 0.01 and (band < 60).mean() > 0.3  # light key text on the dark band


def test_window_screenshot_needs_frames(tmp_path, run_visilab):
    result = run_visilab("window", "--screenshot", str(tmp_path / "w.png"))
    assert result.returncode == 2
    assert result.stderr.strip() == "visilab window: error: --screenshot needs --frames N"
