"""Write the lab's own meshes to assets/meshes/ (run from the repository root).

    .venv/bin/python tools/make_meshes.py

house.obj: the thesis' little house, closed (a box with a gable roof).
knot.obj: a (2, 3) torus knot (a trefoil) tube, closed, 1,920 triangles.
open_box.obj: a box without its lid, open along four edges.
"""
from pathlib import Path

from visilab.renderer.mesh import house, open_box, torus_knot
from visilab.renderer.obj import write_obj

FOLDER = Path(__file__).resolve().parents[1] / "assets" / "meshes"

MESHES = {
    "house.obj": (house(), "The thesis' house: a box with a gable roof. Closed: every edge has two triangles."),
    "knot.obj": (torus_knot(2, 3), "A (2, 3) torus knot tube, closed. Made by renderer.mesh.torus_knot."),
    "open_box.obj": (open_box(), "A box without its lid: four open edges. Shadows need it two-sided; z-fail needs it closed."),
}

if __name__ == "__main__":
    FOLDER.mkdir(exist_ok=True)
    for name, (mesh, comment) in MESHES.items():
        write_obj(FOLDER / name, mesh, f"{comment}\nWritten by tools/make_meshes.py for visilab.")
        print(f"{FOLDER / name}: {len(mesh.positions)} vertices, {mesh.triangle_count} triangles")
