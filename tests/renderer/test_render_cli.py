"""``visilab render``: the command-line contract later checks rely on."""
import subprocess
import sys

import numpy as np
import pytest

from visilab.app.cli import main
from visilab.files import read_png
from visilab.renderer.dump import load_dump


def test_render_writes_the_png_and_a_dump_with_the_promised_fields(tmp_path, gl_context):
    out, dump = tmp_path / "frame.png", tmp_path / "frame.npz"
    status = main(["render", "--size", "96x64", "--precision", "8", "--time", "1.5", "--light", "0.5,3,0.2",
                   "--overlay", "stencil,silhouettes,volumes", "--out", str(out), "--dump", str(dump)])
    assert status == 0
    fields = load_dump(dump)
    assert fields["color"].shape == (64, 96, 3) and fields["depth"].shape == (64, 96)
    assert np.array_equal(fields["color"], read_png(out))
    assert np.allclose(fields["light"], [0.5, 3, 0.2])
    assert fields["occluders"].shape == (4 * 2 * 8 * 8, 3, 3)
    assert (fields["technique"], fields["caps"]) == ("zfail", True)
    assert np.array_equal(fields["shadow"], (fields["depth"] < 1) & (fields["stencil"] != 0))
    assert fields["shadow"].any() and not fields["shadow"].all()


def test_the_dump_matrices_are_the_ones_used(tmp_path, gl_context):
    """Projecting the light with the dumped matrices lands on the light marker's pixels."""
    dump = tmp_path / "frame.npz"
    main(["render", "--size", "160x120", "--camera", "5,5,5", "--target", "0,3.2,0", "--no-info",
          "--out", str(tmp_path / "f.png"), "--dump", str(dump)])
    fields = load_dump(dump)
    clip = fields["proj"] @ fields["view"] @ np.r_[fields["light"], 1.0]
    ndc = clip[:3] / clip[3]
    col, row = (ndc[0] + 1) / 2 * 160, (1 - ndc[1]) / 2 * 120
    assert (int(col), int(row)) == (80, 60)  # the target is the light: image centre
    marker = fields["color"][59:61, 79:81, :2]  # red and green of the pale-yellow marker
    assert marker.min() > 200 and fields["color"][:20].max() < 200  # top row first: the marker is not up there


def test_a_point_with_a_leading_minus_is_read_as_a_value(tmp_path, gl_context):
    dump = tmp_path / "frame.npz"
    status = main(["render", "--size", "80x60", "--camera", "-7,1.2,3", "--light", "-0.5,3,0", "--time", "-1",
                   "--no-info", "--out", str(tmp_path / "f.png"), "--dump", str(dump)])
    assert status == 0
    fields = load_dump(dump)
    assert np.allclose(fields["light"], (-0.5, 3, 0))
    eye = -np.linalg.inv(fields["view"][:3, :3]) @ fields["view"][:3, 3]
    assert np.allclose(eye, (-7, 1.2, 3), atol=1e-5)


def test_no_caps_and_none_are_recorded(tmp_path, gl_context):
    for technique, extra, caps in (("zfail", ["--no-caps"], False), ("none", [], False), ("zpass", [], False)):
        dump = tmp_path / f"{technique}.npz"
        assert main(["render", "--size", "32x24", "--precision", "4", "--technique", technique, *extra,
                     "--out", str(tmp_path / "f.png"), "--dump", str(dump)]) == 0
        fields = load_dump(dump)
        assert (fields["technique"], fields["caps"]) == (technique, caps)
        if technique == "none":
            assert not fields["stencil"].any() and not fields["shadow"].any()


@pytest.mark.parametrize("arguments, message", [
    (["--size", "800"], "size must look like 800x600"),
    (["--size", "0x10"], "size sides must be in 1..8192"),
    (["--camera", "1,2"], "expected three finite numbers"),
    (["--light", "1,nan,2"], "expected three finite numbers"),
    (["--technique", "shadowy"], "invalid choice: 'shadowy'"),
    (["--precision", "-3"], "must be positive"),
    (["--precision", "2"], "precision must be at least 3"),
    (["--overlay", "stencil,heat"], "unknown overlay 'heat'"),
    (["--camera", "0,3.2,0", "--target", "0,3.2,0"], "camera and target are at the same point"),
])
def test_bad_input_is_one_clear_line_and_status_2(tmp_path, capsys, gl_context, arguments, message):
    assert exit_status(["render", "--out", str(tmp_path / "f.png"), "--size", "16x16", *arguments]) == 2
    error = capsys.readouterr().err.strip()
    assert message in error and len(error.splitlines()) == 1
    assert not (tmp_path / "f.png").exists()


def exit_status(argv) -> int:
    """What the shell would see: argparse exits, our own errors return."""
    try:
        return main(argv)
    except SystemExit as exit:
        return exit.code


def test_unwritable_output_is_refused_before_rendering(tmp_path):
    result = subprocess.run([sys.executable, "-m", "visilab", "render", "--out", str(tmp_path / "missing" / "f.png")],
                            capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stderr.strip() == f"visilab render: error: argument --out: cannot write {tmp_path / 'missing' / 'f.png'}: " \
                                    f"folder {tmp_path / 'missing'} does not exist"
    assert "Traceback" not in result.stderr
