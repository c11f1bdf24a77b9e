"""When the arm yields: the paper's decision, with this project's fail-safe rules.

Robot-agnostic (a bool for the safety stop, not the demonstrator's ``Case``), so a real robot's
controller calls the same rule as the simulation (``demo.safety.arm_compliant`` wraps it).
"""
from __future__ import annotations

import numpy as np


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
    stop_off = isinstance(safety_stop, (bool, np.bool_, int, float)) and safety_stop == 0
    if not stop_off:  # only a plain False (or 0) turns the stop off: None or NaN keep it on
        return _yes(intentional) and _yes(touched) and _yes(inputs_arrived)
    return _yes(touched)


def _yes(value) -> bool:
    """True only for a real yes (True, or a number equal to 1): NaN, None or "false" are doubt,
    and doubt keeps the arm stiff (``bool(nan)`` is True: a NaN touch would have yielded)."""
    try:
        return bool(value == 1) and not isinstance(value, str)
    except (TypeError, ValueError):
        return False
