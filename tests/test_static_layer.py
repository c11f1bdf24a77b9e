"""The static layer: rendering what never moves once gives the images a plain render gives."""
from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from demo.camera import CameraConfig, OverheadCamera, look_at
from demo.world import World, WorldConfig


def _plain_and_layered(camera: OverheadCamera):
    layer = camera.static_layer
    layered = camera.render()
    layered_rgb = camera.render_rgb()
    camera.use_static_layer(None)
    try:
        plain = camera.render()
        plain_rgb = camera.render_rgb()
    finally:
        camera.use_static_layer(layer)
    return plain, layered, plain_rgb, layered_rgb


def _assert_same(plain, layered, plain_rgb, layered_rgb, max_pixels: int = 0):
    for name in ("rgb", "depth_m", "seg_body", "seg_link"):
        a, b = getattr(plain, name), getattr(layered, name)
        assert a.shape == b.shape and a.dtype == b.dtype
        differing = int(np.sum(np.any((a != b).reshape(a.shape[0], a.shape[1], -1), axis=-1)))
        assert differing <= max_pixels, f"{name}: {differing} pixels differ"
    assert int(np.sum(np.any(plain_rgb != layered_rgb, axis=-1))) <= max_pixels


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


def test_layered_frames_equal_plain_frames_as_the_arm_moves(world):
    video = _third_person(world)
    rng = np.random.default_rng(3)
    for _ in range(4):
        q = world.ready_q + rng.uniform(-0.3, 0.3, size=world.ready_q.shape)
        world.robot.reset_q(q)
        _assert_same(*_plain_and_layered(world.camera))
        _assert_same(*_plain_and_layered(video))


def test_layered_frames_match_plain_frames_with_the_avatar_in_contact():
    """Through the body collision: the user walks into the arm. Where two shapes lie at exactly
    the same depth TinyRenderer's own choice can vary between two renders of one scene, so a
    pixel or two may differ; everything else is identical."""
    from demo.episode import CaseConfig, CaseRunner
    from demo.scenarios import load

    runner = CaseRunner(load("body_collision"), CaseConfig(progress=False), model=None)
    try:
        world, video = runner.world, runner.third_person
        assert video.static_layer is world.static_layer
        differing = 0
        for _ in range(12):
            world.step(500)
            plain, layered, plain_rgb, layered_rgb = _plain_and_layered(world.camera)
            _assert_same(plain, layered, plain_rgb, layered_rgb, max_pixels=2)
            differing += int(np.sum(np.any(plain.rgb != layered.rgb, axis=-1)))
            assert np.any(layered.seg_body == runner.human.avatar.body_id)
            _, _, plain_rgb, layered_rgb = _plain_and_layered(video)
            assert int(np.sum(np.any(plain_rgb != layered_rgb, axis=-1))) <= 2
        assert differing <= 3
    finally:
        runner.close()


def test_a_touched_pad_is_drawn_in_its_new_colour():
    with World(WorldConfig(recolour_pads=True)) as world:
        before = world.camera.render()
        for row in range(world.skin.link_indices.size):
            world.skin.force_state(row, 1)  # every pad red
        after = world.camera.render()
        pads = np.isin(after.seg_link, world.skin.link_indices) & (after.seg_body == world.robot.body_id)
        assert pads.sum() > 50
        assert np.any(after.rgb[pads] != before.rgb[pads])
        _assert_same(*_plain_and_layered(world.camera))


def test_colours_of_multi_shape_links_survive_the_hiding(world):
    """The screen and the drill have shapes of several colours: each comes back as it was."""
    world.camera.use_static_layer(None)
    first = world.camera.render()
    world.camera.use_static_layer(world.static_layer)
    for _ in range(3):
        world.camera.render()
    world.camera.use_static_layer(None)
    again = world.camera.render()
    assert np.array_equal(first.rgb, again.rgb)


def test_a_moved_static_body_shows_only_after_invalidate(world):
    world.camera.render()  # caches the table where it stands
    table = world.bodies.table
    position, orientation = p.getBasePositionAndOrientation(table, physicsClientId=world.client)
    p.resetBasePositionAndOrientation(table, [position[0] + 0.3, position[1], position[2]], orientation,
                                      physicsClientId=world.client)
    plain, stale, _, _ = _plain_and_layered(world.camera)
    assert np.any(plain.seg_body != stale.seg_body)
    world.static_layer.invalidate()
    _assert_same(*_plain_and_layered(world.camera))


def test_the_layer_can_be_turned_off():
    with World(WorldConfig(static_layer=False)) as world:
        assert world.static_layer is None and world.camera.static_layer is None
        assert np.any(world.camera.render().seg_body == world.bodies.floor)


def test_bad_layers_are_refused(world):
    from demo.static_layer import StaticLayer

    with pytest.raises(ValueError, match="at least one"):
        StaticLayer(world.client, [])
    with pytest.raises(ValueError, match="no visual shape"):
        StaticLayer(world.client, [(world.bodies.floor, 5)])
