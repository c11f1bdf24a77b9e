"""The paper's key decision for the demonstrator: when the arm may yield to a touch, per case
(the rule itself is :func:`pipeline.decision.arm_compliant`, which a real robot calls too).

Two cases are compared throughout the project (paper, Section VI-B):

- **Case 1, safety stop on**: the arm is compliant only while a pad reads a touch *and* the
  smoothed classifier output says it is intentional; otherwise it stiffens and resists. (The
  paper lets stiffness follow the smoothed output alone; requiring the touch as well stops the
  arm drifting through the smoothing's tail after the user lets go.)
  A camera input that failed (lost, seen before, too old) stiffens it at once, whatever the
  window holds.
- **Case 2, safety stop off**: the arm is compliant whenever a touch pad reads a touch, which is
  what a robot without intention recognition does.

:class:`Case` is the one type that names them: the CLI's ``--safety on|off``, the output file
stems ``case1``/``case2``, the ``safety`` column of ``frames.csv``, and the labels of videos,
plots and the GUI all come from it. :func:`arm_compliant` is the policy of every run, recording
and plot; change the rule in ``pipeline/decision.py``.
"""
from __future__ import annotations

from enum import Enum

from pipeline import decision


class Case(Enum):
    SAFETY_ON = "case1"
    SAFETY_OFF = "case2"

    @property
    def file_stem(self) -> str:
        """``case1`` / ``case2``: output file names and summary keys."""
        return self.value

    @property
    def safety_stop(self) -> bool:
        return self is Case.SAFETY_ON

    @property
    def switch(self) -> str:
        """``on`` / ``off``: the CLI's ``--safety`` and the ``safety`` column of ``frames.csv``."""
        return "on" if self.safety_stop else "off"

    @property
    def label(self) -> str:
        """What videos and plots print above the case."""
        return "Case 1: safety stop on" if self.safety_stop else "Case 2: safety stop off"

    @property
    def short_label(self) -> str:
        """What the GUI's status line prints."""
        return "on (Case 1)" if self.safety_stop else "off (Case 2)"

    def toggled(self) -> Case:
        return Case.SAFETY_OFF if self.safety_stop else Case.SAFETY_ON

    @classmethod
    def from_switch(cls, value: str) -> Case:
        for case in cls:
            if case.switch == value:
                return case
        raise ValueError(f"safety must be 'on' or 'off', got {value!r}")

    @classmethod
    def from_file_stem(cls, value: str) -> Case:
        try:
            return cls(value)
        except ValueError:
            raise ValueError(f"case must be one of {CASE_STEMS}, got {value!r}") from None

    @classmethod
    def from_safety_stop(cls, on: bool) -> Case:
        return cls.SAFETY_ON if on else cls.SAFETY_OFF


CASES = (Case.SAFETY_ON, Case.SAFETY_OFF)
CASE_STEMS = tuple(c.file_stem for c in CASES)
SAFETY_SWITCHES = tuple(c.switch for c in CASES)


def arm_compliant(case: Case, intentional: bool, touched: bool, inputs_arrived: bool = True) -> bool:
    """Whether the arm yields at this pipeline frame, in this case: the rule of
    :func:`pipeline.decision.arm_compliant` (touched, intentional, inputs arrived)."""
    return decision.arm_compliant(case.safety_stop, intentional, touched, inputs_arrived)
