"""When the arm yields: the paper's decision, with this project's fail-safe rules.

Robot-agnostic (a bool for the safety stop, not the demonstrator's ``Case``), so a real robot's
controller calls the same rule as the simulation (``demo.safety.arm_compliant`` wraps it).
"""
from __future__ import annotations


def arm_compliant(safety_stop: bool, intentional: bool, touched: bool, inputs_arrived: bool = True) -> bool:
    """Whether the arm yields at this pipeline frame.

    - ``intentional``: the smoothed classifier output (``IntentionEstimate.intentional``);
    - ``touched``: a pad reads a touch now (False when unknown: a stale pad is no touch);
    - ``inputs_arrived``: the frame's inputs came, fresh (False: a camera frame lost, seen
      before or too old, :mod:`pipeline.freshness`; or the frame was refused).

    With the safety stop on the arm yields only while touched, to a touch the window calls
    intentional, on a frame whose inputs arrived: a failed input stiffens it at once, whatever
    the window still holds (the window's evidence is about the past). A frame that arrived but in
    which perception found no hand or gaze only counts as unintentional in the window: that is
    a third of the touch frames in the simulation, and stiffening at each would stutter.
    Without the safety stop the arm follows every touch the pads read.
    """
    if safety_stop:
        return bool(intentional) and bool(touched) and bool(inputs_arrived)
    return bool(touched)
