"""The 1 s moving window: by time, above 0.5, missing frames and missing history count as 0."""
from __future__ import annotations

import math

import pytest

from pipeline.smoothing import MovingWindowSmoother, SmoothingConfig, smooth_series


def test_window_is_by_time_not_frame_count():
    # At 4 Hz the 1 s window holds 4 frames, at 10 Hz 10: the same 0.5 s burst of ones
    # fills half the window at both rates.
    for rate in (4, 10):
        t = [i / rate for i in range(3 * rate)]
        raw = [1 if 1.0 <= ti < 1.5 else 0 for ti in t]
        means, _ = smooth_series(t, raw)
        at = {round(ti, 6): m for ti, m in zip(t, means)}
        assert at[1.25 if rate == 4 else 1.4] == pytest.approx(2 / 4 if rate == 4 else 5 / 10)
        assert at[2.5] == 0.0  # the burst has left the window


def test_frame_exactly_one_window_old_is_out():
    smoother = MovingWindowSmoother()
    smoother.update(0.0, 1)
    assert smoother.update(0.9, 0).mean == pytest.approx(1 / 3)  # never over fewer than 3 frames
    assert smoother.update(1.0, 0).mean == 0.0  # t = 0.0 is one window old


def test_a_tie_is_doubt_and_the_threshold_is_configurable():
    t, raw = [0.0, 0.25, 0.5, 0.75, 1.0], [1, 1, 1, 0, 0]
    means, intentional = smooth_series(t, raw)
    assert means[-2] == 0.75 and intentional[-2] is True
    assert means[-1] == 0.5 and intentional[-1] is False  # 2 of 4: not above 0.5, stiff
    _, intentional = smooth_series(t, raw, SmoothingConfig(threshold=0.8))
    assert intentional[-2] is False
    means, _ = smooth_series(t, raw, SmoothingConfig(window_s=0.5))
    assert means[-1] == 0.0  # only 0.5 and 0.75 left


@pytest.mark.parametrize("missing", [None, math.nan, math.inf, "x", 0.7])
def test_missing_or_non_finite_output_counts_as_unintentional(missing):
    smoother = MovingWindowSmoother()
    for t in (0.0, 0.25, 0.5, 0.75):
        smoother.update(t, 1)
    out = smoother.update(1.0, missing)  # the window holds 0.25 ... 1.0
    assert out.mean == 0.75


def test_history_the_window_does_not_have_counts_as_unintentional():
    """At the start no single frame decides: the missing part of the window counts as 0."""
    means, intentional = smooth_series([0.0, 0.25, 0.5, 0.75, 1.0], [1, 1, 1, 1, 1])
    assert means == [0.0, 0.5, 0.75, 1.0, 1.0]  # 1 of a whole window, 2 of 4, 3 of 4, ...
    assert intentional == [False, False, True, True, True]
    # at 10 Hz the first intentional frame comes as soon as 6 of the window's 10 are ones
    t = [0.1 * i for i in range(12)]
    _, intentional = smooth_series(t, [1] * 12)
    assert intentional.index(True) == 5


def test_a_brief_gaze_flick_is_hidden():
    # Intentional throughout except one raw 0 (the paper's gaze switch at t = 3.1 s).
    t = [i * 0.25 for i in range(24)]
    raw = [0 if ti == 3.0 else 1 for ti in t]
    _, intentional = smooth_series(t, raw)
    assert raw.count(0) == 1 and all(intentional[2:])  # from the first half-full window on


def test_bad_time_and_config():
    smoother = MovingWindowSmoother()
    smoother.update(1.0, 1)
    with pytest.raises(ValueError, match="must increase"):
        smoother.update(0.5, 1)
    with pytest.raises(ValueError, match="must increase"):  # the same frame again
        smoother.update(1.0, 1)
    with pytest.raises(ValueError, match="finite"):
        smoother.update(math.nan, 1)
    with pytest.raises(ValueError, match="window_s"):
        SmoothingConfig(window_s=0.0)
    with pytest.raises(ValueError, match="threshold"):
        SmoothingConfig(threshold=1.5)


def test_after_a_gap_no_single_frame_decides():
    """A stream that stops for 5 s (a camera down, a caller that skipped frames): the frames the
    window lacks count as 0, as at the start, at the rate the stream had."""
    smoother = MovingWindowSmoother()
    assert [smoother.update(0.1 * k, 1).intentional for k in range(10)][-1]
    after = [smoother.update(5.1 + 0.1 * k, 1) for k in range(7)]
    assert [o.intentional for o in after] == [False] * 5 + [True] * 2  # 6 of 10 frames, as at the start
    assert after[0].mean == pytest.approx(0.1)


def test_series_and_config_are_checked():
    with pytest.raises(ValueError, match="3 time stamps but 2 outputs"):
        smooth_series([0.0, 0.25, 0.5], [1, 1])
    with pytest.raises(ValueError, match="window_s must be a number"):
        SmoothingConfig(window_s="1")


@pytest.mark.parametrize("t0", [0.0, 1626204281.5])
def test_the_window_is_the_same_with_stamps_since_1970(t0):
    # at 1.6e9 s a double resolves 2.4e-7 s: the frame exactly 1 s old stayed in the window,
    # and two unintentional frames after eight intentional ones at 4 Hz still said intentional
    from pipeline.smoothing import MovingWindowSmoother

    smoother = MovingWindowSmoother()
    out = [smoother.update(t0 + 0.25 * i, raw) for i, raw in enumerate([1] * 8 + [0, 0, 0])]
    assert [round(o.mean, 6) for o in out[-3:]] == [0.75, 0.5, 0.25]
    assert not out[-2].intentional
    ten_hz = MovingWindowSmoother()
    means = [ten_hz.update(t0 + 0.1 * i, 1 if i < 20 else 0).mean for i in range(21)]
    assert means[-1] == pytest.approx(0.9)  # 10 frames in (t - 1 s, t], not 11


def test_a_stream_too_slow_to_fill_the_window_is_never_decided_by_one_frame():
    # eight distracted frames 1.1 s apart, then one attentive one: alone in its window, it
    # would have made the mean 1
    smoother = MovingWindowSmoother()
    for k in range(20):
        smoother.update(0.1 * k, 0)
    for k in range(8):
        smoother.update(2.0 + 1.1 * k, 0)
    out = smoother.update(2.0 + 1.1 * 8, 1)
    assert out.mean == pytest.approx(1 / 3) and out.intentional is False
    # at 2 Hz the window holds 2 frames: both must be ones (2 of 3)
    means, intentional = smooth_series([0.5 * k for k in range(6)], [0, 0, 1, 0, 1, 1])
    assert intentional == [False] * 5 + [True] and means[-1] == pytest.approx(2 / 3)
