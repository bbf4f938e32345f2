"""Per-occluder decisions of the ``auto`` technique.

z-pass is right unless some of the near plane lies in the occluder's shadow: the
eye (and the near-plane rectangle in front of it) would then start inside the
volume and the counts would be off by one. The near plane is in the shadow only if
the occluder meets the convex hull of the light and the near-plane rectangle (the
"near-clip volume" of Everitt and Kilgard). Testing the occluder's bounding sphere
against that hull is conservative: it may choose z-fail needlessly, never z-pass
wrongly.
"""
from __future__ import annotations

import numpy as np


def near_plane_corners(view: np.ndarray, fov_y: float, aspect: float, near: float) -> np.ndarray:
    """World positions of the near-plane rectangle's corners, shape (4, 3), in order."""
    half_h = near * np.tan(np.radians(fov_y) / 2)
    half_w = half_h * aspect
    camera_space = np.array([[-half_w, -half_h, -near, 1], [half_w, -half_h, -near, 1],
                             [half_w, half_h, -near, 1], [-half_w, half_h, -near, 1]])
    return (np.linalg.inv(view) @ camera_space.T).T[:, :3]


def near_clip_volume_planes(corners: np.ndarray, light: np.ndarray) -> np.ndarray | None:
    """Planes ``(n, d)`` bounding conv(light, corners), inside where ``n.p + d >= 0``.

    Returns None when the light lies (almost) in the near plane, where the hull is
    flat and the test meaningless.
    """
    centroid = (corners.sum(axis=0) + light) / 5
    planes = []
    faces = [(light, corners[i], corners[(i + 1) % 4]) for i in range(4)] + [tuple(corners[:3])]
    for p0, p1, p2 in faces:
        normal = np.cross(p1 - p0, p2 - p0)
        length = np.linalg.norm(normal)
        if length < 1e-12:
            return None
        normal /= length
        d = -normal @ p0
        if normal @ centroid + d < 0:
            normal, d = -normal, -d
        planes.append(np.r_[normal, d])
    planes = np.array(planes)
    if abs(planes[4, :3] @ light + planes[4, 3]) < 1e-6:
        return None
    return planes


def needs_zfail(centre: np.ndarray, radius: float, planes: np.ndarray | None) -> bool:
    """True when the sphere may meet the near-clip volume (or the test cannot tell)."""
    if planes is None:
        return True
    return bool(np.all(planes[:, :3] @ centre + planes[:, 3] >= -radius))
