import numpy as np
import pytest

from visilab.renderer.transforms import look_at, perspective, rotation, translation


def test_look_at_puts_the_target_straight_ahead():
    view = look_at([1, 2, 5], [1, 2, 0])
    assert np.allclose(view @ [1, 2, 0, 1], [0, 0, -5, 1])
    assert np.allclose(view @ [2, 2, 5, 1], [1, 0, 0, 1])  # +x is to the right


def test_look_at_rejects_a_target_at_the_eye():
    with pytest.raises(ValueError, match="same point"):
        look_at([1, 1, 1], [1, 1, 1])


def test_rotation_is_counter_clockwise_about_its_axis():
    assert np.allclose(rotation([0, 1, 0], np.pi / 2) @ [1, 0, 0, 1], [0, 0, -1, 1])
    assert np.allclose(rotation([0, 0, 1], np.pi / 2) @ [1, 0, 0, 1], [0, 1, 0, 1])
    assert np.allclose(translation([1, 2, 3]) @ [1, 1, 1, 1], [2, 3, 4, 1])


def test_infinite_projection_keeps_points_at_infinity_inside_the_depth_range():
    proj = perspective(60, 4 / 3, 0.1)
    near = proj @ [0, 0, -0.1, 1]
    assert np.isclose(near[2] / near[3], -1, atol=1e-5)
    at_infinity = proj @ [0.3, 0.2, -1, 0]
    assert -1 < at_infinity[2] / at_infinity[3] < 1
    finite = perspective(60, 4 / 3, 0.1, 100.0) @ [0, 0, -100, 1]
    assert np.isclose(finite[2] / finite[3], 1)
