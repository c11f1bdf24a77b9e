"""The static layer: rendering what never moves once gives the images a plain render gives."""
from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from demo.cell.camera import CameraConfig, OverheadCamera, look_at
from demo.cell.world import World, WorldConfig


def _layered_frames(camera: OverheadCamera):
    assert camera.static_layer is not None
    return camera.render(), camera.render_rgb()


def _plain_frames(camera: OverheadCamera):
    assert camera.static_layer is None  # a camera whose world never hid a shape: the reference
    return camera.render(), camera.render_rgb()


def _differing_pixels(a: np.ndarray, b: np.ndarray) -> int:
    assert a.shape == b.shape and a.dtype == b.dtype
    return int(np.sum(np.any((a != b).reshape(a.shape[0], a.shape[1], -1), axis=-1)))


def _assert_same(reference, layered, max_pixels: int = 0):
    (frame_a, rgb_a), (frame_b, rgb_b) = reference, layered
    for name in ("rgb", "depth_m", "seg_body", "seg_link"):
        differing = _differing_pixels(getattr(frame_a, name), getattr(frame_b, name))
        assert differing <= max_pixels, f"{name}: {differing} pixels differ"
    assert _differing_pixels(rgb_a, rgb_b) <= max_pixels


@pytest.fixture
def twins():
    """The same cell twice: with the static layer, and without it (never hiding anything)."""
    layered = World(WorldConfig(recolour_pads=True))
    plain = World(WorldConfig(recolour_pads=True, static_layer=False))
    yield layered, plain
    layered.close()
    plain.close()


def _third_person(world: World) -> OverheadCamera:
    eye, target = (0.9, -3.6, 1.45), (0.4, -0.3, 1.62)
    camera = OverheadCamera(world.client, CameraConfig(width_px=640, height_px=480, fov_y_deg=45.0,
                                                       position_m=eye, target_m=target))
    camera.set_pose(look_at(eye, target))
    camera.use_static_layer(world.static_layer)
    return camera


def test_the_layer_holds_the_cell_and_the_robots_fixed_links_but_no_pad(world):
    layer = world.static_layer
    assert world.camera.static_layer is layer
    held = {(b, link) for b, link, _ in layer.static_shapes}
    for body in (world.bodies.floor, world.bodies.table, world.bodies.workpiece):
        assert (body, -1) in held
    robot_links = {link for b, link in held if b == world.robot.body_id}
    assert {world.robot.link_index("pedestal"), world.robot.link_index("torso")} <= robot_links
    assert not robot_links & {int(k) for k in world.skin.link_indices}  # pads change colour
    assert world.robot.link_index("right_tool") not in robot_links  # the arm moves


def test_layered_frames_equal_plain_frames_as_the_arm_moves(twins):
    layered, plain = twins
    cameras = [(layered.camera, plain.camera), (_third_person(layered), _third_person(plain))]
    rng = np.random.default_rng(3)
    for _ in range(4):
        q = layered.ready_q + rng.uniform(-0.3, 0.3, size=layered.ready_q.shape)
        layered.robot.reset_q(q)
        plain.robot.reset_q(q)
        for camera, reference in cameras:
            _assert_same(_plain_frames(reference), _layered_frames(camera))


def test_layered_frames_match_plain_frames_with_the_avatar_in_contact():
    """Through the body collision (the user walks into the arm), beside a twin run drawn
    without the layer. Where two shapes lie at exactly the same depth TinyRenderer's own choice
    can vary between two renders of one scene, so a pixel or two may differ."""
    from demo.case import CaseConfig
    from demo.env import CellEnv
    from demo.recording.case_video import CaseVideo, VideoConfig
    from demo.scenarios import load

    def video(env):  # the video's camera, frames thrown away
        return CaseVideo(env.world, VideoConfig(), lambda rgb: None, env.events)

    runners = [CellEnv(load("body_collision"), CaseConfig(progress=False), video=video) for _ in range(2)]
    layered, plain = runners
    for runner in runners:
        runner.third_person = runner.video.camera
    try:
        assert layered.third_person.static_layer is layered.world.static_layer is not None
        plain.world.camera.use_static_layer(None)
        plain.third_person.use_static_layer(None)
        differing = 0
        for _ in range(12):
            for runner in runners:
                runner.world.step(500)
            assert np.array_equal(layered.world.pois.position("tool_tip"), plain.world.pois.position("tool_tip"))
            reference, frames = _plain_frames(plain.world.camera), _layered_frames(layered.world.camera)
            _assert_same(reference, frames, max_pixels=2)
            differing += _differing_pixels(reference[0].rgb, frames[0].rgb)
            assert np.any(frames[0].seg_body == layered.human.avatar.body_id)
            assert _differing_pixels(plain.third_person.render_rgb(), layered.third_person.render_rgb()) <= 2
        assert differing <= 3
    finally:
        for runner in runners:
            runner.close()


def test_a_touched_pad_is_drawn_in_its_new_colour(twins):
    layered, plain = twins
    before = layered.camera.render()
    for world in twins:
        for row in range(world.skin.link_indices.size):
            world.skin.force_state(row, 1)  # every pad red
    frames = _layered_frames(layered.camera)
    pads = np.isin(frames[0].seg_link, layered.skin.link_indices) & (frames[0].seg_body == layered.robot.body_id)
    assert pads.sum() > 50
    assert np.any(frames[0].rgb[pads] != before.rgb[pads])
    _assert_same(_plain_frames(plain.camera), frames)


def test_colours_of_multi_shape_links_survive_the_hiding(world):
    """The screen and the drill have shapes of several colours: each comes back as it was."""
    world.camera.use_static_layer(None)
    first = world.camera.render()
    world.camera.use_static_layer(world.static_layer)
    for _ in range(3):
        world.camera.render()
    world.static_layer.invalidate()
    world.camera.render()
    world.camera.use_static_layer(None)
    again = world.camera.render()
    assert np.array_equal(first.rgb, again.rgb)


def test_a_moved_static_body_shows_only_after_invalidate(twins):
    layered, plain = twins
    layered.camera.render()  # caches the table where it stands
    for world in twins:
        table = world.bodies.table
        position, orientation = p.getBasePositionAndOrientation(table, physicsClientId=world.client)
        p.resetBasePositionAndOrientation(table, [position[0] + 0.3, position[1], position[2]], orientation,
                                          physicsClientId=world.client)
    reference = _plain_frames(plain.camera)
    stale = _layered_frames(layered.camera)
    assert np.any(reference[0].seg_body != stale[0].seg_body)
    layered.static_layer.invalidate()
    _assert_same(reference, _layered_frames(layered.camera))
    _assert_same(reference, _layered_frames(layered.camera))  # and the colours stay right after


def test_the_layer_can_be_turned_off():
    with World(WorldConfig(static_layer=False)) as world:
        assert world.static_layer is None and world.camera.static_layer is None
        assert np.any(world.camera.render().seg_body == world.bodies.floor)


def test_bad_layers_are_refused(world):
    from demo.cell.static_layer import StaticLayer

    with pytest.raises(ValueError, match="at least one"):
        StaticLayer(world.client, [])
    with pytest.raises(ValueError, match="no visual shape"):
        StaticLayer(world.client, [(world.bodies.floor, 5)])
