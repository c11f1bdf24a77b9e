"""The guidance demonstration acted out by the smallest and the largest build, both cases, the
robot's own classifier: the tool reaches the workpiece only without the safety stop."""
from __future__ import annotations

from dataclasses import replace

import pytest

from demo.case import CaseConfig, run_case
from demo.classifier import train_robot_model
from demo.human.builds import BUILDS
from demo.safety import Case
from demo.scenarios import load

SMALLEST = min(BUILDS, key=lambda name: BUILDS[name].stature_m)
LARGEST = max(BUILDS, key=lambda name: BUILDS[name].stature_m)


@pytest.fixture(scope="module")
def model():
    return train_robot_model(None)  # as run_one_case trains it


@pytest.mark.parametrize("build", [SMALLEST, LARGEST])
@pytest.mark.parametrize("case", [Case.SAFETY_OFF, Case.SAFETY_ON])
def test_distracted_guidance_for_the_smallest_and_largest_build(build, case, model):
    scenario = replace(load("distracted_guidance"), build=build)
    result = run_case(scenario, CaseConfig(case=case, video=None, progress=False), model)
    assert any(r.gamma == 1.0 for r in result.records)  # the hand's pad read the grasp
    assert bool(result.tool_contacts) == (case is Case.SAFETY_OFF)
