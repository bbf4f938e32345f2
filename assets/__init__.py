"""Data files shipped with visilab: GLSL shaders and meshes."""
from importlib import resources


def read_text(relative_path: str) -> str:
    """Return the text of an asset, e.g. ``read_text("shaders/scene.vert.glsl")``."""
    return resources.files(__name__).joinpath(relative_path).read_text(encoding="utf-8")


def path(relative_path: str):
    """Return a traversable path to an asset file."""
    return resources.files(__name__).joinpath(relative_path)
