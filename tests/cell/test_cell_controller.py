"""Joint impedance: holding still, stiff vs compliant under a push, bumpless preset switches."""
import numpy as np
import pybullet as p
import pytest

from demo.cell.controller import GAIN_PRESETS, ControllerConfig

PUSH_N = np.array([0.0, 0.0, -30.0])  # down on the drill tip, toward the workpiece


def _push_tip(force):
    def hook(world):
        world.apply_external_force("right_tool_tip", force, world.pois.position("tool_tip"))
    return hook


def _max_tip_excursion(world, seconds: float) -> float:
    start = world.pois.position("tool_tip")
    worst = 0.0
    for _ in range(int(round(seconds / world.dt / 10))):
        world.step(10)
        worst = max(worst, float(np.linalg.norm(world.pois.position("tool_tip") - start)))
    return worst


def test_default_motors_are_off_and_torques_respect_efforts(world):
    world.step(5)
    assert np.all(np.abs(world.controller.last_torque) <= world.robot.effort_limits + 1e-9)
    # Without our torques nothing holds the arms: PyBullet's default velocity motors are off.
    joints = world.robot.actuated_joint_indices
    p.setJointMotorControlArray(world.robot.body_id, joints, p.TORQUE_CONTROL,
                                forces=[0.0] * len(joints), physicsClientId=world.client)
    for _ in range(50):
        p.stepSimulation(physicsClientId=world.client)
    s1 = world.robot.actuated_joint_names.index("right_s1")
    assert abs(world.robot.qd()[s1]) > 0.1


@pytest.mark.parametrize("mode", ["stiff", "compliant"])
def test_tool_tip_drifts_less_than_2mm_in_10s_without_contact(world, mode):
    world.controller.set_mode(mode)
    assert _max_tip_excursion(world, 10.0) < 0.002


def test_stiff_arm_yields_less_than_2cm_to_a_30N_push(world):
    assert world.controller.mode == "stiff"
    world.add_pre_step_hook(_push_tip(PUSH_N))
    assert _max_tip_excursion(world, 1.0) < 0.02


def test_compliant_arm_follows_a_30N_push_more_than_10cm_within_1s(world):
    world.controller.set_mode("compliant")
    world.add_pre_step_hook(_push_tip(PUSH_N))
    assert _max_tip_excursion(world, 1.0) > 0.10
    # Pushed down, the drill ends on the workpiece, and the contact is reported.
    assert world.tool_contacts and world.tool_contacts[-1].t <= world.t
    assert all(c.depth_m >= 0 for c in world.tool_contacts)


def test_switch_resets_q_desired_and_ramps_without_torque_jump(world):
    world.add_pre_step_hook(_push_tip(PUSH_N))
    world.step(300)  # the stiff springs are now loaded by the push
    ctrl = world.controller
    before = ctrl.last_torque.copy()
    spring = -ctrl.kp * (world.robot.q() - ctrl.q_desired)
    assert np.abs(spring).max() > 5.0  # a naive reset of q_d would drop this at once
    ctrl.set_mode("compliant")
    assert np.array_equal(ctrl.q_desired, world.robot.q())
    world.step(1)
    assert np.abs(ctrl.last_torque - before).max() < 0.5
    ramp_steps = int(round(ctrl.config.switch_ramp_s / world.dt))
    worst = 0.0
    for _ in range(ramp_steps + 5):
        prev = ctrl.last_torque.copy()
        world.step(1)
        worst = max(worst, np.abs(ctrl.last_torque - prev).max())
    assert worst < 0.5 * np.abs(spring).max()  # spread over the ramp, not one step
    arm = world.robot.dof_slice("right")
    assert np.allclose(ctrl.kp[arm], GAIN_PRESETS["compliant"].kp)
    assert np.allclose(ctrl.kd[arm], GAIN_PRESETS["compliant"].kd)


def test_same_mode_keeps_q_desired(world):
    world.controller.set_desired(world.ready_q + 0.01)
    world.controller.set_mode("stiff")  # already stiff: no state change
    assert np.allclose(world.controller.q_desired, world.ready_q + 0.01)
    with pytest.raises(ValueError):
        world.controller.set_mode("floppy")
    with pytest.raises(ValueError):
        ControllerConfig(initial_mode="floppy")


def test_the_effort_clip_acts_on_the_impedance_and_not_on_the_gravity_compensation(world):
    ctrl = world.controller
    q, qd = world.robot.joint_states()
    bias = np.full(len(q), 5.0)  # a compensation torque, to be kept whole
    ctrl.set_desired(q + 1.0)  # one radian off with stiff springs: far beyond every effort
    tau = ctrl.torque(q, qd, bias)
    arm = world.robot.dof_slice("right")
    assert np.allclose((tau - bias)[arm], world.robot.effort_limits[arm])  # saturated, positive
    # clipping the sum instead would lose the compensation where the effort is reached
    assert np.all(tau[arm] > world.robot.effort_limits[arm])


def test_a_hard_push_saturates_the_stiff_arm_at_its_efforts_and_never_beyond(world):
    world.add_pre_step_hook(_push_tip(np.array([0.0, 0.0, -400.0])))
    ctrl, robot = world.controller, world.robot
    reached = np.zeros(len(robot.effort_limits), dtype=bool)
    for _ in range(100):
        q, qd = robot.joint_states()
        bias = np.asarray(p.calculateInverseDynamics(robot.body_id, q.tolist(), qd.tolist(), [0.0] * len(q),
                                                     physicsClientId=world.client))
        world.step(1)
        impedance = ctrl.last_torque - bias
        assert np.all(np.abs(impedance) <= robot.effort_limits + 1e-6)
        reached |= np.isclose(np.abs(impedance), robot.effort_limits)
    assert reached[robot.dof_slice("right")].any()  # the clip really acted


def test_stiffening_resets_q_desired_and_ramps_the_gains_up(world):
    ctrl = world.controller
    ctrl.set_mode("compliant")
    world.add_pre_step_hook(_push_tip(PUSH_N))
    world.step(400)  # the soft arm has moved well away from where it started
    assert np.abs(world.robot.q() - ctrl.q_desired).max() > 0.05
    ctrl.set_mode("stiff")
    assert np.array_equal(ctrl.q_desired, world.robot.q())  # hold here, do not yank back
    arm = world.robot.dof_slice("right")
    stiff, soft = np.array(GAIN_PRESETS["stiff"].kp), np.array(GAIN_PRESETS["compliant"].kp)
    world.step(1)
    assert np.all(ctrl.kp[arm] > soft) and np.all(ctrl.kp[arm] < stiff)  # ramping, not jumped
    world.step(int(round(ctrl.config.switch_ramp_s / world.dt)) + 1)
    assert np.allclose(ctrl.kp[arm], stiff)
    start = world.pois.position("tool_tip")
    world.step(500)
    assert np.linalg.norm(world.pois.position("tool_tip") - start) < 0.02  # and then it holds


# found by a mutation audit: a carried-over spring torque that never fades ----------------------------------------------------------------------------------------------
def test_after_switching_to_compliant_under_a_push_the_released_arm_stays_put():
    from demo.cell.world import World, WorldConfig

    world = World(WorldConfig(recolour_pads=False))
    try:
        pushing = [True]

        def push(w):
            if pushing[0]:
                w.apply_external_force("right_tool_tip", np.array([0.0, 0.0, -30.0]), w.pois.position("tool_tip"))

        world.add_pre_step_hook(push)
        world.step(300)                    # stiff springs loaded by the push
        world.controller.set_mode("compliant")
        pushing[0] = False                 # the user lets go as the arm yields
        world.step(int(round(world.controller.config.switch_ramp_s / world.dt)) + 2)
        assert np.allclose(world.controller._hold, 0.0)
        start = world.pois.position("tool_tip")
        worst = 0.0
        for _ in range(100):
            world.step(10)
            worst = max(worst, float(np.linalg.norm(world.pois.position("tool_tip") - start)))
        assert worst < 0.02                # no carried-over torque driving the soft arm away
    finally:
        world.close()
