"""The scene's geometry on the GPU, uploaded once for its shapes; a frame sends matrices.

The casters' shapes stay in object space (``SceneState``'s occluders share them frame
after frame), so the vertex buffer is written when the shapes change, not every frame:
a frame draws each caster's range of the index with its model matrix and colour. (Four
copies of a million-triangle mesh: one 0.3 s upload instead of 0.8 s every frame.)
"""
from __future__ import annotations

from typing import NamedTuple

import moderngl
import numpy as np

from .buffers import BufferPool
from .scene import SceneState

ROOM_COLOR = (0.78, 0.76, 0.72, 1.0)  # alpha 1: the room shows the checker
LAYOUT = "3f 3f"  # position, normal
POSITION_ONLY = "3f 12x"
IDENTITY = np.eye(4, dtype=np.float32).tobytes()


class SceneDraw(NamedTuple):
    """One draw of the scene: a range of its index, where it is and its colour."""

    first: int
    count: int
    model: bytes  # the 4x4 object -> world matrix, column-major float32 (what GLSL reads)
    color: tuple  # rgba; a = how strongly the room's checker shows


class SceneBuffer:
    """The pool's "scene" buffer: each distinct shape once, then the room."""

    def __init__(self, pool: BufferPool, program: moderngl.Program):
        self.pool = pool
        self.program = program
        self._key: tuple = ()
        self._kept: list = []  # the shapes themselves: while kept, their ids stay unique
        self._ranges: dict[int, tuple[int, int]] = {}  # id of a shape -> (first index, count)
        self.bases: dict[int, int] = {}  # id of a shape -> its first vertex in the buffer
        self.uploads = 0  # how many times the shapes were written: what is built over them follows it
        self.array: moderngl.VertexArray | None = None

    def draws(self, state: SceneState) -> list[SceneDraw]:
        """Upload the scene's shapes if they changed; one draw a caster, then the room's."""
        shapes = [o.shape for o in state.occluders] + [state.room]
        key = tuple(id(shape) for shape in shapes)
        if key != self._key:
            self._upload(list({id(shape): shape for shape in shapes}.values()))
            self._key, self._kept = key, shapes
            self.uploads += 1
        draws = [SceneDraw(*self._ranges[id(o.shape)], np.asarray(o.model, np.float32).T.tobytes(), (*o.color, 0.0))
                 for o in state.occluders]
        return draws + [SceneDraw(*self._ranges[id(state.room)], IDENTITY, ROOM_COLOR)]

    def _upload(self, shapes: list) -> None:
        vertices = np.empty((sum(len(s.positions) for s in shapes), 6), np.float32)
        indices = np.empty(sum(s.triangles.size for s in shapes), np.uint32)
        self._ranges, self.bases, base, first = {}, {}, 0, 0
        for shape in shapes:
            vertices[base:base + len(shape.positions), :3] = shape.positions
            vertices[base:base + len(shape.positions), 3:] = shape.normals
            indices[first:first + shape.triangles.size] = shape.triangles.reshape(-1)
            indices[first:first + shape.triangles.size] += base
            self._ranges[id(shape)] = (first, shape.triangles.size)
            self.bases[id(shape)] = base
            base += len(shape.positions)
            first += shape.triangles.size
        self.array = self.pool.upload("scene", vertices, self.program, LAYOUT, ("in_position", "in_normal"), indices)


def draw_scene(array: moderngl.VertexArray, program: moderngl.Program, draws: list[SceneDraw]) -> None:
    """Draw ``draws`` with ``program`` (its ``u_model``, and its ``u_color`` if it has one)."""
    coloured = "u_color" in program
    for draw in draws:
        program["u_model"].write(draw.model)
        if coloured:
            program["u_color"].value = draw.color
        array.render(moderngl.TRIANGLES, vertices=draw.count, first=draw.first)
