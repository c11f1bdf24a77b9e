"""Touch pads: which pad fires, when readings refresh, forced faults, pads as pure sensors."""
import numpy as np
import pybullet as p
import pytest

from demo.cell.world import World, WorldConfig

SPHERE_RADIUS_M = 0.015


def _sphere_at_pad(world: World, name: str, gap_m: float) -> int:
    """A static sphere `gap_m` off the pad's outer face, along the pad's normal."""
    link = int(world.skin.link_indices[world.skin.sensor_names.index(name)])
    pos, orn = world.robot.link_pose(link)
    normal = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)[:, 2]
    thickness = next(pad.thickness_m for pad in world.robot.pads if pad.link_index == link)
    center = pos + normal * (thickness + gap_m + SPHERE_RADIUS_M)
    col = p.createCollisionShape(p.GEOM_SPHERE, radius=SPHERE_RADIUS_M, physicsClientId=world.client)
    return p.createMultiBody(0.0, col, -1, center.tolist(), physicsClientId=world.client)


def _step_to(world: World, t: float) -> None:
    world.step(int(round((t - world.t) / world.dt)))


def test_nothing_touches_the_robot_in_the_ready_pose(world):
    assert world.skin.sense_now().sum() == 0
    assert len(world.skin.sensor_names) == 46
    assert world.skin.sensor_positions().shape == (46, 3)


@pytest.mark.parametrize("name", ["right_upper_forearm_12_sensor", "left_wrist_38_sensor",
                                  "right_arm_mount_42_sensor", "right_hand_20_sensor"])
def test_sphere_near_one_pad_lights_exactly_that_pad_within_one_period(world, name):
    _sphere_at_pad(world, name, gap_m=0.003)  # inside the 5 mm sensing distance
    _step_to(world, world.t + world.config.touch_period_s)
    values = world.skin.values()
    assert values[world.skin.sensor_names.index(name)] == 1
    assert values.sum() == 1, [world.skin.sensor_names[i] for i in np.flatnonzero(values)]


def test_sphere_beyond_sensing_distance_is_not_felt(world):
    _sphere_at_pad(world, "right_upper_forearm_12_sensor", gap_m=0.008)
    _step_to(world, 0.8)
    assert world.skin.values().sum() == 0


def test_readings_are_held_between_refreshes_and_arms_are_staggered(world):
    right = world.skin.sensor_names.index("right_upper_elbow_5_sensor")
    left = world.skin.sensor_names.index("left_upper_elbow_26_sensor")
    # World creation read the right arm at t = 0; the left arm reads at 0.2, 0.6, ...
    sphere_r = _sphere_at_pad(world, "right_upper_elbow_5_sensor", gap_m=0.002)
    sphere_l = _sphere_at_pad(world, "left_upper_elbow_26_sensor", gap_m=0.002)
    assert world.skin.sense_now()[[right, left]].tolist() == [1, 1]
    _step_to(world, 0.199)
    assert world.skin.values()[[right, left]].tolist() == [0, 0]  # stale
    _step_to(world, 0.200)
    assert world.skin.values()[[right, left]].tolist() == [0, 1]
    _step_to(world, 0.399)
    assert world.skin.values()[[right, left]].tolist() == [0, 1]
    _step_to(world, 0.400)
    assert world.skin.values()[[right, left]].tolist() == [1, 1]
    p.removeBody(sphere_r, physicsClientId=world.client)
    p.removeBody(sphere_l, physicsClientId=world.client)
    _step_to(world, 0.599)
    assert world.skin.values()[[right, left]].tolist() == [1, 1]  # released, still held
    _step_to(world, 0.600)
    assert world.skin.values()[[right, left]].tolist() == [1, 0]
    _step_to(world, 0.800)
    assert world.skin.values()[[right, left]].tolist() == [0, 0]
    assert world.skin.last_refresh_t == {"right": pytest.approx(0.8), "left": pytest.approx(0.6)}


def test_period_zero_reads_every_step():
    with World(WorldConfig(touch_period_s=0.0, recolour_pads=False)) as w:
        _sphere_at_pad(w, "right_lower_elbow_8_sensor", gap_m=0.002)
        w.step(1)
        assert w.skin.values()[w.skin.sensor_names.index("right_lower_elbow_8_sensor")] == 1


def test_force_state_sticks_a_pad_until_released(world):
    world.skin.force_state("left_hand_41_sensor", 1)
    world.skin.force_state(3, 1)
    world.skin.force_state(3, 0)
    row = world.skin.sensor_names.index("left_hand_41_sensor")
    assert world.skin.values()[row] == 1 and world.skin.values().sum() == 1
    _step_to(world, 0.6)  # both arms refreshed: the fault persists
    assert world.skin.values()[row] == 1
    world.skin.force_state("left_hand_41_sensor", None)
    assert world.skin.values().sum() == 0
    with pytest.raises(ValueError):
        world.skin.force_state(0, 0.5)
    with pytest.raises(KeyError):
        world.skin.force_state("no_such_sensor", 1)


def test_pads_sense_but_never_make_contact(world):
    # A sphere sunk 1 mm into a pad (1 mm above the link itself): the pad feels it, but no
    # contact point involves a pad link.
    name = "right_upper_forearm_10_sensor"
    sphere = _sphere_at_pad(world, name, gap_m=-0.001)
    p.performCollisionDetection(physicsClientId=world.client)
    contacts = p.getContactPoints(world.robot.body_id, sphere, physicsClientId=world.client)
    pads = set(world.skin.link_indices.tolist())
    assert not [c for c in contacts if c[3] in pads]
    assert world.skin.sense_now()[world.skin.sensor_names.index(name)] == 1


@pytest.mark.parametrize("gap_m, as_person, hand, felt", [
    (0.02, False, False, False),  # an object 2 cm off: only contact-range bodies fire a pad
    (0.02, True, True, False),    # a person's hand 2 cm off: fingertip range too
    (0.02, True, False, True),    # a person's arm or torso 2 cm off: it couples enough to fire
    (0.04, True, False, False),   # ...but not from 4 cm
    (0.003, True, True, True),    # a hand in contact range fires as before
])
def test_a_persons_body_fires_a_pad_from_further_than_a_hand(world, gap_m, as_person, hand, felt):
    body = _sphere_at_pad(world, "right_upper_forearm_12_sensor", gap_m=gap_m)
    if as_person:
        world.skin.add_person(body, [-1] if hand else [])  # the sphere is the body's base link (-1)
    assert world.skin.config.body_sensing_distance_m == pytest.approx(0.03)
    row = world.skin.sensor_names.index("right_upper_forearm_12_sensor")
    assert world.skin.sense_now()[row] == (1 if felt else 0)
    assert world.skin.sense_now().sum() == (1 if felt else 0)
