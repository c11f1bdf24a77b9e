"""The World: placement, points of interest, hooks, clocks, reset, independent clients."""
import numpy as np
import pybullet as p
import pytest

from demo.cell.robot import BASE_POSITION_M
from demo.cell.workcell import READY_TOOL_TIP_M, WorkcellLayout
from demo.cell.world import World, WorldConfig


def test_robot_stands_on_the_floor_facing_x(world):
    pos, orn = p.getBasePositionAndOrientation(world.robot.body_id, physicsClientId=world.client)
    assert np.allclose(pos, BASE_POSITION_M) and np.allclose(orn, [0, 0, 0, 1])
    assert world.robot.link_index("base") == -1
    assert world.robot.link_position("torso")[2] == pytest.approx(0.924)
    with pytest.raises(KeyError):
        world.robot.link_index("no_such_link")


def test_ready_pose_holds_the_drill_tip_down_above_the_workpiece(world):
    tip = world.pois.position("tool_tip")
    assert np.allclose(tip, READY_TOOL_TIP_M, atol=2e-3)
    _, orn = world.robot.link_pose("right_tool_tip")
    axis = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)[:, 2]
    assert axis[2] < -0.999  # pointing down
    wp = WorkcellLayout().workpiece
    assert abs(tip[0] - wp.center[0]) < wp.size[0] / 2 and abs(tip[1] - wp.center[1]) < wp.size[1] / 2
    assert 0.10 <= tip[2] - world.pois.position("workpiece")[2] <= 0.15


def test_builtin_pois_and_registration(world):
    assert {"tool_tip", "screen", "workpiece"} <= set(world.pois.names())
    assert world.pois.position("screen")[2] == pytest.approx(0.924 + 0.686, abs=1e-3)
    world.pois.register("elbow", lambda: world.robot.link_position("right_lower_elbow"))
    start = world.pois.position("tool_tip")
    world.controller.set_mode("compliant")
    world.add_pre_step_hook(lambda w: w.apply_external_force(
        "right_tool_tip", [30, 0, 0], w.pois.position("tool_tip")))
    world.step(200)
    assert np.linalg.norm(world.pois.position("tool_tip") - start) > 0.01  # tracks every step
    assert world.pois.position("elbow").shape == (3,)
    with pytest.raises(KeyError):
        world.pois.position("nowhere")


def test_hooks_run_before_every_step_with_the_time_before_it(world):
    seen = []
    world.add_pre_step_hook(lambda w: seen.append(w.t))
    world.step(3)
    assert seen == pytest.approx([0.0, 0.001, 0.002])
    assert world.t == pytest.approx(0.003) and world.dt == pytest.approx(0.001)


def test_reset_returns_to_the_ready_pose_and_clears_records(world):
    world.controller.set_mode("compliant")
    world.add_pre_step_hook(lambda w: w.apply_external_force(
        "right_tool_tip", [0, 0, -30], w.pois.position("tool_tip")))
    world.step(500)
    assert world.tool_contacts
    world.reset()
    assert world.t == 0.0 and world.tool_contacts == []
    assert np.allclose(world.robot.q(), world.ready_q) and world.controller.mode == "stiff"
    assert np.allclose(world.controller.q_desired, world.ready_q)


def test_two_worlds_live_side_by_side():
    with World(WorldConfig(recolour_pads=False)) as a, World(WorldConfig(recolour_pads=False)) as b:
        assert a.client != b.client
        a.controller.set_mode("compliant")
        a.add_pre_step_hook(lambda w: w.apply_external_force(
            "right_tool_tip", [0, 0, -30], w.pois.position("tool_tip")))
        a.step(200)
        b.step(200)
        assert np.linalg.norm(a.pois.position("tool_tip") - b.pois.position("tool_tip")) > 0.01
        assert np.allclose(b.pois.position("tool_tip"), READY_TOOL_TIP_M, atol=2e-3)


def test_bad_configuration_is_refused():
    with pytest.raises(ValueError, match="physics_hz"):
        WorldConfig(physics_hz=0)
    with pytest.raises(ValueError, match="camera size"):
        World(WorldConfig(camera_width=4000))
    with pytest.raises(FileNotFoundError):
        World(WorldConfig(urdf_path="/nonexistent/baxter.urdf"))
