"""The ground truth for shadows, on the CPU: is the light visible from a point?

Used to check the stencil result of a frame: unproject each pixel to the surface
point it shows, cast a ray from there to the light, and test it against every
occluder triangle (Moller-Trumbore, vectorised over points and triangles).
"""
from __future__ import annotations

import numpy as np


def unproject(depth: np.ndarray, view: np.ndarray, proj: np.ndarray) -> np.ndarray:
    """World positions of the pixel centres, shape (H, W, 3); ``depth`` is top row first."""
    height, width = depth.shape
    rows, cols = np.mgrid[0:height, 0:width]
    ndc = np.stack([
        2 * (cols + 0.5) / width - 1,
        2 * (height - rows - 0.5) / height - 1,  # GL's window y runs upwards
        2 * depth.astype(np.float64) - 1,
        np.ones((height, width)),
    ], axis=-1)
    world = ndc @ np.linalg.inv(proj @ view).T
    return world[..., :3] / world[..., 3:]


def shadowed(points: np.ndarray, light: np.ndarray, triangles: np.ndarray,
             min_distance: float = 0.01, chunk: int = 64, block: int = 64) -> np.ndarray:
    """True where the segment from a point to the light crosses an occluder triangle.

    points : ndarray of shape (N, 3)
    light : ndarray of shape (3,)
    triangles : ndarray of shape (M, 3, 3)
    min_distance : hits closer than this to the point (metres) are the point's own
        surface, within the depth buffer's precision, and do not count.

    Triangles are taken in blocks of ``block`` consecutive ones (meshes store
    neighbours together); a block is only tested against a chunk of points when its
    bounding sphere comes near one of their segments.
    """
    points = np.asarray(points, np.float64)
    light = np.asarray(light, np.float64)
    result = np.zeros(len(points), bool)
    if len(triangles) == 0:
        return result
    blocks = [triangles[i:i + block] for i in range(0, len(triangles), block)]
    corners = [b.reshape(-1, 3) for b in blocks]
    centres = np.array([c.mean(axis=0) for c in corners])
    radii = np.array([np.linalg.norm(c - m, axis=1).max() for c, m in zip(corners, centres)])
    for start in range(0, len(points), chunk):
        origin = points[start:start + chunk]
        near = _segments_near_spheres(origin, light, centres, radii).any(axis=0)
        if near.any():
            candidates = np.concatenate([blocks[i] for i in np.flatnonzero(near)])
            result[start:start + chunk] = _segments_hit(origin, light, candidates, min_distance)
    return result


def _segments_near_spheres(origin, light, centres, radii) -> np.ndarray:
    """(n, B) bool: does the segment from each origin to the light pass within each sphere?"""
    direction = light - origin  # (n, 3)
    to_centre = centres[None] - origin[:, None]  # (n, B, 3)
    t = np.clip(np.einsum("nbk,nk->nb", to_centre, direction) / np.einsum("nk,nk->n", direction, direction)[:, None], 0, 1)
    closest = origin[:, None] + t[..., None] * direction[:, None]
    return np.linalg.norm(closest - centres[None], axis=-1) <= radii[None] + 1e-9


def _segments_hit(origin, light, triangles, min_distance) -> np.ndarray:
    """Moller-Trumbore for every (segment, triangle) pair; (n,) bool, any hit."""
    v0 = triangles[:, 0]
    edge1, edge2 = triangles[:, 1] - v0, triangles[:, 2] - v0
    direction = light - origin  # the segment: t in [0, 1]
    length = np.linalg.norm(direction, axis=-1)[:, None]
    p = np.cross(direction[:, None], edge2[None])  # (n, M, 3)
    det = np.einsum("nmk,mk->nm", p, edge1)
    with np.errstate(divide="ignore", invalid="ignore"):
        inverse = 1.0 / det
        s = origin[:, None] - v0[None]
        u = np.einsum("nmk,nmk->nm", s, p) * inverse
        q = np.cross(s, edge1[None])
        v = np.einsum("nk,nmk->nm", direction, q) * inverse
        t = np.einsum("nmk,mk->nm", q, edge2) * inverse
    hit = (np.abs(det) > 1e-15) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t * length > min_distance) & (t < 1)
    return hit.any(axis=1)


def boundary_mask(mask: np.ndarray) -> np.ndarray:
    """Pixels within one pixel (8-neighbourhood) of a change in ``mask``."""
    padded = np.pad(mask, 1, mode="edge")
    height, width = mask.shape
    near = [padded[1 + dy:1 + dy + height, 1 + dx:1 + dx + width] for dy in (-1, 0, 1) for dx in (-1, 0, 1)]
    return np.any([n != mask for n in near], axis=0)
