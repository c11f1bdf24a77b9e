"""The sensor layer: readings keep identity and age, faults join a stream by name and window."""
import math

import numpy as np
import pytest

from demo.sensors import Reading, SensorChain, SensorSuite
from demo.sensors.faults import FAULTS, GazeEstimate, PadValues, fault_help, parse_fault
from pipeline.skeleton import Skeleton


def camera_reading(seq, t):
    return Reading("camera", seq, t, f"frame {seq}")


def test_parse_names_parameters_and_window():
    fault = parse_fault("keypoint_jitter:0.05@11-15.5")
    assert (fault.stream, fault.sigma_m, fault.t0, fault.t1) == ("pose", 0.05, 11.0, 15.5)
    assert fault.spec == "keypoint_jitter:0.05@11-15.5"
    whole = parse_fault("camera_drop")
    assert whole.t0 == -math.inf and whole.t1 == math.inf
    assert parse_fault("pad_stuck_on:right_wrist_18_sensor").pad == "right_wrist_18_sensor"
    assert len(fault_help().splitlines()) == len(FAULTS)
    tiny = parse_fault("camera_drop@1e-05-3.0")  # the sweep writes windows with repr(): exponents too
    assert (tiny.t0, tiny.t1) == (1e-05, 3.0) and parse_fault("camera_drop@1e-3-2.5e1").t1 == 25.0


@pytest.mark.parametrize("spec, message", [
    ("camera_melt", "unknown fault 'camera_melt'"),
    ("keypoint_jitter", "expected keypoint_jitter:M"),
    ("keypoint_jitter:abc", "'abc' is not a number"),
    ("keypoint_jitter:-1", "must be > 0"),
    ("camera_drop@5", "must be T0-T1"),
    ("camera_drop@6-5", "0 <= T0 < T1"),
    ("camera_drop@x-5", "'x' is not a number"),
    ("camera_drop@-1-5", "0 <= T0 < T1"),
    ("spurious_skeletons:\u00b2", "must be a whole number >= 1"),  # a digit to str.isdigit, not to int()
    ("spurious_skeletons:0", "must be a whole number >= 1"),
])
def test_bad_specs_say_what_is_wrong(spec, message):
    with pytest.raises(ValueError, match=message):
        parse_fault(spec)


def test_drop_acts_only_inside_its_window():
    chain = SensorChain("camera", [parse_fault("camera_drop@1-2")])
    delivered = [chain.push(camera_reading(k, 0.5 * k), 0.5 * k) for k in range(6)]
    assert [r is None for r in delivered] == [False, False, True, True, False, False]


def test_freeze_repeats_the_last_frame_before_the_window_with_its_identity_and_a_fresh_stamp():
    chain = SensorChain("camera", [parse_fault("camera_freeze@1-2")])
    out = [chain.push(camera_reading(k, 0.5 * k), 0.5 * k) for k in range(6)]
    assert [r.value for r in out] == ["frame 0", "frame 1", "frame 1", "frame 1", "frame 4", "frame 5"]
    assert [r.seq for r in out] == [0, 1, 1, 1, 4, 5]  # a repeated seq: the same frame again
    assert out[3].capture_t == 1.5  # ... with the stamp of now
    chain.reset()
    assert chain.push(camera_reading(9, 1.5), 1.5).value == "frame 9"  # nothing held after a reset


def test_a_fault_refuses_a_stream_it_does_not_act_on():
    with pytest.raises(ValueError, match="do not act on the camera stream"):
        SensorChain("camera", [parse_fault("gaze_loss")])
    with pytest.raises(ValueError, match="unknown sensor stream"):
        SensorChain("sonar")


def test_pad_stuck_sets_one_named_pad_and_names_an_unknown_one():
    names = ("right_wrist_18_sensor", "left_wrist_40_sensor")
    reading = Reading("pads", 1, 0.0, PadValues(np.zeros(2), names, np.zeros(2)))
    out = SensorChain("pads", [parse_fault("pad_stuck_on:left_wrist_40_sensor")]).push(reading, 0.0)
    assert out.value.values.tolist() == [0.0, 1.0] and reading.value.values.tolist() == [0.0, 0.0]
    with pytest.raises(ValueError, match="no pad named 'nose_sensor'"):
        SensorChain("pads", [parse_fault("pad_stuck_off:nose_sensor")]).push(reading, 0.0)


def test_gaze_loss_and_jitter_are_reproducible_for_a_seed():
    gaze = Reading("gaze", 1, 0.0, GazeEstimate(np.array([1.0, 2.0]), np.array([3.0, 4.0])))
    lost = SensorChain("gaze", [parse_fault("gaze_loss")]).push(gaze, 0.0)
    assert np.isnan(lost.value.head_px).all() and np.isnan(lost.value.gaze_px).all()
    skeleton = Skeleton(np.zeros((25, 2)), np.zeros((25, 3)), np.ones(25))
    pose = Reading("pose", 1, 0.0, [skeleton])

    def jittered(seed):
        suite = SensorSuite.build([parse_fault("keypoint_jitter:0.05")], seed=seed)
        return suite.push("pose", pose, 0.0).value[0].points

    assert np.array_equal(jittered(3), jittered(3)) and not np.array_equal(jittered(3), jittered(4))
    assert 0.02 < np.std(jittered(3)) < 0.08 and np.all(skeleton.points == 0.0)


def test_suite_routes_faults_and_labels_the_active_ones():
    suite = SensorSuite.build([parse_fault("camera_drop@1-2"), parse_fault("gaze_loss@1.5-3")])
    assert [f.spec for f in suite.chains["camera"].faults] == ["camera_drop@1-2"]
    assert suite.active_label(0.5) == "" and suite.active_label(1.6) == "camera_drop@1-2+gaze_loss@1.5-3"


@pytest.mark.parametrize("spec, stream", [("camera_delay:0.5", "camera"), ("pad_delay:0.5", "pads")])
def test_a_delay_delivers_what_was_captured_that_long_ago(spec, stream):
    chain = SensorChain(stream, [parse_fault(spec)])
    out = [chain.push(Reading(stream, k, 0.25 * k, k), 0.25 * k) for k in range(6)]
    assert [None if r is None else r.value for r in out] == [None, None, 0, 1, 2, 3]
    assert out[-1].capture_t == 0.75  # its age shows: perception refuses what is too old


def test_a_dead_arm_bus_keeps_its_last_values_and_their_old_times():
    names = ("right_wrist_18_sensor", "left_wrist_40_sensor")
    chain = SensorChain("pads", [parse_fault("arm_bus_dead:right@1-9")])
    chain.push(Reading("pads", 1, 0.5, PadValues(np.array([1.0, 0.0]), names, np.array([0.4, 0.3]))), 0.5)
    out = chain.push(Reading("pads", 2, 2.0, PadValues(np.array([0.0, 1.0]), names, np.array([1.9, 1.8]))), 2.0)
    assert out.value.values.tolist() == [1.0, 1.0] and out.value.capture_t.tolist() == [0.4, 1.8]


def test_gaze_bias_rotates_about_the_head():
    gaze = Reading("gaze", 1, 0.0, GazeEstimate(np.array([10.0, 10.0]), np.array([20.0, 10.0])))
    out = SensorChain("gaze", [parse_fault(f"gaze_bias:{np.pi / 2}")]).push(gaze, 0.0)
    assert np.allclose(out.value.gaze_px, [10.0, 20.0]) and np.allclose(out.value.head_px, [10.0, 10.0])


def test_pose_faults_lift_add_and_impersonate():
    from pipeline.skeleton import KEYPOINT_INDEX

    user = Skeleton(np.zeros((25, 2)), np.tile([1.0, -0.3, 1.0], (25, 1)) + np.arange(25)[:, None] * 0.01,
                    np.full(25, 0.8))
    reading = Reading("pose", 1, 0.0, [user])
    lifted = SensorChain("pose", [parse_fault("keypoint_jump:right_wrist:0.64")]).push(reading, 0.0).value[0]
    k = KEYPOINT_INDEX["right_wrist"]
    assert lifted.points[k, 2] == pytest.approx(user.points[k, 2] + 0.64)
    ghosts = SensorChain("pose", [parse_fault("spurious_skeletons:3")]).push(reading, 0.0).value
    assert len(ghosts) == 4 and all(np.ptp(g.points, axis=0).max() < 0.3 for g in ghosts[1:])
    crowd = SensorChain("pose", [parse_fault("bystander")]).push(reading, 0.0).value
    stranger = crowd[1]  # the user's shape moved along the table, fully seen: select_user prefers it
    assert len(crowd) == 2 and np.allclose(stranger.points - user.points, (-0.3, -0.9, 0.0))
    assert stranger.n_detected == 25 and stranger.total_score > user.total_score
