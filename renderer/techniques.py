"""The two ways the lab makes shadows, each preparing its frame and drawing its passes.

A technique builds what its frame needs (``build``: CPU work, timed as the frame's
build; ``prepare``: buffers and uniforms), names the frame's passes, and offers a
drawer per kind of pass it draws (``drawers``, looked up by ``Pass.draws``, as pygfx
looks up a render function by the kind of object). ``ShadowRenderer`` looks the
technique up by its name (``technique_for``) and each pass's drawer by ``Pass.draws``:
its ``render`` never branches on the technique or on what a pass draws.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import moderngl
import numpy as np

from . import cube_faces, gl_stencil, shaders
from .buffers import BufferPool
from .camera import Camera
from .culling import near_clip_volume_planes, near_plane_corners, needs_zfail
from .options import Overlay, RenderOptions, Technique, VolumeBuilder, gets_caps
from .passes import Draws, Pass, Shading, frame_passes
from .scene import SceneState
from .scene_buffer import LAYOUT, POSITION_ONLY, SceneBuffer, SceneDraw, draw_scene
from .scissor import scissor_rect, swept_region_points
from .shadow_map import ShadowMap
from .shadow_volume import NEAR_CAP_OFFSET, ShadowVolume, adjacency_indices

VOLUME_FRONT = (1.0, 0.75, 0.2, 0.16)
VOLUME_BACK = (0.25, 0.55, 1.0, 0.16)
UNSEEN = (0.0, 0.0, 0.0, 0.0)  # the counting passes write no colour


@dataclass
class FrameWork:
    """What one frame's drawers share: the scene, the eye, the options and what was built."""

    state: SceneState
    camera: Camera
    options: RenderOptions
    view_proj: np.ndarray  # (4, 4) float32
    methods: dict[str, Technique]  # occluder name -> z-pass / z-fail; empty without volumes
    scene: moderngl.VertexArray | None = None  # the scene's shapes, each drawn by one of scene_draws
    scene_draws: list[SceneDraw] = field(default_factory=list)  # one a caster, then the room
    volumes: list[ShadowVolume] = field(default_factory=list)  # built on the CPU, one an occluder
    volume_primitives: int = 0  # triangles the geometry shader made this frame
    size: tuple[int, int] = (0, 0)  # the frame's pixels
    scissors: list | None = None  # per occluder, the rectangle its volume is counted in (None: everywhere)


class VolumeCounts(NamedTuple):
    """The volume work of a frame, for its stats."""

    silhouette_edges: int
    volume_triangles: int


class DrawRange(NamedTuple):
    """Indices ``first .. first + count`` of an index buffer: one occluder's part."""

    first: int
    count: int


def choose_methods(technique: str, state: SceneState, camera: Camera, aspect: float) -> dict[str, Technique]:
    """Counting method per occluder: fixed for zpass/zfail, per occluder for auto.

    auto also takes z-fail for a two-sided shell: z-pass leaves out the near cap,
    which is right only where the cap is hidden inside a solid caster; a shell of no
    thickness shows its back, and the cap (nudged away from the light) lies in front
    of it."""
    if technique in (Technique.ZPASS, Technique.ZFAIL):
        return {o.name: Technique(technique) for o in state.occluders}
    if technique in (Technique.NONE, Technique.SHADOWMAP):
        return {}
    corners = near_plane_corners(camera.view(), camera.fov_y, aspect, camera.near)
    planes = near_clip_volume_planes(corners, state.light)
    return {o.name: Technique.ZFAIL if o.shell or needs_zfail(o.centre, o.bounding_radius, planes) else Technique.ZPASS
            for o in state.occluders}


def map_front_faces_only(state: SceneState) -> bool:
    """Whether the shadow map may cull back faces (``passes.shadow_map_passes``): every
    caster closed (a two-sided shell is) and the light outside each one's bounding sphere."""
    return all(o.connectivity.closed and np.linalg.norm(state.light - o.centre) > o.bounding_radius
               for o in state.occluders)


def set_flat(program: moderngl.Program, depth_bias: float, front, back=None) -> None:
    """The flat program's colour per face orientation and its depth offset."""
    program["u_depth_bias"].value = depth_bias
    program["u_front_color"].value = front
    program["u_back_color"].value = back or front


def volume_scissors(state: SceneState, camera: Camera, view_proj: np.ndarray, size: tuple[int, int],
                    depth_clamp: bool = False) -> list[tuple[int, int, int, int]]:
    """Per occluder, the window rectangle where its volume can change a count (``renderer.scissor``)."""
    lower, upper = state.room.positions.min(axis=0), state.room.positions.max(axis=0)  # the casters are inside
    near = 1e-4 if depth_clamp else camera.near  # depth clamp rasterises what lies before the near plane too
    return [scissor_rect(swept_region_points(state.light, *o.bounds(), lower, upper), view_proj, size, near)
            for o in state.occluders]


def build_volumes(state: SceneState, methods: dict, caps: bool) -> list[ShadowVolume]:
    """Every occluder's volume in numpy, capped where its method needs caps."""
    return [o.shadow_volume(state.light, caps=gets_caps(methods[o.name], caps)) for o in state.occluders]


# -- who builds the volumes ----------------------------------------------------------------
class CpuVolumes:
    """Volumes extruded by numpy each frame and drawn from a pooled buffer."""

    def __init__(self, pool: BufferPool, flat_program: moderngl.Program):
        self.pool = pool
        self.program = flat_program
        self._array: moderngl.VertexArray | None = None
        self._ranges: list[DrawRange] = []

    def build(self, work: FrameWork) -> None:
        work.volumes = build_volumes(work.state, work.methods, work.options.caps)

    def prepare(self, work: FrameWork) -> None:
        self.upload(work.volumes)

    def upload(self, volumes: list[ShadowVolume]) -> None:
        """Put ``volumes`` in one buffer, each occluder's triangles one range of its index."""
        vertices, indices, self._ranges, base, first = [], [], [], 0, 0
        for volume in volumes:
            vertices.append(volume.vertices)
            indices.append(volume.triangles.reshape(-1) + base)
            self._ranges.append(DrawRange(first, 3 * len(volume.triangles)))
            base += len(volume.vertices)
            first += 3 * len(volume.triangles)
        self._array = self.pool.upload("volumes", np.concatenate(vertices), self.program, "4f", ("in_position",),
                                       np.concatenate(indices))

    def count(self, work: FrameWork, method: Technique) -> None:
        """Draw the volumes of the occluders counted by ``method`` (each as it was built, caps or not)."""
        set_flat(self.program, 0.0, UNSEEN)
        for i, ((first, count), occluder) in enumerate(zip(self._ranges, work.state.occluders)):
            if work.methods[occluder.name] == method:
                gl_stencil.scissor(work.scissors[i] if work.scissors else None)
                self._array.render(moderngl.TRIANGLES, vertices=count, first=first)
        gl_stencil.scissor(None)

    def overlay(self, work: FrameWork) -> None:
        set_flat(self.program, 0.0, VOLUME_FRONT, VOLUME_BACK)
        self._array.render(moderngl.TRIANGLES, vertices=sum(r.count for r in self._ranges))

    def counts(self, work: FrameWork) -> VolumeCounts:
        return VolumeCounts(sum(len(v.silhouette) for v in work.volumes), sum(len(v.triangles) for v in work.volumes))


class AdjacencyIndex(NamedTuple):
    """The casters' ``TRIANGLES_ADJACENCY`` index over the scene buffer, for one upload of its shapes."""

    upload: int  # the scene buffer's ``uploads`` it was made for
    buffer: moderngl.Buffer
    ranges: dict[int, DrawRange]  # id of a shape -> its part of the index


class GpuVolumes:
    """Volumes extruded by a geometry shader from the scene's own vertices: no CPU work a frame.

    The adjacency index depends on the shapes' topology only, so it is made once for each
    distinct shape and kept until the scene buffer uploads other shapes; a frame sends each
    caster's model matrix.
    """

    def __init__(self, ctx: moderngl.Context, pool: BufferPool, scene_buffer: SceneBuffer):
        self.ctx = ctx
        self.pool = pool
        self.scene_buffer = scene_buffer
        self.program = shaders.volume_program(ctx)
        self._primitives = ctx.query(primitives=True)
        self._adjacency: AdjacencyIndex | None = None
        self._array: moderngl.VertexArray | None = None
        self._models: list[bytes] = []

    def build(self, work: FrameWork) -> None:
        """Nothing: the GPU builds the volumes as it draws them."""

    def prepare(self, work: FrameWork) -> None:
        self.bind(work.state, work.scene_draws)
        self.program["u_view_proj"].write(work.view_proj.T.copy())
        self.program["u_light"].value = tuple(work.state.light)
        self.program["u_offset"].value = NEAR_CAP_OFFSET

    def bind(self, state: SceneState, scene_draws: list[SceneDraw]) -> None:
        """Make the vertex array over the scene's buffer (uploaded already) and the adjacency index."""
        upload = self.scene_buffer.uploads
        if self._adjacency is None or self._adjacency.upload != upload:
            if self._adjacency is not None:
                self._adjacency.buffer.release()
            shapes = {id(o.shape): o for o in state.occluders}  # each shape once
            indices, ranges, first = [], {}, 0
            for shape_id, occluder in shapes.items():
                index = adjacency_indices(occluder.shape.triangles, occluder.connectivity).reshape(-1)
                indices.append((index + self.scene_buffer.bases[shape_id]).astype(np.uint32))
                ranges[shape_id] = DrawRange(first, len(index))
                first += len(index)
            self._adjacency = AdjacencyIndex(upload, self.ctx.buffer(np.concatenate(indices)), ranges)
        self._models = [draw.model for draw in scene_draws[:len(state.occluders)]]
        self._array = self.pool.view("scene", self.program, POSITION_ONLY, ("in_position",), index=self._adjacency.buffer)

    def draw(self, state: SceneState, methods: dict, caps: bool, front, back=None, wanted: Technique | None = None,
             scissors: list | None = None) -> None:
        """Build and draw the volumes of the occluders counted by ``wanted`` (all if None),
        each in its scissor rectangle if given."""
        self.program["u_front_color"].value = front
        self.program["u_back_color"].value = back or front
        for i, (occluder, model) in enumerate(zip(state.occluders, self._models)):
            method = methods[occluder.name]
            if wanted is None or method == wanted:
                first, count = self._adjacency.ranges[id(occluder.shape)]
                self.program["u_caps"].value = int(gets_caps(method, caps))
                self.program["u_model"].write(model)
                gl_stencil.scissor(scissors[i] if scissors else None)
                self._array.render(moderngl.TRIANGLES_ADJACENCY, vertices=count, first=first)
        gl_stencil.scissor(None)

    def count(self, work: FrameWork, method: Technique) -> None:
        with self._primitives:
            self.draw(work.state, work.methods, work.options.caps, UNSEEN, wanted=method, scissors=work.scissors)
        work.volume_primitives += self._primitives.primitives

    def overlay(self, work: FrameWork) -> None:
        self.draw(work.state, work.methods, work.options.caps, VOLUME_FRONT, VOLUME_BACK)

    def counts(self, work: FrameWork) -> VolumeCounts:
        # Every triangle of a capped mesh is a cap, near or far, so the rest of what the
        # GPU made are sides, two a silhouette edge.
        caps = sum(o.shape.triangle_count for o in work.state.occluders
                   if gets_caps(work.methods[o.name], work.options.caps))
        return VolumeCounts((work.volume_primitives - caps) // 2, work.volume_primitives)

    def release(self) -> None:
        if self._adjacency is not None:
            self._adjacency.buffer.release()
        self.program.release()


class NoVolumes:
    """The builder of a frame without volumes (technique none)."""

    def build(self, work: FrameWork) -> None:
        pass

    def prepare(self, work: FrameWork) -> None:
        pass

    def counts(self, work: FrameWork) -> VolumeCounts:
        return VolumeCounts(0, 0)


# -- the techniques ------------------------------------------------------------------------
class VolumeTechnique:
    """Stencil shadow volumes (and technique none, which is their frame without volumes):
    ambient pass, the volumes counted into the stencil, the lit pass where the count is 0."""

    def __init__(self, ctx: moderngl.Context, pool: BufferPool, scene_buffer: SceneBuffer,
                 flat_program: moderngl.Program):
        self.scene_program = scene_buffer.program
        self.builders = {VolumeBuilder.CPU: CpuVolumes(pool, flat_program),
                         VolumeBuilder.GPU: GpuVolumes(ctx, pool, scene_buffer)}
        self._none = NoVolumes()
        self.drawers = {Draws.SCENE: self._draw_scene, Draws.VOLUMES: self._count, Draws.VOLUME_OVERLAY: self._overlay}

    def _builder(self, work: FrameWork):
        return self.builders[work.options.volumes] if work.methods else self._none

    def build(self, work: FrameWork) -> None:
        self._builder(work).build(work)

    def passes(self, work: FrameWork) -> list[Pass]:
        options = work.options
        return frame_passes(options.technique, set(work.methods.values()), options.overlays, options.depth_clamp)

    def prepare(self, work: FrameWork) -> None:
        self._builder(work).prepare(work)
        if work.methods and work.options.scissor:
            work.scissors = volume_scissors(work.state, work.camera, work.view_proj, work.size, work.options.depth_clamp)

    def _draw_scene(self, state_pass: Pass, work: FrameWork) -> None:
        self.scene_program["u_ambient_only"].value = int(state_pass.shading == Shading.AMBIENT)
        draw_scene(work.scene, self.scene_program, work.scene_draws)

    def _count(self, state_pass: Pass, work: FrameWork) -> None:
        self._builder(work).count(work, state_pass.method)

    def _overlay(self, state_pass: Pass, work: FrameWork) -> None:
        self._builder(work).overlay(work)

    def read_color(self, target: gl_stencil.StencilFramebuffer) -> tuple[np.ndarray, None]:
        """The colour, top row first; the shadow is the stencil's, read with it."""
        return np.flipud(target.read_color()), None

    def shadow_map_image(self, work: FrameWork) -> None:
        return None

    def counts(self, work: FrameWork) -> VolumeCounts:
        return self._builder(work).counts(work)

    def release(self) -> None:
        self.builders[VolumeBuilder.GPU].release()


class FaceMatrices(NamedTuple):
    """The shadow map's six view-projections and their frustum planes, for one light and size."""

    light: tuple
    size: int
    view_proj: np.ndarray  # (6, 4, 4)
    planes: np.ndarray  # (6, 6, 4)


class ShadowMapTechnique:
    """A point light's cube shadow map: six depth-only faces from the light, then the eye's
    lit pass scaled by the share of PCF taps the map lights."""

    def __init__(self, ctx: moderngl.Context, pool: BufferPool):
        self.ctx = ctx
        self.pool = pool
        self.map: ShadowMap | None = None  # made on first use
        self.programs = shaders.ShadowMapPrograms(ctx)
        self._faces: FaceMatrices | None = None  # the light rarely moves
        self._face_draws: list[list[SceneDraw]] = []
        self.drawers = {Draws.SHADOW_MAP_FACE: self._draw_face, Draws.SCENE: self._draw_lit}

    def build(self, work: FrameWork) -> None:
        """Nothing on the CPU: the map is drawn by the GPU."""

    def passes(self, work: FrameWork) -> list[Pass]:
        options = work.options
        return frame_passes(options.technique, set(), options.overlays, options.depth_clamp, map_room=options.map_room,
                            map_front_faces_only=map_front_faces_only(work.state))

    def prepare(self, work: FrameWork) -> None:
        """Make (or resize) the map, set the lookup's uniforms, clear the map, and choose
        what each face draws."""
        state, options = work.state, work.options
        if self.map is None:
            self.map = ShadowMap(self.ctx, options.shadowmap_size)
        self.map.resize(options.shadowmap_size)
        size = self.map.size
        if self._faces is None or (self._faces.light, self._faces.size) != (tuple(state.light), size):
            matrices = cube_faces.face_view_projections(state.light, size)
            self._faces = FaceMatrices(tuple(state.light), size, matrices, cube_faces.frustum_planes(matrices))
        # The slope bias counts texels (a texel spans 2 / inner texels at unit distance),
        # more of them for a wider PCF kernel.
        slope_scale = options.slope_bias * 2.0 / (size - 2 * cube_faces.border_texels(size)) * ((options.pcf + 1) // 2)
        program = self.programs.get(options.pcf, options.shadowmap_size)
        uniforms = {"u_light": tuple(state.light), "u_map": 0, "u_focal": cube_faces.focal(size), "u_map_size": size,
                    "u_bias": options.bias, "u_slope_scale": slope_scale}
        for name, value in uniforms.items():
            if name in program:  # a kernel's program may not use them all
                program[name].value = value
        self.map.clear()
        self._face_draws = self.face_draws(state, work.scene_draws, self._faces.planes, options.map_room)

    @staticmethod
    def face_draws(state: SceneState, scene_draws: list[SceneDraw], face_planes: np.ndarray,
                   map_room: bool) -> list[list[SceneDraw]]:
        """Per face, the scene's draws to make into its tile: the room if asked, and each
        caster whose bounding sphere reaches the face's view (a caster beside the light is
        in one to three faces of six)."""
        count = len(state.occluders)
        casters, room = scene_draws[:count], (scene_draws[count:] if map_room else [])
        seen = cube_faces.faces_seeing_spheres(face_planes, np.array([o.centre for o in state.occluders]),
                                               np.array([o.bounding_radius for o in state.occluders]))
        return [room + [draw for draw, visible in zip(casters, seen[face]) if visible] for face in range(len(face_planes))]

    def _draw_face(self, state_pass: Pass, work: FrameWork) -> None:
        self.map.select_face(state_pass.face, self._faces.view_proj)
        gl_stencil.apply(self.ctx, self.map.fbo, state_pass)
        depth_only = self.pool.view("scene", self.map.program, POSITION_ONLY, ("in_position",))
        draw_scene(depth_only, self.map.program, self._face_draws[state_pass.face])

    def _draw_lit(self, state_pass: Pass, work: FrameWork) -> None:
        program = self.programs.get(work.options.pcf, work.options.shadowmap_size)
        program["u_view_proj"].write(work.view_proj.T.copy())
        program["u_eye"].value = tuple(work.camera.eye)
        self.map.bind(work.options.pcf, 0)
        draw_scene(self.pool.view("scene", program, LAYOUT, ("in_position", "in_normal")), program, work.scene_draws)
        self.map.unbind(0)

    def read_color(self, target: gl_stencil.StencilFramebuffer) -> tuple[np.ndarray, np.ndarray]:
        """The colour and, from its alpha, the share of light the map let through (255 lit)."""
        rgba = np.flipud(target.read_rgba())
        return np.ascontiguousarray(rgba[..., :3]), np.ascontiguousarray(rgba[..., 3])

    def shadow_map_image(self, work: FrameWork) -> np.ndarray | None:
        """The map as an unfolded cube of distances, when the overlay asks for it."""
        if Overlay.SHADOWMAP not in work.options.overlays:
            return None
        return cube_faces.unfold_cross(self.map.read(), self.map.size)

    def counts(self, work: FrameWork) -> VolumeCounts:
        return VolumeCounts(0, 0)

    def release(self) -> None:
        self.programs.release()
        if self.map is not None:
            self.map.release()
