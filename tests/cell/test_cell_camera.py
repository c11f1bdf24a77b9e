"""Overhead camera: intrinsics, metric depth, pixel <-> world, segmentation."""
import math

import numpy as np
import pybullet as p
import pytest

from demo.cell.camera import CameraConfig, OverheadCamera
from demo.cell.world import World, WorldConfig

BOX_CENTER = np.array([1.45, -0.15, 0.30])  # in clear view, beside where the user stands
BOX_HALF = np.array([0.10, 0.08, 0.06])


@pytest.fixture(scope="module")
def world():
    w = World(WorldConfig(recolour_pads=False))
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=BOX_HALF.tolist(), physicsClientId=w.client)
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=BOX_HALF.tolist(), rgbaColor=[0, 0.8, 0, 1],
                              physicsClientId=w.client)
    w.box_id = p.createMultiBody(0.0, col, vis, BOX_CENTER.tolist(), physicsClientId=w.client)
    w.frame = w.camera.render(w.t)
    yield w
    w.close()


def test_frame_layout_and_field_of_view(world):
    f = world.frame
    assert f.rgb.shape == (240, 424, 3) and f.rgb.dtype == np.uint8
    assert f.depth_m.shape == (240, 424) and f.depth_m.dtype == np.float32
    assert f.seg_body.shape == f.seg_link.shape == (240, 424)
    fx, fy = world.camera.K[0, 0], world.camera.K[1, 1]
    # the D435's 424 x 240 mode: its full 69 x 42 degrees
    assert math.degrees(2 * math.atan(120 / fy)) == pytest.approx(42.0)
    assert math.degrees(2 * math.atan(212 / fx)) == pytest.approx(69.0, abs=1.0)
    # 16:9 keeps the D435's 69 x 42 degrees.
    wide = CameraConfig(width_px=1280, height_px=720)
    assert math.degrees(2 * math.atan(640 / ((360) / math.tan(math.radians(wide.fov_y_deg / 2))))) == \
        pytest.approx(69.0, abs=0.5)
    with pytest.raises(ValueError):
        CameraConfig(width_px=1920, height_px=1080)


def test_segmentation_sees_robot_workpiece_and_user_side(world):
    ids = set(np.unique(world.frame.seg_body).tolist())
    assert world.robot.body_id in ids
    assert world.bodies.workpiece in ids and world.box_id in ids
    robot_links = set(np.unique(world.frame.seg_link[world.frame.seg_body == world.robot.body_id]).tolist())
    assert world.robot.link_index("right_tool") in robot_links


def test_deprojected_box_top_is_within_1cm(world):
    # At 640 x 480 a pixel spans ~3 mm on the box. The pixel where the top face's centre should
    # appear, deprojected with its rendered depth, lands where that pixel's ray meets the face.
    camera = OverheadCamera(world.client, CameraConfig(width_px=640, height_px=480))
    frame = camera.render()
    top = BOX_CENTER + np.array([0, 0, BOX_HALF[2]])
    uv = np.rint(camera.project(top[None])[0][0])
    col, row = int(uv[0]), int(uv[1])
    assert frame.seg_body[row, col] == world.box_id  # the top is where K and the pose say
    estimate = camera.deproject(uv[None], frame.depth_m[row, col][None])[0]
    origin = camera.T_world_camera[:3, 3]
    along = camera.deproject(uv[None], np.array([1.0]))[0] - origin  # the pixel's ray, depth 1 m
    truth = origin + along * (top[2] - origin[2]) / along[2]
    assert abs(truth[0] - top[0]) < BOX_HALF[0] and abs(truth[1] - top[1]) < BOX_HALF[1]
    assert np.linalg.norm(estimate - truth) < 0.01


def test_every_box_pixel_deprojects_onto_the_box_surface(world):
    rows, cols = np.nonzero(world.frame.seg_body == world.box_id)
    assert len(rows) > 100
    pts = world.camera.deproject(np.column_stack([cols, rows]).astype(float),
                                 world.frame.depth_m[rows, cols])
    # Distance to the box surface: zero on a face, positive outside.
    q = np.abs(pts - BOX_CENTER) - BOX_HALF
    outside = np.linalg.norm(np.maximum(q, 0), axis=1)
    inside = np.minimum(q.max(axis=1), 0)
    assert np.percentile(np.abs(outside + inside), 95) < 0.002


def test_project_deproject_round_trip(world):
    rng = np.random.default_rng(0)
    pts = np.array([1.2, -0.5, 1.0]) + rng.uniform(-0.4, 0.4, size=(50, 3))
    uv, depth = world.camera.project(pts)
    assert np.all(depth > 0)
    back = world.camera.deproject(uv, depth)
    assert np.allclose(back, pts, atol=1e-9)
    # And the other way: pixels and depths survive a world round trip.
    uv2, depth2 = world.camera.project(world.camera.deproject(uv, depth))
    assert np.allclose(uv2, uv, atol=1e-6) and np.allclose(depth2, depth, atol=1e-9)


def test_points_behind_the_camera_have_no_pixel(world):
    behind = world.camera.T_world_camera[:3, 3] - world.camera.T_world_camera[:3, 2]
    uv, depth = world.camera.project(behind[None])
    assert depth[0] < 0 and np.all(np.isnan(uv))


def test_egl_matches_tinyrenderer_or_refuses_loudly(world):
    try:
        egl_world = World(WorldConfig(use_egl=True, recolour_pads=False))
    except RuntimeError as exc:
        pytest.skip(f"EGL renderer not available here: {exc}")
    with egl_world:
        egl = egl_world.camera.render()
        assert np.any(egl.seg_body == egl_world.robot.body_id)
        assert (egl.seg_body == world.frame.seg_body)[world.frame.seg_body != world.box_id].mean() > 0.95
        rows, cols = np.nonzero(egl.seg_body == egl_world.bodies.floor)
        floor = egl_world.camera.deproject(np.column_stack([cols, rows]).astype(float),
                                           egl.depth_m[rows, cols])
        assert abs(np.median(floor[:, 2])) < 0.01  # metric depth, right intrinsics


def test_egl_plugin_refuses_to_load_after_bodies_exist(world):
    from demo.cell.camera import load_egl_plugin

    with pytest.raises(RuntimeError, match="before any body"):
        load_egl_plugin(world.client)


def test_colour_only_render_matches_the_full_render(world):
    frame = world.camera.render(world.t)
    rgb = world.camera.render_rgb()
    assert rgb.shape == frame.rgb.shape and rgb.dtype == np.uint8
    assert np.array_equal(rgb, frame.rgb)
