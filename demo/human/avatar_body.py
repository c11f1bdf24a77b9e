"""What the avatar is made of: its links, their shapes and colours, and its keypoint frames.

Pelvis (the base), torso, neck, head, upper and lower arms, hands, thighs, shanks, feet, sized
by a :class:`~demo.human.builds.BodyDimensions`. Joints: neck yaw and pitch (hinges), ball-joint
shoulders and wrists, hinge elbows, hips and knees. Frames for the OpenPose BODY_25 keypoints
ride on the links. :func:`create_body` makes the PyBullet multibody.
"""
from __future__ import annotations

from dataclasses import dataclass

import pybullet as p

from demo.human.builds import BodyDimensions
from pipeline.skeleton import BODY_25

SKIN = (0.87, 0.70, 0.58, 1.0)
SHIRT = (0.20, 0.45, 0.70, 1.0)
TROUSERS = (0.22, 0.22, 0.28, 1.0)
SHOES = (0.10, 0.08, 0.06, 1.0)
NOSE = (0.80, 0.58, 0.47, 1.0)
EYES = (0.10, 0.10, 0.12, 1.0)


@dataclass(frozen=True)
class LinkSpec:
    """One link of the avatar, the joint that carries it and its single shape."""

    name: str
    parent: str           # "pelvis" is the base
    joint: int            # p.JOINT_*
    axis: tuple[float, float, float]
    origin: tuple[float, float, float]   # joint position in the parent link's frame
    mass: float
    shape: tuple          # ("capsule", radius, length, centre) | ("box", half_extents, centre)
    colour: tuple


def head_centre_local(d: BodyDimensions) -> tuple[float, float, float]:
    """Centre of the head in the head link's frame (the neck pitch axis): up and a bit forward."""
    return (0.01 * d.stature, 0.0, d.head_centre_height - d.head_pitch_height)


def _capsule(radius: float, segment: float, centre_z: float) -> tuple:
    """A capsule along z covering ``segment`` (its caps reach into the neighbouring links)."""
    return ("capsule", radius, max(segment - radius, 1e-3), (0.0, 0.0, centre_z))


def link_specs(d: BodyDimensions) -> list[LinkSpec]:
    """The kinematic tree in parent-before-child order. Frames: x forward, y left, z up."""
    s = d.stature
    torso_height = d.neck_base_height - d.pelvis_top_height
    shoulder_z = d.shoulder_height - d.pelvis_top_height
    neck_length = d.head_pitch_height - d.neck_base_height
    head_centre = head_centre_local(d)
    head_cylinder = max(0.13 * s - 2 * d.head_radius, 1e-3)
    specs = [
        LinkSpec("torso", "pelvis", p.JOINT_FIXED, (0, 0, 1), (0.0, 0.0, d.pelvis_top_height - d.hip_height),
                 d.mass_torso, ("box", (d.torso_half_depth, d.torso_half_width, torso_height / 2),
                                (0.0, 0.0, torso_height / 2)), SHIRT),
        LinkSpec("neck", "torso", p.JOINT_REVOLUTE, (0, 0, 1), (0.0, 0.0, torso_height),
                 0.3 * d.mass_head, _capsule(d.neck_radius, neck_length, neck_length / 2), SKIN),
        LinkSpec("head", "neck", p.JOINT_REVOLUTE, (0, 1, 0), (0.0, 0.0, neck_length),
                 0.7 * d.mass_head, ("capsule", d.head_radius, head_cylinder, head_centre), SKIN),
    ]
    for side, sign in (("right", -1.0), ("left", 1.0)):
        specs += [
            LinkSpec(f"{side}_upper_arm", "torso", p.JOINT_SPHERICAL, (0, 0, 1),
                     (0.0, sign * d.shoulder_half_width, shoulder_z), d.mass_upper_arm,
                     _capsule(d.upper_arm_radius, d.upper_arm, -d.upper_arm / 2), SHIRT),
            LinkSpec(f"{side}_lower_arm", f"{side}_upper_arm", p.JOINT_REVOLUTE, (0, -1, 0),
                     (0.0, 0.0, -d.upper_arm), d.mass_forearm,
                     _capsule(d.forearm_radius, d.forearm, -d.forearm / 2), SKIN),
            LinkSpec(f"{side}_hand", f"{side}_lower_arm", p.JOINT_SPHERICAL, (0, 0, 1),
                     (0.0, 0.0, -d.forearm), d.mass_hand,
                     _capsule(d.hand_radius, d.hand * 0.9, -d.hand * 0.45), SKIN),
        ]
    foot_half = (d.foot_length / 2, d.foot_half_width, d.ankle_height / 2)
    for side, sign in (("right", -1.0), ("left", 1.0)):
        specs += [
            LinkSpec(f"{side}_thigh", "pelvis", p.JOINT_REVOLUTE, (0, -1, 0),
                     (0.0, sign * d.hip_half_width, 0.0), d.mass_thigh,
                     _capsule(d.thigh_radius, d.thigh, -d.thigh / 2), TROUSERS),
            LinkSpec(f"{side}_shank", f"{side}_thigh", p.JOINT_REVOLUTE, (0, 1, 0),
                     (0.0, 0.0, -d.thigh), d.mass_shank,
                     _capsule(d.shank_radius, d.shank, -d.shank / 2), TROUSERS),
            LinkSpec(f"{side}_foot", f"{side}_shank", p.JOINT_FIXED, (0, 0, 1),
                     (0.0, 0.0, -d.shank), d.mass_foot,
                     ("box", foot_half, (0.25 * d.foot_length, 0.0, -d.ankle_height / 2)), SHOES),
        ]
    return specs


def keypoint_frames(d: BodyDimensions) -> dict[str, tuple[str, tuple[float, float, float]]]:
    """BODY_25 keypoint -> (link name, offset in the link frame)."""
    r = d.head_radius
    cx, _, cz = head_centre_local(d)
    shoulder_z = d.shoulder_height - d.pelvis_top_height
    fl, fw, ah = d.foot_length, d.foot_half_width, d.ankle_height
    frames = {
        "nose": ("head", (cx + r, 0.0, cz - 0.25 * r)),
        "neck": ("torso", (0.0, 0.0, shoulder_z)),
        "mid_hip": ("pelvis", (0.0, 0.0, 0.0)),
    }
    for side, sign in (("right", -1.0), ("left", 1.0)):
        frames.update({
            f"{side}_eye": ("head", (cx + 0.85 * r, sign * 0.35 * r, cz + 0.1 * r)),
            f"{side}_ear": ("head", (cx, sign * r, cz)),
            f"{side}_shoulder": ("torso", (0.0, sign * d.shoulder_half_width, shoulder_z)),
            f"{side}_elbow": (f"{side}_lower_arm", (0.0, 0.0, 0.0)),
            f"{side}_wrist": (f"{side}_hand", (0.0, 0.0, 0.0)),
            f"{side}_hip": (f"{side}_thigh", (0.0, 0.0, 0.0)),
            f"{side}_knee": (f"{side}_shank", (0.0, 0.0, 0.0)),
            f"{side}_ankle": (f"{side}_foot", (0.0, 0.0, 0.0)),
            f"{side}_heel": (f"{side}_foot", (-0.25 * fl, 0.0, -0.8 * ah)),
            # big toe on the inner (medial) side: toward the midline
            f"{side}_big_toe": (f"{side}_foot", (0.72 * fl, -sign * 0.4 * fw, -0.7 * ah)),
            f"{side}_small_toe": (f"{side}_foot", (0.62 * fl, sign * 0.6 * fw, -0.7 * ah)),
        })
    missing = set(BODY_25) - set(frames)
    assert not missing, missing
    return frames


def create_body(client: int, d: BodyDimensions, specs: list[LinkSpec], contact_stiffness_n_per_m: float,
                contact_damping_n_s_per_m: float) -> int:
    """The avatar's multibody (its links in ``specs`` order), soft to touch and undamped."""
    c = client

    def shapes(spec_shape, colour):
        if spec_shape[0] == "capsule":
            _, radius, length, centre = spec_shape
            col = p.createCollisionShape(p.GEOM_CAPSULE, radius=radius, height=length,
                                         collisionFramePosition=centre, physicsClientId=c)
            vis = p.createVisualShape(p.GEOM_CAPSULE, radius=radius, length=length,
                                      visualFramePosition=centre, rgbaColor=colour, physicsClientId=c)
        else:
            _, half, centre = spec_shape
            col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, collisionFramePosition=centre,
                                         physicsClientId=c)
            vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, visualFramePosition=centre,
                                      rgbaColor=colour, physicsClientId=c)
        return col, vis

    def head_shapes(spec_shape, colour):
        # the head's visual carries a nose and eyes, so videos show where it looks
        _, radius, length, centre = spec_shape
        col = p.createCollisionShape(p.GEOM_CAPSULE, radius=radius, height=length,
                                     collisionFramePosition=centre, physicsClientId=c)
        cx, _, cz = centre
        parts = [  # (type, radius, length, position, colour)
            (p.GEOM_CAPSULE, radius, length, centre, colour),
            (p.GEOM_SPHERE, 0.22 * radius, 0.0, (cx + 0.92 * radius, 0.0, cz - 0.2 * radius), NOSE),
            (p.GEOM_SPHERE, 0.12 * radius, 0.0, (cx + 0.83 * radius, -0.35 * radius, cz + 0.12 * radius), EYES),
            (p.GEOM_SPHERE, 0.12 * radius, 0.0, (cx + 0.83 * radius, 0.35 * radius, cz + 0.12 * radius), EYES),
        ]
        vis = p.createVisualShapeArray(
            shapeTypes=[q[0] for q in parts], radii=[q[1] for q in parts], lengths=[q[2] for q in parts],
            visualFramePositions=[q[3] for q in parts], rgbaColors=[q[4] for q in parts],
            physicsClientId=c)
        return col, vis

    pelvis_half = (d.pelvis_half_depth, d.pelvis_half_width, 0.05 * d.stature)
    base_col, base_vis = shapes(("box", pelvis_half, (0.0, 0.0, 0.01 * d.stature)), TROUSERS)
    cols, viss = zip(*((head_shapes if s.name == "head" else shapes)(s.shape, s.colour) for s in specs))
    index = {"pelvis": 0, **{s.name: i + 1 for i, s in enumerate(specs)}}  # createMultiBody: 0 = base
    n = len(specs)
    body = p.createMultiBody(
        baseMass=d.mass_pelvis, baseCollisionShapeIndex=base_col, baseVisualShapeIndex=base_vis,
        basePosition=[0, 0, d.hip_height],
        linkMasses=[s.mass for s in specs],
        linkCollisionShapeIndices=list(cols), linkVisualShapeIndices=list(viss),
        linkPositions=[s.origin for s in specs], linkOrientations=[[0, 0, 0, 1]] * n,
        linkInertialFramePositions=[[0, 0, 0]] * n, linkInertialFrameOrientations=[[0, 0, 0, 1]] * n,
        linkParentIndices=[index[s.parent] for s in specs],
        linkJointTypes=[s.joint for s in specs], linkJointAxis=[s.axis for s in specs],
        physicsClientId=c)
    for link in range(-1, n):  # the motors do the work; no velocity damping of their own
        p.changeDynamics(body, link, linearDamping=0.0, angularDamping=0.0, lateralFriction=0.8,
                         contactStiffness=contact_stiffness_n_per_m, contactDamping=contact_damping_n_s_per_m,
                         physicsClientId=c)
    return body
