"""The generated Baxter URDF: kinematics, pads, dynamics settings, self-collision filtering."""
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pybullet as p
import pytest

from demo.cell.robot import BASE_POSITION_M, DEFAULT_URDF, Robot
from demo.cell.workcell import ready_q

REFERENCE = Path(__file__).resolve().parents[3] / "shared" / "reference"
WONG2023 = Path(os.environ.get("PHRI_WONG2023", REFERENCE / "wong2023"))
KINEMATICS = REFERENCE / "baxter_kinematics.json"

# baxter_notes.md, "Zero-pose positions in the base frame (checked in PyBullet)".
ZERO_POSE_BASE_FRAME = {
    "left_hand": (0.7975, 0.9925, 0.3210),
    "left_gripper": (0.9090, 1.1040, 0.3210),
    "right_hand": (0.7975, -0.9925, 0.3210),
    "right_gripper": (0.9090, -1.1040, 0.3210),
}


@pytest.fixture(scope="module")
def robot():
    client = p.connect(p.DIRECT)
    yield Robot(client)
    p.disconnect(client)


def test_hand_frames_at_zero_pose_match_reference_table(robot):
    robot.reset_q(np.zeros(len(robot.actuated_joint_indices)))
    for link, expected in ZERO_POSE_BASE_FRAME.items():
        got = robot.link_position(link) - np.asarray(BASE_POSITION_M)
        # The table is rounded to 0.1 mm; allow 1 mm.
        assert np.allclose(got, expected, atol=1e-3), (link, got, expected)


def test_joints_limits_efforts_and_zero_damping_come_from_the_reference(robot):
    if not KINEMATICS.is_file():
        pytest.skip(f"reference kinematics not found at {KINEMATICS}")
    ref = {j["name"]: j for j in json.loads(KINEMATICS.read_text())["joints"]}
    assert len(robot.actuated_joint_names) == 15  # head pan + 2 x 7
    for i, name in zip(robot.actuated_joint_indices, robot.actuated_joint_names):
        info = p.getJointInfo(robot.body_id, int(i), physicsClientId=robot.client)
        lim = ref[name]["limit"]
        assert info[8] == pytest.approx(lim["lower"], abs=1e-5)
        assert info[9] == pytest.approx(lim["upper"], abs=1e-5)
        assert info[10] == pytest.approx(lim["effort"])
        assert info[6] == 0.0, f"{name} has joint damping {info[6]}"


def test_committed_urdf_is_the_generators_output(tmp_path):
    if not KINEMATICS.is_file():
        pytest.skip(f"reference kinematics not found at {KINEMATICS}")
    out = tmp_path / "baxter.urdf"
    subprocess.run([sys.executable, str(DEFAULT_URDF.parent / "generate_baxter.py"),
                    "--kinematics", str(KINEMATICS), "--out", str(out)], check=True, capture_output=True)
    assert out.read_text() == DEFAULT_URDF.read_text(), "run `python urdf/generate_baxter.py`"
    assert "<mesh" not in out.read_text()


def test_pads_are_named_and_ordered_like_the_real_recording(robot):
    layout = WONG2023 / "sensor_layout_data_0000.csv"
    if not layout.is_file():
        pytest.skip(f"real sensor layout not found at {layout} (set PHRI_WONG2023)")
    with layout.open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 46
    pad_names = {p.getJointInfo(robot.body_id, int(i), physicsClientId=robot.client)[12].decode()
                 for i in robot.pad_link_indices}
    for row in rows:
        name, k = row["sensor_name"], int(row["index"])
        # The recording's 42-43 carry the left mount's frame by mistake; we put them on the right.
        link = row["link"] if k not in (42, 43) else "right_arm_mount"
        assert name == f"{link}_{k}_sensor" or k in (42, 43)
        assert f"{link}_{k}_sensor" in pad_names


def test_pads_are_light_and_sit_on_the_robot_surface(robot):
    robot.reset_q(np.zeros(len(robot.actuated_joint_indices)))
    pads = set(robot.pad_link_indices.tolist())
    body_links = [i for i in range(-1, p.getNumJoints(robot.body_id, physicsClientId=robot.client))
                  if i not in pads]
    for link in robot.pad_link_indices:
        assert p.getDynamicsInfo(robot.body_id, int(link), physicsClientId=robot.client)[0] <= 1e-4
        # Touching the robot's surface (within Bullet's ~1 mm shape margins), neither buried in
        # it nor floating off it.
        gaps = [c[8] for other in body_links
                for c in p.getClosestPoints(robot.body_id, robot.body_id, 0.05, int(link), other,
                                            physicsClientId=robot.client)]
        assert gaps and abs(min(gaps)) <= 2e-3


def test_the_robot_lists_its_pads_by_carrier_link_with_their_size(robot):
    assert len(robot.pads) == 46
    for pad in robot.pads:
        info = p.getJointInfo(robot.body_id, pad.link_index, physicsClientId=robot.client)
        assert info[12].decode() == pad.name == f"{pad.carrier}_{pad.number}_sensor"
        assert info[16] == robot.link_index(pad.carrier) and pad.carrier.startswith(pad.side)
        assert robot.is_pad(pad.link_index) and pad in robot.pads_on(pad.carrier)
        box = p.getCollisionShapeData(robot.body_id, pad.link_index, physicsClientId=robot.client)[0][3]
        assert pad.size_m == pytest.approx(box, abs=1e-12)
    assert {pad.thickness_m for pad in robot.pads} == {0.002}
    assert [pad.number for pad in robot.pads_on("right_wrist")] == [16, 17, 18, 19]
    assert robot.pads_on("right_gripper_base") == []
    assert not robot.is_pad(robot.link_index("right_wrist")) and not robot.is_pad(-1)


def test_a_pad_named_off_the_pattern_is_refused(tmp_path):
    urdf = tmp_path / "bad_pad.urdf"
    box = '<collision><geometry><box size="0.03 0.03 0.002"/></geometry></collision>'
    urdf.write_text(f"""<robot name="r"><link name="base"/><link name="wrist_sensor">{box}</link>
<joint name="j" type="fixed"><parent link="base"/><child link="wrist_sensor"/></joint></robot>""")
    client = p.connect(p.DIRECT)
    try:
        with pytest.raises(ValueError, match="wrist_sensor.*does not follow"):
            Robot(client, urdf)
    finally:
        p.disconnect(client)


def test_no_self_contact_at_zero_and_ready_pose(robot):
    assert robot.excluded_self_collision_pairs, "zero-pose overlaps should have been excluded"
    for q in (np.zeros(len(robot.actuated_joint_indices)), ready_q(robot.actuated_joint_names)):
        robot.reset_q(q)
        p.performCollisionDetection(physicsClientId=robot.client)
        contacts = p.getContactPoints(robot.body_id, robot.body_id, physicsClientId=robot.client)
        assert [c for c in contacts if c[8] < 0] == []


def test_self_collision_still_acts_between_arm_and_torso(robot):
    pairs = {frozenset(pair) for pair in robot.excluded_self_collision_pairs}
    assert frozenset(("torso", "right_lower_elbow")) not in pairs
    assert frozenset(("right_wrist", "left_wrist")) not in pairs
