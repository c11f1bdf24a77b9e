"""The avatar's body: builds, keypoint frames, closed-form IK and the joint drive (bare PyBullet)."""
from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from demo.human.avatar import Avatar
from demo.human.avatar_ik import matrix_to_quaternion, quaternion_to_matrix, solve_arm
from demo.human.builds import BUILDS, BodyBuild, BodyDimensions, get_build
from pipeline.skeleton import ADULT_LIMBS, KEYPOINT_INDEX


@pytest.fixture
def client():
    c = p.connect(p.DIRECT)
    p.setGravity(0, 0, -9.81, physicsClientId=c)
    p.setTimeStep(0.001, physicsClientId=c)
    yield c
    p.disconnect(c)


def _settle(client, avatar, steps, every=10, before_tick=None):
    for i in range(steps):
        avatar.pre_step()
        if before_tick is not None and i % every == 0:
            before_tick()
        p.stepSimulation(physicsClientId=client)


def test_builds_span_5th_to_95th_percentile_and_scale_with_stature():
    statures = sorted(b.stature_m for b in BUILDS.values())
    assert len(BUILDS) >= 5
    assert statures[0] <= 1.55 and statures[-1] >= 1.85
    dims = sorted((BodyDimensions.from_build(b) for b in BUILDS.values()), key=lambda d: d.stature)
    for d in dims:  # segment lengths are fixed fractions of stature
        assert d.upper_arm / d.stature == pytest.approx(dims[0].upper_arm / dims[0].stature)
        assert d.thigh / d.stature == pytest.approx(dims[0].thigh / dims[0].stature)
    heavy = BodyDimensions.from_build(BodyBuild("heavy", 1.76, 110.0))
    light = BodyDimensions.from_build(BodyBuild("light", 1.76, 60.0))
    assert heavy.torso_half_width > light.torso_half_width and heavy.upper_arm == light.upper_arm


def test_unknown_or_absurd_build_is_rejected_with_its_name():
    with pytest.raises(ValueError, match="giant"):
        get_build("giant")
    with pytest.raises(ValueError, match="stature"):
        BodyBuild("tiny", 0.5, 60.0)


@pytest.mark.parametrize("build", ["female_p05", "male_p95"])
def test_built_body_has_its_stature_and_adult_limb_lengths(client, build):
    avatar = Avatar(client, build, xy=(0.0, 0.0), yaw=0.3)
    top = max(p.getAABB(avatar.body_id, i, physicsClientId=client)[1][2]
              for i in range(-1, p.getNumJoints(avatar.body_id, physicsClientId=client)))
    stature = BUILDS[build].stature_m
    assert top - avatar.config.floor_clearance_m == pytest.approx(stature, rel=0.02)
    keypoints = avatar.keypoints_world()
    assert keypoints.shape == (25, 3) and np.all(np.isfinite(keypoints))
    for name, a, b, low, high in ADULT_LIMBS:  # the pipeline's plausibility ranges
        length = np.linalg.norm(keypoints[KEYPOINT_INDEX[a]] - keypoints[KEYPOINT_INDEX[b]])
        assert low <= length <= high, (build, name, length)
    # the body faces its yaw: the nose is in front of the neck, the left shoulder to its left
    facing = np.array([math.cos(0.3), math.sin(0.3), 0.0])
    nose, neck = keypoints[KEYPOINT_INDEX["nose"]], keypoints[KEYPOINT_INDEX["neck"]]
    assert (nose - neck) @ facing > 0.05
    left = keypoints[KEYPOINT_INDEX["left_shoulder"]] - keypoints[KEYPOINT_INDEX["right_shoulder"]]
    assert np.cross(facing, left)[2] > 0
    assert keypoints[KEYPOINT_INDEX["right_heel"]][2] < keypoints[KEYPOINT_INDEX["right_knee"]][2]


def test_closed_form_arm_reaches_reachable_targets_and_stretches_toward_far_ones():
    rng = np.random.default_rng(3)
    shoulder, a, b = np.zeros(3), 0.33, 0.38
    hint = np.array([-0.3, -0.5, -1.0])
    for _ in range(50):
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        target = direction * rng.uniform(0.24, 0.70)  # the fold limit (2.5 rad) is at 0.229 m
        rot, flexion = solve_arm(shoulder, target, a, b, hint)
        assert np.allclose(rot.T @ rot, np.eye(3), atol=1e-9)
        elbow = rot @ np.array([0.0, 0.0, -a])
        lower = rot @ np.array([math.sin(flexion), 0.0, -math.cos(flexion)]) * b
        assert np.linalg.norm(elbow + lower - target) < 1e-6
        assert 0.0 <= flexion <= 2.5
        # rotation round trip through the quaternion the motors get
        assert np.allclose(quaternion_to_matrix(matrix_to_quaternion(rot)), rot, atol=1e-9)
    rot, flexion = solve_arm(shoulder, np.array([2.0, 0.0, 0.0]), a, b, hint)
    assert flexion < 0.01 and rot[:, 2] @ np.array([-1.0, 0.0, 0.0]) > 0.999


def test_palm_and_gaze_reach_their_targets_with_the_motors(client):
    avatar = Avatar(client, "male_p50", xy=(0.0, 0.0), yaw=math.pi / 2)
    palm_target = np.array([0.15, 0.45, 1.20])   # in front, right of the body's midline (it faces +y)
    look = np.array([-0.5, 1.5, 0.8])

    def drive():
        avatar.set_palm_target("right", palm_target, apply=False)
        avatar.set_head_angles(*avatar.head_angles_for(look), apply=False)
        avatar.apply_motors()

    _settle(client, avatar, 1500, before_tick=drive)
    assert np.linalg.norm(avatar.palm_position("right") - palm_target) < 0.01
    to_target = look - avatar.eyes_position()
    cos = avatar.gaze_direction() @ to_target / np.linalg.norm(to_target)
    assert math.degrees(math.acos(min(1.0, cos))) < 2.0
    # the pelvis stays where its constraint holds it: the body's weight is carried
    assert np.linalg.norm(avatar.base_pose()[0][:2]) < 0.01
    assert avatar.base_pose()[0][2] == pytest.approx(avatar.dims.hip_height + avatar.config.floor_clearance_m,
                                                     abs=0.01)


def test_base_constraint_caps_the_push_on_an_obstacle(client):
    wall = p.createMultiBody(0, p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.05, 1.0, 1.0],
                                                       physicsClientId=client),
                             basePosition=[0.35, 0.0, 1.0], physicsClientId=client)
    avatar = Avatar(client, "male_p50", xy=(0.0, 0.0), yaw=0.0)
    avatar.collide_only_with([wall])
    avatar.set_base_target((0.5, 0.0), 0.0)  # well inside the wall
    forces = []
    for i in range(1500):
        avatar.pre_step()
        p.stepSimulation(physicsClientId=client)
        if i > 1000:
            forces.append(np.linalg.norm(avatar.contact_force_on(wall)))
    assert avatar.base_pose()[0][0] < 0.35  # stopped at the wall
    assert 0.5 * avatar.config.base_max_force_n < np.median(forces) < 1.5 * avatar.config.base_max_force_n
