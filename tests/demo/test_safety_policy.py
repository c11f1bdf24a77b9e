"""The paper's decision as one function: when the arm yields, in each case (touched or not)."""
import pytest

from demo.safety import CASE_STEMS, CASES, SAFETY_SWITCHES, Case, arm_compliant


@pytest.mark.parametrize("intentional", [True, False])
@pytest.mark.parametrize("touched", [True, False])
def test_case1_yields_only_to_an_intentional_touch(intentional, touched):
    assert arm_compliant(Case.SAFETY_ON, intentional, touched) is (intentional and touched)


@pytest.mark.parametrize("intentional", [True, False])
def test_case2_is_compliant_exactly_while_touched(intentional):
    assert arm_compliant(Case.SAFETY_OFF, intentional, True) is True
    assert arm_compliant(Case.SAFETY_OFF, intentional, False) is False  # no touch: stiff


@pytest.mark.parametrize("intentional", [True, False])
@pytest.mark.parametrize("touched", [True, False])
def test_a_failed_input_stiffens_case1_whatever_the_window_says(intentional, touched):
    assert arm_compliant(Case.SAFETY_ON, intentional, touched, inputs_arrived=False) is False
    # Case 2 decides on the pads alone: a camera input it never reads changes nothing
    assert arm_compliant(Case.SAFETY_OFF, intentional, touched, inputs_arrived=False) is touched


def test_one_type_names_the_case_everywhere():
    assert CASE_STEMS == ("case1", "case2") and SAFETY_SWITCHES == ("on", "off")
    for case in CASES:
        assert Case.from_switch(case.switch) is case
        assert Case.from_file_stem(case.file_stem) is case
        assert Case.from_safety_stop(case.safety_stop) is case
        assert case.toggled().toggled() is case and case.toggled() is not case
    assert Case.SAFETY_ON.label == "Case 1: safety stop on" and Case.SAFETY_OFF.label == "Case 2: safety stop off"
    with pytest.raises(ValueError, match="'on' or 'off'"):
        Case.from_switch("maybe")
    with pytest.raises(ValueError, match="case must be one of"):
        Case.from_file_stem("case3")
