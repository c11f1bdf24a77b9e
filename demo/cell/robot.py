"""Baxter in a PyBullet client: loading, names to indices, touch pads, joint state, external forces."""
from __future__ import annotations

import itertools
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
import pybullet as p
from pipeline.errors import MissingInputError

ARM_SIDES = ("right", "left")
ARM_JOINT_SUFFIXES = ("s0", "s1", "e0", "e1", "w0", "w1", "w2")
DEFAULT_URDF = Path(__file__).resolve().parents[2] / "urdf" / "baxter.urdf"
BASE_POSITION_M = (0.0, 0.0, 0.924)  # torso origin above the floor, facing +x
PAD_SUFFIX = "_sensor"
# How urdf/generate_baxter.py names a pad: k is the sensor's index in the real recording.
PAD_NAME = re.compile(r"^(?P<side>right|left)_(?P<link>\w+)_(?P<k>\d+)" + PAD_SUFFIX + "$")


def urdf_pad_names(urdf_path: Path | str = DEFAULT_URDF) -> tuple[str, ...]:
    """The pads' link names in a robot file, without loading it into PyBullet (option checks)."""
    links = (e.get("name", "") for e in ET.parse(urdf_path).getroot().iter("link"))
    return tuple(n for n in links if PAD_NAME.match(n))


# Links that touch at the zero pose within this gap are treated as permanently overlapping.
SELF_COLLISION_EXCLUSION_GAP_M = 0.002


@dataclass(frozen=True)
class TouchPad:
    """One touch pad of the model: a thin box on a fixed joint, named ``<side>_<link>_<k>_sensor``,
    its frame on the carrier link's surface with z along the outward normal."""

    name: str
    link_index: int  # the pad's own link
    carrier: str     # the robot link the pad is fixed on, e.g. "right_upper_forearm"
    side: str        # "right" or "left"
    number: int      # k: the index of the sensor in the real recording
    size_m: tuple[float, float, float]  # the box: side, side, thickness

    @property
    def thickness_m(self) -> float:
        return self.size_m[2]


def _touch_pad(name: str, link_index: int, sizes: dict[str, tuple[float, float, float]]) -> TouchPad:
    match = PAD_NAME.match(name)
    if match is None:
        raise ValueError(f"pad link name '{name}' does not follow <side>_<link>_<k>{PAD_SUFFIX}")
    if name not in sizes:
        raise ValueError(f"pad link '{name}' has no collision box in the URDF")
    side = match.group("side")
    return TouchPad(name, link_index, f"{side}_{match.group('link')}", side, int(match.group("k")), sizes[name])


def _pad_sizes(urdf_path: Path) -> dict[str, tuple[float, float, float]]:
    """The collision box of every pad link, as written in the URDF: PyBullet hands a box's size
    back through its collision margin, a few 1e-18 m off the file's numbers."""
    sizes = {}
    for link in ET.parse(urdf_path).getroot().iter("link"):
        box = link.find("collision/geometry/box")
        if link.get("name", "").endswith(PAD_SUFFIX) and box is not None:
            sizes[link.get("name")] = tuple(float(v) for v in box.get("size").split())
    return sizes


class Robot:
    """The Baxter multibody: name lookups, touch pads, joint arrays, state and external forces.

    Self-collision is on, minus the pairs of links that overlap or nearly touch at the zero
    pose (joint housings inside their neighbours, the fingers around the tool handle, the arm
    mounts inside the torso): those pairs are disabled once at load. The touch pads never collide
    (collision group and mask 0): they are sensors, queried with ``getClosestPoints``.
    ``pads`` lists them in link order.
    """

    def __init__(self, client: int, urdf_path: Path | str = DEFAULT_URDF,
                 base_position: Sequence[float] = BASE_POSITION_M, self_collision: bool = True):
        urdf_path = Path(urdf_path)
        if not urdf_path.is_file():
            raise MissingInputError(f"robot URDF not found: {urdf_path} "
                                    "(run `python urdf/generate_baxter.py`)")
        self.client = client
        flags = p.URDF_USE_SELF_COLLISION if self_collision else 0
        self.body_id = p.loadURDF(str(urdf_path), list(base_position), [0, 0, 0, 1],
                                  useFixedBase=True, flags=flags, physicsClientId=client)
        self.base_position = np.asarray(base_position, dtype=float)
        n = p.getNumJoints(self.body_id, physicsClientId=client)
        infos = [p.getJointInfo(self.body_id, i, physicsClientId=client) for i in range(n)]
        self._link_by_name = {"base": -1}
        self._link_by_name.update({info[12].decode(): i for i, info in enumerate(infos)})
        self.actuated_joint_indices = np.array(
            [i for i, info in enumerate(infos) if info[2] != p.JOINT_FIXED], dtype=int)
        self.actuated_joint_names = [infos[i][1].decode() for i in self.actuated_joint_indices]
        act = self.actuated_joint_indices
        self.lower_limits = np.array([infos[i][8] for i in act])
        self.upper_limits = np.array([infos[i][9] for i in act])
        self.effort_limits = np.array([infos[i][10] for i in act])
        sizes = _pad_sizes(urdf_path)
        self.pads = tuple(_touch_pad(info[12].decode(), i, sizes) for i, info in enumerate(infos)
                          if info[12].decode().endswith(PAD_SUFFIX))
        self.pad_link_indices = np.array([pad.link_index for pad in self.pads], dtype=int)
        self._pad_links = frozenset(pad.link_index for pad in self.pads)
        self._disable_default_motors()
        self._zero_link_damping()
        for link in self.pad_link_indices:
            p.setCollisionFilterGroupMask(self.body_id, int(link), 0, 0, physicsClientId=client)
        self.excluded_self_collision_pairs = (
            self._exclude_zero_pose_overlaps() if self_collision else [])

    # --- names ------------------------------------------------------------------------------
    def link_index(self, name: str) -> int:
        """PyBullet link index of a URDF link (the root ``base`` is -1)."""
        try:
            return self._link_by_name[name]
        except KeyError:
            raise KeyError(f"robot has no link named '{name}'") from None

    def link_names(self) -> list[str]:
        return list(self._link_by_name)

    def is_pad(self, link: int) -> bool:
        return int(link) in self._pad_links

    def pads_on(self, link: str) -> list[TouchPad]:
        """The pads fixed on robot link ``link``, in link order (empty: none)."""
        return [pad for pad in self.pads if pad.carrier == link]

    def links_fixed_to_base(self) -> list[int]:
        """The base (-1) and every link joined to it through fixed joints only: they never move."""
        fixed = {-1}
        for j in range(p.getNumJoints(self.body_id, physicsClientId=self.client)):
            info = p.getJointInfo(self.body_id, j, physicsClientId=self.client)
            if info[2] == p.JOINT_FIXED and info[16] in fixed:  # parents come before children
                fixed.add(j)
        return sorted(fixed)

    def dof_slice(self, side: str) -> np.ndarray:
        """Positions of one arm's joints inside the actuated-joint vector (q(), qd())."""
        wanted = [f"{side}_{s}" for s in ARM_JOINT_SUFFIXES]
        return np.array([self.actuated_joint_names.index(n) for n in wanted], dtype=int)

    # --- state ------------------------------------------------------------------------------
    def joint_states(self) -> tuple[np.ndarray, np.ndarray]:
        """(q, qd) of all actuated joints, in ``actuated_joint_names`` order."""
        states = p.getJointStates(self.body_id, self.actuated_joint_indices, physicsClientId=self.client)
        q = np.fromiter((s[0] for s in states), float, len(states))
        qd = np.fromiter((s[1] for s in states), float, len(states))
        return q, qd

    def q(self) -> np.ndarray:
        return self.joint_states()[0]

    def qd(self) -> np.ndarray:
        return self.joint_states()[1]

    def reset_q(self, q: Sequence[float]) -> None:
        """Teleport the actuated joints to q with zero velocity (not a physical motion)."""
        q = np.asarray(q, dtype=float)
        if q.shape != self.actuated_joint_indices.shape:
            raise ValueError(f"q must have {len(self.actuated_joint_indices)} entries, got {q.shape}")
        for j, value in zip(self.actuated_joint_indices, q):
            p.resetJointState(self.body_id, int(j), float(value), 0.0, physicsClientId=self.client)

    def link_pose(self, link: int | str) -> tuple[np.ndarray, np.ndarray]:
        """World position and xyzw quaternion of a link's URDF frame."""
        idx = self.link_index(link) if isinstance(link, str) else int(link)
        if idx == -1:
            pos, orn = p.getBasePositionAndOrientation(self.body_id, physicsClientId=self.client)
            return np.array(pos), np.array(orn)
        state = p.getLinkState(self.body_id, idx, computeForwardKinematics=True,
                               physicsClientId=self.client)
        return np.array(state[4]), np.array(state[5])

    def link_position(self, link: int | str) -> np.ndarray:
        return self.link_pose(link)[0]

    def link_positions(self, links: Sequence[int]) -> np.ndarray:
        """(N, 3) world positions of several links' URDF frames, one PyBullet call."""
        states = p.getLinkStates(self.body_id, [int(i) for i in links], computeForwardKinematics=True,
                                 physicsClientId=self.client)
        return np.array([s[4] for s in states], dtype=float).reshape(len(links), 3)

    # --- forces -----------------------------------------------------------------------------
    def apply_external_force(self, link: int | str, force_world: Sequence[float],
                             point_world: Sequence[float]) -> None:
        """Push a link with a world-frame force at a world point, for the next physics step only.

        PyBullet clears external forces after every ``stepSimulation``, so call this from a
        pre-step hook every step the force should act.
        """
        idx = self.link_index(link) if isinstance(link, str) else int(link)
        p.applyExternalForce(self.body_id, idx, [float(f) for f in force_world],
                             [float(x) for x in point_world], p.WORLD_FRAME, physicsClientId=self.client)

    # --- setup ------------------------------------------------------------------------------
    def _disable_default_motors(self) -> None:
        # PyBullet drives every joint with a velocity motor by default; torque control needs it off.
        n = len(self.actuated_joint_indices)
        p.setJointMotorControlArray(self.body_id, self.actuated_joint_indices, p.VELOCITY_CONTROL,
                                    forces=[0.0] * n, physicsClientId=self.client)

    def _zero_link_damping(self) -> None:
        # PyBullet adds 0.04 linear / angular damping per link by default; the controller owns damping.
        for link in range(-1, p.getNumJoints(self.body_id, physicsClientId=self.client)):
            p.changeDynamics(self.body_id, link, linearDamping=0.0, angularDamping=0.0,
                             jointDamping=0.0, physicsClientId=self.client)

    def _exclude_zero_pose_overlaps(self) -> list[tuple[str, str]]:
        saved = self.q()
        self.reset_q(np.zeros_like(saved))
        names = {i: n for n, i in self._link_by_name.items()}
        shaped = [i for i in names if not self.is_pad(i) and p.getCollisionShapeData(
            self.body_id, i, physicsClientId=self.client)]
        excluded = []
        for a, b in itertools.combinations(shaped, 2):
            if p.getClosestPoints(self.body_id, self.body_id, SELF_COLLISION_EXCLUSION_GAP_M, a, b,
                                  physicsClientId=self.client):
                p.setCollisionFilterPair(self.body_id, self.body_id, a, b, 0, physicsClientId=self.client)
                excluded.append((names[a], names[b]))
        self.reset_q(saved)
        return excluded
