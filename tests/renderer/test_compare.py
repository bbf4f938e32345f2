"""Shadow volumes beside the shadow map, with their disagreement marked."""
import numpy as np

from visilab.app.cli import main
from visilab.files import read_png
from visilab.renderer.camera import preset_camera
from visilab.renderer.compare import DISAGREE_RGB, compare, compose_comparison
from visilab.renderer.scene import Scene
from visilab.renderer.shadow_renderer import RenderOptions


def test_compare_marks_exactly_where_the_masks_differ(renderer):
    scene = Scene(16)
    state = scene.at(2.5)
    camera = preset_camera("overview", scene, state)
    fine = compare(renderer, state, camera, RenderOptions("auto"))
    coarse = compare(renderer, state, camera, RenderOptions("auto", shadowmap_size=16, pcf=1))
    assert fine.volumes.technique == "auto" and fine.shadow_map.technique == "shadowmap"
    np.testing.assert_array_equal(fine.disagree, (fine.volumes.shadow != fine.shadow_map.shadow) & (fine.volumes.depth < 1))
    assert fine.disagreement < 0.01 < coarse.disagreement
    image = compose_comparison(coarse, info=False)
    assert image.shape == (120, 2 * 160 + 2, 3)
    left = image[:, :160].astype(int)
    magenta = (left[..., 0] > 200) & (left[..., 2] > 200) & (left[..., 1] < 60)
    assert DISAGREE_RGB == (255, 0, 255) and coarse.disagree.any()
    assert np.all(magenta[coarse.disagree])
    assert np.array_equal(image[:, :160][~coarse.disagree], coarse.volumes.color[~coarse.disagree])


def test_render_compare_writes_the_side_by_side_picture(tmp_path, capsys, gl_context):
    out = tmp_path / "compare.png"
    assert main(["render", "--compare", "--size", "96x64", "--precision", "8", "--out", str(out)]) == 0
    image = read_png(out)
    assert image.shape[1] == 2 * 96 + 2 and image.shape[0] > 64  # the note's strip below
    assert "disagree on" in capsys.readouterr().out
    assert main(["render", "--compare", "--size", "16x16", "--out", str(out), "--dump", str(tmp_path / "d.npz")]) == 2
    assert "--dump saves one frame" in capsys.readouterr().err
