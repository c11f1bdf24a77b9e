"""Randomized interaction episodes in the spirit of the paper's training videos (Sec. III-A).

The paper trained on 37 videos of 20 s in which five people touched Baxter "at random": guiding
an arm freely, touching with and without attention, bumping it with other body parts. This
module draws such episodes. One episode is one person (a body build) standing somewhere in the
camera's view in front of the robot and doing a few *interactions*, with idle time between:

- ``guide``: reach a link, grasp it, guide the arm freely (back-and-forth pushes), watching the
  hand, the tool or the workpiece, with glances between them; intentional while held.
- ``distracted``: the same, but in the middle of the touch the eyes go elsewhere while the hand
  keeps pushing; sometimes they come back (intentional again), sometimes the hand lets go first.
- ``blind``: reach and hold while looking away from the start (unintentional).
- ``other_hand``: hold with one hand while watching the other, raised hand (unintentional: the
  paper's reason for gating the hands' gaze angles).
- ``brush``: reach past a link so that the forearm or wrist brushes it (an arm contact, no
  grasp; unintentional).
- ``bump``: torso or upper arm (elbow) pressed into a link, looking at the task or away
  (unintentional; the paper's Fig. 8).

A plan (:class:`EpisodePlan`) is plain data: the build, the time-stamped :class:`demo.script.Script`
calls and the interaction segments. ``plan.script(seed)`` builds the script (the seed only
drives the script's own small jitters), ``plan.scenario(name)`` wraps it for
:class:`demo.env.CellEnv`. Everything random comes from the generator given to
:func:`plan_episode`, so one seed gives one episode.

Attention (the script's ``task_pois``): the tool tip, the workpiece, the screen and the robot
links the person grasps (looking at the grasped link is looking at the touching hand). The
person's own hands are *not* task targets: a grasp while looking at the other hand is
unintentional, and looking at the touching hand is written as looking at the link it holds.

Where things are: every number of the draws in :mod:`demo.dataset.episode_config`, the steps the
kinds share (walking, the eyes, the approach-reach-grasp-push-release of a held link) in
:mod:`demo.dataset.timeline`, the kinds in :mod:`demo.dataset.kinds`, the plan records in
:mod:`demo.dataset.plans`; the cell's pad centres and task points come from the simulated world
(:mod:`demo.cell.landmarks`).
"""
from __future__ import annotations

import numpy as np

from .episode_config import (KINDS, Attention, BlindKind, BrushKind, BumpKind, DistractedKind, Distraction,
                             EpisodeConfig, EpisodeMix, Holding, OtherHandKind, Pushing, Walking)
from .kinds import BUMP_LINKS, BUMP_PARTS, INTERACTIONS, idle
from .plans import EpisodePlan, ScriptCall, Segment
from .timeline import GRASP_LINKS, TASK_POIS, Timeline, ready_points_m

__all__ = ["KINDS", "TASK_POIS", "GRASP_LINKS", "BUMP_LINKS", "BUMP_PARTS", "EpisodeConfig", "EpisodeMix",
           "Walking", "Attention", "Distraction", "Holding", "Pushing", "DistractedKind", "BlindKind",
           "OtherHandKind", "BrushKind", "BumpKind", "EpisodePlan", "ScriptCall", "Segment", "plan_episode",
           "ready_points_m"]


def plan_episode(rng: np.random.Generator, config: EpisodeConfig | None = None) -> EpisodePlan:
    """Draw one episode."""
    c = config or EpisodeConfig()
    tl = Timeline(rng, c)
    tl.call(0.0, "stand_at", tl.xy, yaw=tl.yaw)
    idle(tl, c.lead_in_s)
    probabilities = c.mix.probabilities()
    while tl.t < c.duration_s - c.last_start_s:
        INTERACTIONS[KINDS[int(rng.choice(len(KINDS), p=probabilities))]](tl)
        idle(tl, c.idle_s)
    # the episode may end in the middle of an interaction, as a 20 s video would
    calls = tuple(sorted((x for x in tl.calls if x.t < c.duration_s), key=lambda x: x.t))
    segments = tuple(Segment(s.start_s, min(s.end_s, c.duration_s), s.kind, s.detail)
                     for s in tl.segments if s.start_s < c.duration_s)
    task_pois = TASK_POIS + tuple(sorted(tl.grasped_links))
    faults = tuple(f for t0, f in sorted(tl.faults) if t0 < c.duration_s)
    return EpisodePlan(tl.build, c.duration_s, task_pois, c.fixation_jitter_rad, calls, segments, faults)
