"""The distribution installs one top-level package, and the maths imports without the GUI, GL or OpenCV."""
from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# What the FAB-MAP and Chow-Liu maths and the connectivity code must not need.
HEAVY = ("cv2", "dearpygui", "matplotlib", "moderngl", "OpenGL", "glfw")

BLOCK_HEAVY = f"""
import sys
class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {HEAVY!r}:
            raise ImportError("blocked: " + name)
sys.meta_path.insert(0, Block())
"""


def test_maths_modules_import_without_gui_gl_or_opencv():
    modules = ["visilab.localization.fabmap", "visilab.localization.chow_liu", "visilab.localization.distinct",
               "visilab.localization.evaluation", "visilab.localization.vocabulary", "visilab.renderer.connectivity",
               "visilab.renderer.shadow_volume"]
    code = BLOCK_HEAVY + "".join(f"import {m}\n" for m in modules) + (
        "from visilab.localization import FabMap, learn_chow_liu\n"
        f"print(sorted(m for m in sys.modules if m.split('.')[0] in {HEAVY!r}))\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd="/")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"


def test_localization_names_load_on_first_use():
    code = BLOCK_HEAVY + ("import visilab.localization as loc\nloc.FabMap\n"
                          "try:\n    loc.FeatureExtractor\nexcept ImportError as e:\n    print(e)\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd="/")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "blocked: cv2"  # the feature code does need OpenCV, and only when asked for


def test_wheel_has_one_top_level_package_and_renders_outside_the_checkout(tmp_path):
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation",
                    "-w", str(tmp_path / "dist"), str(ROOT)], check=True, capture_output=True)
    (wheel,) = (tmp_path / "dist").glob("visilab-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert {n.split("/")[0] for n in names if not n.split("/")[0].endswith(".dist-info")} == {"visilab"}
    assert "visilab/assets/shaders/scene.vert.glsl" in names and "visilab/assets/meshes/knot.obj" in names
    assert "visilab/assets/lessons/zpass-eye-inside.json" in names
    for font in ("NotoSans-Regular.ttf", "NotoSansMono-Regular.ttf", "OFL.txt"):  # the window's fonts, and their licence
        assert f"visilab/assets/fonts/{font}" in names
    site = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(site), str(wheel)],
                   check=True, capture_output=True)
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    env = {"PYTHONPATH": str(site), "PATH": "/usr/bin:/bin"}
    result = subprocess.run([sys.executable, "-m", "visilab", "render", "--out", "frame.png", "--size", "64x48"],
                            capture_output=True, text=True, cwd=outside, env=env)
    assert result.returncode == 0, result.stderr
    assert (outside / "frame.png").stat().st_size > 0
    where = subprocess.run([sys.executable, "-c", "import visilab.renderer; print(visilab.renderer.__file__)"],
                           capture_output=True, text=True, cwd=outside, env=env).stdout
    assert where.startswith(str(site))  # the wheel's copy ran, not the checkout's
    lazy = subprocess.run([sys.executable, "-c", "from visilab.localization import FabMap"], capture_output=True,
                          text=True, cwd=outside, env=env)
    assert lazy.returncode == 0, lazy.stderr  # the public names come from __init__.pyi, so the wheel ships it
    lessons = subprocess.run([sys.executable, "-m", "visilab", "lessons", "--names"], capture_output=True, text=True,
                             cwd=outside, env=env)
    assert lessons.returncode == 0 and "zpass-eye-inside" in lessons.stdout.split(), lessons.stderr
