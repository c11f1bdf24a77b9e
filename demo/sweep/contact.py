"""Peak contact force between the person and the robot, by body region, against ISO/TS 15066.

Limits (N) for *transient* contact, twice the quasi-static maxima of ISO/TS 15066:2016 Annex A,
Table A.2, as given in the reference material this project was written from (a summary outside
the repository: a third-party power-and-force-limiting calculator, cross-checked against a
second summary; the standard's own text was not at hand):

=====================  ===========
region                 transient N
=====================  ===========
hand and fingers       280
lower arm and wrist    320
upper arm and elbow    300
chest                  280
abdomen                220
pelvis                 360
back and shoulders     420
=====================  ===========

Regions that table does not list, with the values used here (both conservative placeholders,
not checked against the standard): the head and the neck take 130 N, the quasi-static value
for the skull and forehead in Table A.2 as we recall it, *not* doubled (some sources say the
standard permits no transient contact with the head at all); the legs take 220 N, the lowest
transient limit of the table. The robot's arms work at chest height, so neither should occur.

:class:`PeakForceHook` runs before every physics step (``world.add_pre_step_hook``): it sums
the normal forces of the avatar-robot contact points of the last step per avatar link (the
torso split into chest, abdomen and back by where on it the contact lies) and adds each
grasping hand's spring force (:mod:`demo.human.hand_force`: the simulated hand pulls the robot
through that spring, not through contact points), keeping the largest per region, over the whole
case (``peaks``) and during the script's bumps only (``bump_peaks``).

Those peaks are single physics steps (4 ms at 250 Hz). A rigid-body contact solver resolves a
body pressed into a link in a few large impulses, which no body feels as such: human tissue and
the measuring devices of ISO/TS 15066 integrate over some milliseconds. The hook therefore also
keeps ``sustained_peaks``: the largest force per region averaged over ``SUSTAINED_WINDOW_S``
(20 ms, our choice, not a figure of the standard). Both are reported; the sweep's CSV columns
keep the single-step peak.
"""
from __future__ import annotations

import math
from collections import deque

import numpy as np
import pybullet as p

ISO_TRANSIENT_LIMIT_N: dict[str, float] = {
    "hand": 280.0,
    "forearm_wrist": 320.0,
    "upper_arm_elbow": 300.0,
    "chest": 280.0,
    "abdomen": 220.0,
    "pelvis": 360.0,
    "back_shoulders": 420.0,
    "head_neck": 130.0,   # not in the reference table: see the module docstring
    "legs": 220.0,        # not in the reference table: see the module docstring
}
REGIONS = tuple(ISO_TRANSIENT_LIMIT_N)

# avatar link (demo/human/avatar_body.py) -> region; the torso is split by position
LINK_REGIONS: dict[str, str] = {
    "pelvis": "pelvis", "neck": "head_neck", "head": "head_neck",
    "left_upper_arm": "upper_arm_elbow", "right_upper_arm": "upper_arm_elbow",
    "left_lower_arm": "forearm_wrist", "right_lower_arm": "forearm_wrist",
    "left_hand": "hand", "right_hand": "hand",
    "left_thigh": "legs", "right_thigh": "legs", "left_shank": "legs", "right_shank": "legs",
    "left_foot": "legs", "right_foot": "legs",
}
SUSTAINED_WINDOW_S = 0.02  # a force averaged over this long, for ``PeakForceHook.sustained_peaks``
ABDOMEN_BELOW_SHARE = 0.45  # the lower 45 % of the torso's front is the abdomen, the rest the chest


def torso_region(local_point, torso_height_m: float) -> str:
    """Chest, abdomen or back for a point in the torso link's frame (x forward, z up from the
    pelvis top)."""
    x, _, z = local_point
    if x < 0.0:
        return "back_shoulders"
    return "abdomen" if z < ABDOMEN_BELOW_SHARE * torso_height_m else "chest"


def iso_ratio(region: str, force_n: float) -> float:
    return float(force_n) / ISO_TRANSIENT_LIMIT_N[region]


def peak_summary(peaks: dict[str, float]) -> tuple[float, str, float]:
    """(largest force N, its region, its ratio to that region's limit); (0, "", 0) without contact."""
    if not peaks or max(peaks.values()) <= 0.0:
        return 0.0, "", 0.0
    region = max(peaks, key=lambda r: (peaks[r], -REGIONS.index(r)))
    return float(peaks[region]), region, iso_ratio(region, peaks[region])


def max_iso_ratio(peaks: dict[str, float]) -> float:
    return max((iso_ratio(r, f) for r, f in peaks.items()), default=0.0)


class PeakForceHook:
    """Largest person-robot contact force per region over a case; attach once, read ``peaks``."""

    def __init__(self, env):
        world, avatar = env.world, env.human.avatar
        self.client = world.client
        self.avatar_id = avatar.body_id
        self.robot_id = world.robot.body_id
        self.grasps = env.human.grasps  # hand -> GraspForce, updated in place by the person
        self.torso_index = avatar.link_index("torso")
        self.torso_height_m = avatar.dims.neck_base_height - avatar.dims.pelvis_top_height
        self._region = {avatar.link_index(name): LINK_REGIONS[name]
                        for name in avatar.link_names if name in LINK_REGIONS}
        self._hand_index = {hand: avatar.link_index(f"{hand}_hand") for hand in ("left", "right")}
        self.peaks: dict[str, float] = {}
        self.bump_peaks: dict[str, float] = {}
        self.sustained_peaks: dict[str, float] = {}
        self.sustained_bump_peaks: dict[str, float] = {}
        self._window_steps = max(1, round(SUSTAINED_WINDOW_S * world.config.physics_hz))
        self._recent: deque[dict[str, float]] = deque(maxlen=self._window_steps)  # the last steps' forces
        self._bumps = bump_intervals(env.script)
        world.add_pre_step_hook(self)

    def __call__(self, world) -> None:
        contacts = p.getContactPoints(bodyA=self.avatar_id, bodyB=self.robot_id, physicsClientId=self.client)
        if not contacts and not self.grasps:
            if self._recent:
                self._remember({}, self._during_bump(world.t))
            return
        sums: dict[tuple[int, str], float] = {}
        torso_pose = None
        for c in contacts:
            link, normal_n = c[3], c[9]
            if normal_n <= 0.0:
                continue
            if link == self.torso_index:
                if torso_pose is None:
                    state = p.getLinkState(self.avatar_id, link, physicsClientId=self.client)
                    torso_pose = p.invertTransform(state[4], state[5])
                local = p.multiplyTransforms(torso_pose[0], torso_pose[1], c[5], (0, 0, 0, 1))[0]
                region = torso_region(local, self.torso_height_m)
            else:
                region = self._region.get(link, "legs")
            key = (link, region)
            sums[key] = sums.get(key, 0.0) + normal_n
        for hand, grasp in self.grasps.items():
            f = grasp.last_force
            magnitude = math.sqrt(float(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]))
            key = (self._hand_index[hand], "hand")
            sums[key] = sums.get(key, 0.0) + magnitude
        step: dict[str, float] = {}  # the largest force on one link, per region
        for (_, region), force in sums.items():
            step[region] = max(step.get(region, 0.0), force)
        during_bump = self._during_bump(world.t)
        for peaks in (self.peaks, self.bump_peaks) if during_bump else (self.peaks,):
            for region, force in step.items():
                if force > peaks.get(region, 0.0):
                    peaks[region] = force
        self._remember(step, during_bump)

    def _during_bump(self, t: float) -> bool:
        return any(t0 <= t < t1 for t0, t1 in self._bumps)

    def _remember(self, step: dict[str, float], during_bump: bool) -> None:
        """Add one step's forces to the window and raise the sustained peaks with its mean."""
        recent = self._recent
        recent.append(step)  # a deque of the window's length: the oldest step drops out
        if not any(recent):
            recent.clear()  # nothing in the window: stop averaging until the next contact
            return
        n = self._window_steps  # steps before the first contact count as 0 N
        for region in {r for forces in recent for r in forces}:
            mean = sum(forces.get(region, 0.0) for forces in recent) / n
            if mean > self.sustained_peaks.get(region, 0.0):
                self.sustained_peaks[region] = mean
            if during_bump and region in step and mean > self.sustained_bump_peaks.get(region, 0.0):
                self.sustained_bump_peaks[region] = mean


def bump_intervals(script) -> tuple[tuple[float, float], ...]:
    """(start, end) of every bump of the script (s)."""
    from demo.script import Bump

    return tuple((a.t, a.t + a.duration) for a in script.actions if isinstance(a, Bump))


def rounded_peaks(peaks: dict[str, float]) -> dict[str, float]:
    return {r: round(float(peaks[r]), 3) for r in REGIONS if peaks.get(r, 0.0) > 0.0 and np.isfinite(peaks[r])}
