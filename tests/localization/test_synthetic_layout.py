"""The synthetic library's floor plan and route, without GL."""
import numpy as np
import pytest

from visilab.localization.synthetic import LibraryParams, SynthConfig, build_layout, build_scenes, route_polyline
from visilab.localization.synthetic.layout import FIXED_PROPS, MOVABLE_MARKS, move_props
from visilab.localization.synthetic.motion import EVEN, KINDS, MotionParams
from visilab.localization.synthetic.route import CameraParams, points_along, route_length, traversal_poses


def layout_for(seed=0, **params):
    return build_layout(LibraryParams(**params), np.random.default_rng(seed))


def test_same_seed_same_layout_and_other_seed_another():
    a, b, c = layout_for(1), layout_for(1), layout_for(2)
    assert a.bays == b.bays and a.landmarks == b.landmarks and a.props == b.props
    assert (a.bays, a.landmarks, a.props) != (c.bays, c.landmarks, c.props)


def test_aisles_lie_between_shelf_rows_and_every_aisle_has_a_sign():
    layout = layout_for(0, aisles=5)
    assert len(layout.shelves) == 6 and len(layout.aisles) == 5
    for a, aisle in enumerate(layout.aisles):
        assert aisle.x0 == layout.shelves[a].x1 and aisle.x1 == layout.shelves[a + 1].x0
        signs = [m for m in layout.landmarks if m.kind == "sign" and m.texture == f"sign-{a}"]
        assert len(signs) == 2


def test_repetition_controls_how_many_bays_share_the_pool():
    all_pool = layout_for(0, repetition=1.0)
    none_pool = layout_for(0, repetition=0.0)
    assert all(b.texture.startswith("pool-") for b in all_pool.bays)
    assert all(b.texture.startswith("bay-") for b in none_pool.bays)
    # With full repetition every aisle shows the same bay sequence: perceptual aliasing.
    by_aisle = {}
    for b in all_pool.bays:
        aisle = b.row if b.facing > 0 else b.row - 1
        by_aisle.setdefault(aisle, []).append((b.facing, b.index, b.texture))
    sequences = list(by_aisle.values())
    assert all(seq == sequences[0] for seq in sequences)


@pytest.mark.parametrize("bad, message", [
    (dict(aisles=1), "aisles must be at least 2"),
    (dict(repetition=1.5), r"repetition must be in \[0, 1\]"),
    (dict(aisle_width=0.5), "aisle_width must be at least 0.8"),
    (dict(ceiling_height=2.1), "ceiling_height must clear"),
])
def test_bad_library_knobs_are_a_clear_value_error(bad, message):
    with pytest.raises(ValueError, match=message):
        LibraryParams(**bad)


@pytest.mark.parametrize("seed", [0, 7])
def test_poses_of_both_runs_lie_inside_the_aisles_and_corridors(seed):
    config = SynthConfig(seed=seed, frames=400)
    scenes = build_scenes(config)  # no GL: scenes are numpy
    for scene in scenes.values():
        x, y = scene.poses[:, 0], scene.poses[:, 1]
        # Clear of every shelf, prop and wall by 0.3 m, on the walkable floor the layout defines.
        assert scene.layout.is_free(x, y, margin=0.3).all()
        assert np.allclose(scene.poses[:, 2], config.camera.height)
        in_an_aisle = np.zeros(len(x), bool)
        for aisle in scene.layout.aisles:
            in_an_aisle |= aisle.contains(x, y)
        assert in_an_aisle.mean() > 0.5  # most of the route runs down the aisles


def test_is_free_rejects_shelves_walls_and_props():
    layout = layout_for(0)
    shelf = layout.shelves[1]
    assert not layout.is_free(*shelf.centre)
    assert not layout.is_free(-0.1, 1.0)
    assert layout.is_free(layout.aisle_centre_x(0), layout.aisles[0].centre[1], margin=0.5)
    prop = layout.props[0]
    assert not layout.is_free(prop.x, prop.y)


def test_route_visits_every_aisle_and_loops_back_to_aisle_0():
    layout = layout_for(0)
    step = route_length(layout) / 799  # 800 frames evenly along the route
    points, tangents = points_along(route_polyline(layout), np.arange(800) * step)
    for a in range(layout.params.aisles):
        assert (np.abs(points[:, 0] - layout.aisle_centre_x(a)) < 0.01).sum() > 50
    # The last stretch drives aisle 0 again in the same direction as the first.
    # (Up to where the first pass turned into the corridor: the loop ends straight on.)
    first, last = points[:200], points[-60:-15]
    nearest = np.hypot(*(last[:, None, :] - first[None, :, :]).transpose(2, 0, 1)).argmin(axis=1)
    assert np.hypot(*(last - first[nearest]).T).max() < step
    assert np.allclose(tangents[-60:-15], tangents[nearest])
    assert 0.02 < step < 0.1  # frames a few centimetres apart


def test_evenly_timed_frames_are_a_few_centimetres_apart_and_headings_turn_smoothly():
    layout = layout_for(0)
    poses, kinds = traversal_poses(layout, 500, CameraParams(), EVEN)
    assert set(kinds.tolist()) == {KINDS.index("drive")}
    steps = np.hypot(*np.diff(poses[:, :2], axis=0).T)
    assert steps.max() < 0.12 and steps.min() > 0.04
    turn = np.abs((np.diff(poses[:, 3]) + 180) % 360 - 180)
    assert turn.max() < 15.0


def test_query_run_is_offset_sideways_and_in_heading():
    config = SynthConfig(frames=300, motion=EVEN)
    scenes = build_scenes(config)
    m, q = scenes["map"].poses, scenes["query"].poses
    d = np.hypot(*(q[:, None, :2] - m[None, :, :2]).transpose(2, 0, 1)).min(axis=1)
    assert np.median(d) == pytest.approx(config.query.lateral_offset, abs=0.03)
    dh = np.abs((q[:, 3] - m[:, 3] + 180) % 360 - 180)
    assert dh.max() > config.query.heading_offset_deg * 0.8
    # Outside the corners (where half a step already turns the heading) it stays within the amplitude.
    assert np.percentile(dh, 90) < config.query.heading_offset_deg + 0.5


def kinds_of(kinds):
    return np.array(KINDS)[kinds]


@pytest.mark.parametrize("frames", [500, 1000])
def test_robot_stops_creeps_and_turns_on_the_spot(frames):
    motion = MotionParams()
    poses, kinds = traversal_poses(layout_for(0), frames, CameraParams(), motion, np.random.default_rng(1))
    kind = kinds_of(kinds)
    assert len(poses) == frames
    assert (kind == "stop").sum() == round(motion.stop_share * frames)
    steps = np.hypot(*np.diff(poses[:, :2], axis=0).T)
    turn = np.abs((np.diff(poses[:, 3]) + 180) % 360 - 180)
    # Standing still: the very same pose as the frame before (the first of a stop may differ).
    still = (kind[1:] == "stop") & (kind[:-1] == "stop")
    assert still.sum() > 0.8 * (kind == "stop").sum()
    assert np.all(steps[still] == 0) and np.all(turn[still] == 0)
    # Turning on the spot: the position stays, the heading turns at most the turning speed.
    turning = (kind[1:] == "turn") & (kind[:-1] != "drive")
    assert np.all(steps[turning] == 0) and np.all(turn[turning] <= motion.turn_deg_per_frame + 1e-3)
    assert 45 < (kind == "turn").sum() < 60  # 8 corners of 90 degrees, 6 frames each
    # Creeping is several times slower than driving.
    assert np.median(steps[kind[1:] == "slow"]) * 4 < np.median(steps[kind[1:] == "drive"])
    # The whole route is still driven, to its end.
    even, _ = traversal_poses(layout_for(0), frames, CameraParams(), EVEN)
    assert np.allclose(poses[0, :2], even[0, :2]) and np.hypot(*(poses[-1, :2] - even[-1, :2])) < 0.3


def test_robot_timing_follows_the_seed_and_shrinks_for_few_frames():
    layout = layout_for(0)
    a, ka = traversal_poses(layout, 500, CameraParams(), MotionParams(), np.random.default_rng(1))
    b, kb = traversal_poses(layout, 500, CameraParams(), MotionParams(), np.random.default_rng(1))
    c, _ = traversal_poses(layout, 500, CameraParams(), MotionParams(), np.random.default_rng(2))
    assert np.array_equal(a, b) and np.array_equal(ka, kb) and not np.array_equal(a, c)
    # 30 frames cannot hold 8 turns of 6 frames: stops and turns shrink to half of them.
    poses, kinds = traversal_poses(layout, 30, CameraParams(), MotionParams(), np.random.default_rng(1))
    assert len(poses) == 30 and np.isin(kinds_of(kinds), ["stop", "turn"]).sum() <= 15
    with pytest.raises(ValueError, match="stop share"):
        MotionParams(stop_share=0.9)


@pytest.mark.parametrize("seed", range(4))
def test_wall_landmarks_fit_their_wall_and_do_not_overlap(seed):
    layout = layout_for(seed, landmark_density=1.0)
    for wall_normal in ((0.0, 1.0), (0.0, -1.0)):
        marks = sorted((m for m in layout.landmarks if m.normal == wall_normal and m.kind != "endcap"
                        and m.kind != "sign"), key=lambda m: m.centre[0])
        assert marks
        for m in marks:
            assert 0.0 < m.centre[0] - m.width / 2 and m.centre[0] + m.width / 2 < layout.room.x1
        for a in marks:
            for b in marks:
                if a is not b:
                    apart_x = abs(a.centre[0] - b.centre[0]) >= (a.width + b.width) / 2
                    apart_z = abs(a.centre[2] - b.centre[2]) >= (a.height + b.height) / 2
                    assert apart_x or apart_z, (a.name, b.name)


def test_moving_objects_changes_a_few_and_keeps_them_in_the_room():
    layout = layout_for(3, landmark_density=1.0)
    moved, names = move_props(layout, 6, np.random.default_rng(0))
    assert len(names) == 6
    fixed = {p.name for p in layout.props if p.kind in FIXED_PROPS}
    fixed |= {m.name for m in layout.landmarks if m.kind not in MOVABLE_MARKS}
    assert not set(names) & fixed
    before = {o.name: o for o in layout.props + layout.landmarks}
    after = {o.name: o for o in moved.props + moved.landmarks}
    assert all(before[n] != after.get(n) for n in names)
    assert all(before[n] == after[n] for n in before if n not in names)
    for p in moved.props:
        assert layout.room.contains(p.footprint.x0, p.footprint.y0) and layout.room.contains(p.footprint.x1, p.footprint.y1)
    for m in (m for m in moved.landmarks if m.normal[0] == 0.0):  # on the end walls
        assert layout.room.x0 < m.centre[0] - m.width / 2 and m.centre[0] + m.width / 2 < layout.room.x1


def test_default_query_run_moves_the_objects_it_asks_for():
    for seed in range(5):
        scenes = build_scenes(SynthConfig(seed=seed, frames=10), ("query",))
        assert len(scenes["query"].moved) == SynthConfig().query.moved_objects
