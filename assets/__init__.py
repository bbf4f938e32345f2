"""Data files shipped with visilab: GLSL shaders and meshes."""
from importlib import resources


def read_text(relative_path: str) -> str:
    """Return the text of an asset, e.g. ``read_text("shaders/scene.vert.glsl")``."""
    return resources.files(__name__).joinpath(relative_path).read_text(encoding="utf-8")


def path(relative_path: str):
    """Return a traversable path to an asset file."""
    return resources.files(__name__).joinpath(relative_path)


def read_shader(name: str) -> str:
    """The GLSL of ``shaders/NAME`` with each ``#include "FILE"`` line replaced by that
    file of the same folder (GLSL has no includes; the lit passes share their lighting)."""
    lines = []
    for line in read_text(f"shaders/{name}").splitlines(keepends=True):
        stripped = line.strip()
        if stripped.startswith("#include"):
            lines.append(read_shader(stripped.split('"')[1]))
        else:
            lines.append(line)
    return "".join(lines)
