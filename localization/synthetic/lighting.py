"""Diffuse lighting, baked per vertex on the CPU (numpy, no GL).

The model is the rendering lab's Lambert term for point lights: each ceiling light
is a downward-facing panel; a vertex receives
``albedo * (ambient + sum_l I_l * cos(emit) * cos(receive) / (1 + (d / falloff)^2) * visible_l)``
plus what it emits. ``visible_l`` is a hard shadow test of the segment to the light
against the shelf rows, which keeps each aisle lit mostly by its own lights.
Baking once per traversal makes a frame one textured draw call, cheap on llvmpipe.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .layout import Layout, _check, _known
from .mesh import Mesh


@dataclass(frozen=True)
class Lighting:
    """One lighting condition.

    Parameters
    ----------
    name : str
        A label stored in the metadata ("day", "evening").
    intensity : float
        Brightness of each ceiling light that is on.
    colour : (r, g, b)
        Colour of the ceiling lights.
    lights_off : float in [0, 1]
        Fraction of the ceiling lights switched off (chosen from the traversal's seed).
    ambient : float
        Light reaching every surface regardless of direction (bounce light).
    daylight : float
        Brightness of the windows (1 = a bright day).
    daylight_colour : (r, g, b)
    exposure : float
        Multiplies the whole image, as a camera's gain would.
    """

    name: str = "day"
    intensity: float = 1.9
    colour: tuple[float, float, float] = (1.0, 0.97, 0.92)
    lights_off: float = 0.0
    ambient: float = 0.32
    daylight: float = 1.0
    daylight_colour: tuple[float, float, float] = (1.0, 1.0, 1.0)
    exposure: float = 1.0

    def __post_init__(self):
        _check(self.intensity >= 0, f"light intensity must not be negative, got {self.intensity}")
        _check(0.0 <= self.lights_off <= 1.0, f"lights_off must be in [0, 1], got {self.lights_off}")
        _check(self.ambient >= 0 and self.daylight >= 0 and self.exposure > 0,
               "ambient and daylight must not be negative, exposure must be positive")
        object.__setattr__(self, "colour", tuple(float(c) for c in self.colour))
        object.__setattr__(self, "daylight_colour", tuple(float(c) for c in self.daylight_colour))

    def to_dict(self) -> dict:
        d = asdict(self)
        d["colour"], d["daylight_colour"] = list(self.colour), list(self.daylight_colour)
        return d

    @classmethod
    def from_dict(cls, data: dict) -> Lighting:
        return cls(**_known(cls, data))


DAY = Lighting()
EVENING = Lighting(name="evening", intensity=1.6, colour=(1.0, 0.84, 0.64), lights_off=0.3, ambient=0.17,
                   daylight=0.3, daylight_colour=(0.5, 0.58, 0.9), exposure=1.0)


def lights_switched_off(layout: Layout, lighting: Lighting, rng: np.random.Generator) -> list[int]:
    """Indices of the ceiling lights that are off, drawn from ``rng``."""
    count = int(round(lighting.lights_off * len(layout.lights)))
    return sorted(rng.choice(len(layout.lights), size=count, replace=False).tolist()) if count else []


def bake(mesh: Mesh, layout: Layout, lighting: Lighting, off: list[int], falloff: float = 2.0) -> np.ndarray:
    """Per-vertex colour, shape (V, 3) float32: what multiplies the texture."""
    on = np.ones(len(layout.lights), bool)
    on[list(off)] = False
    lights = layout.lights[on]
    pos, nrm = mesh.positions, mesh.normals
    probe = pos + nrm * 0.01  # start the shadow rays just off the surface
    # Ambient, plus bounce light from the lit floor onto what faces down (the ceiling).
    irradiance = lighting.ambient * (1.0 + 1.2 * np.clip(-nrm[:, 2], 0.0, None))
    boxes = np.array([(s.x0, s.y0, 0.0, s.x1, s.y1, layout.params.shelf_height) for s in layout.shelves])
    for light in lights:
        d = light - pos
        dist = np.linalg.norm(d, axis=1)
        ldir = d / np.maximum(dist, 1e-9)[:, None]
        receive = np.clip(np.einsum("ij,ij->i", nrm, ldir), 0.0, None)
        emit = np.clip(ldir[:, 2], 0.0, None)  # the panel faces down: cos of the angle below it
        term = lighting.intensity * emit * receive / (1.0 + (dist / falloff) ** 2)
        lit = term > 1e-4
        if lit.any():
            term[lit] *= _unblocked(probe[lit], light, boxes)
        irradiance += term
    colour = mesh.albedo * irradiance[:, None] * np.asarray(lighting.colour)[None, :] ** 0.5
    # Emitters: light panels glow when on, windows with the daylight.
    emit = mesh.emissive[:, None]
    panel = mesh.light_id >= 0
    glow = np.where(panel, np.where(np.isin(mesh.light_id, np.flatnonzero(on)), 1.0, 0.0), 0.0)
    panel_colour = np.asarray(lighting.colour) * 1.3
    window = (~panel) & (mesh.emissive > 0)
    colour = np.where(panel[:, None], emit * glow[:, None] * panel_colour + emit * (1 - glow[:, None]) * 0.55,
                      colour)
    colour = np.where(window[:, None],
                      colour * 0.25 + emit * lighting.daylight * np.asarray(lighting.daylight_colour), colour)
    return (colour * lighting.exposure).astype(np.float32)


def _unblocked(points: np.ndarray, light: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """1.0 where the segment from each point to ``light`` misses every box, else 0.0 (slab test)."""
    d = light[None, :] - points
    inv = 1.0 / np.where(np.abs(d) < 1e-12, 1e-12, d)
    clear = np.ones(len(points), bool)
    for box in boxes:
        t0 = (box[:3][None, :] - points) * inv
        t1 = (box[3:][None, :] - points) * inv
        near = np.minimum(t0, t1).max(axis=1)
        far = np.maximum(t0, t1).min(axis=1)
        clear &= ~((near <= far) & (far > 0.0) & (near < 1.0))
    return clear.astype(float)
