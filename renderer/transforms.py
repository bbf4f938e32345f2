"""4x4 transforms for column vectors (``clip = proj @ view @ [x, y, z, 1]``), float64.

pyrr builds matrices for row vectors; they are transposed here, in one place.
"""
from __future__ import annotations

import numpy as np
import pyrr


def look_at(eye, target, up=(0.0, 1.0, 0.0)) -> np.ndarray:
    """View matrix of a camera at ``eye`` looking at ``target``."""
    eye, target, up = (np.asarray(v, dtype=np.float64) for v in (eye, target, up))
    forward = target - eye
    if np.linalg.norm(forward) < 1e-9:
        raise ValueError("camera and target are at the same point")
    if np.linalg.norm(np.cross(forward, up)) < 1e-9 * np.linalg.norm(forward):
        up = np.array([0.0, 0.0, 1.0])  # looking straight up or down
    return np.asarray(pyrr.matrix44.create_look_at(eye, target, up), dtype=np.float64).T


def rotation(axis, angle: float) -> np.ndarray:
    """Rotation by ``angle`` radians, counter-clockwise about ``axis`` (right-handed).

    Rodrigues' formula by hand: pyrr's argument checking inspects the signature at every
    call, 0.2 ms each, and the scene turns every torus every frame."""
    x, y, z = np.asarray(axis, dtype=np.float64) / np.linalg.norm(axis)
    cross = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    matrix = np.eye(4)
    matrix[:3, :3] += np.sin(angle) * cross + (1 - np.cos(angle)) * (cross @ cross)
    return matrix


def transform_points(model: np.ndarray, points) -> np.ndarray:
    """``points`` (..., 3) moved by the affine 4x4 ``model`` (p' = M @ [p, 1])."""
    return np.asarray(points, dtype=np.float64) @ model[:3, :3].T + model[:3, 3]


def translation(offset) -> np.ndarray:
    matrix = np.eye(4)
    matrix[:3, 3] = offset
    return matrix


def perspective(fov_y_degrees: float, aspect: float, near: float, far: float | None = None, epsilon: float = 2.4e-7) -> np.ndarray:
    """OpenGL perspective projection; ``far=None`` puts the far plane at infinity.

    With an infinite far plane, points at infinity (``w = 0``) land at depth 1; the
    tiny ``epsilon`` (Everitt and Kilgard) pulls them just inside so that rounding
    never clips the shadow volumes' far ends.
    """
    f = 1.0 / np.tan(np.radians(fov_y_degrees) / 2)
    matrix = np.zeros((4, 4))
    matrix[0, 0], matrix[1, 1], matrix[3, 2] = f / aspect, f, -1.0
    if far is None:
        matrix[2, 2], matrix[2, 3] = epsilon - 1.0, (epsilon - 2.0) * near
    else:
        matrix[2, 2], matrix[2, 3] = (far + near) / (near - far), 2 * far * near / (near - far)
    return matrix
