"""The 1 s moving window: by time, threshold 0.5, missing frames count as unintentional."""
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
    assert smoother.update(0.9, 0).mean == 0.5
    assert smoother.update(1.0, 0).mean == 0.0  # t = 0.0 is one window old


def test_threshold_is_inclusive_and_configurable():
    t, raw = [0.0, 0.25, 0.5, 0.75], [1, 1, 0, 0]
    _, intentional = smooth_series(t, raw)
    assert intentional[-1] is True  # mean 0.5 >= 0.5
    _, intentional = smooth_series(t, raw, SmoothingConfig(threshold=0.6))
    assert intentional[-1] is False
    means, _ = smooth_series(t, raw, SmoothingConfig(window_s=0.5))
    assert means[-1] == 0.0  # only 0.5 and 0.75 left


@pytest.mark.parametrize("missing", [None, math.nan, math.inf, "x", 0.7])
def test_missing_or_non_finite_output_counts_as_unintentional(missing):
    smoother = MovingWindowSmoother()
    smoother.update(0.0, 1)
    out = smoother.update(0.25, missing)
    assert out.mean == 0.5


def test_a_brief_gaze_flick_is_hidden():
    # Intentional throughout except one raw 0 (the paper's gaze switch at t = 3.1 s).
    t = [i * 0.25 for i in range(24)]
    raw = [0 if ti == 3.0 else 1 for ti in t]
    _, intentional = smooth_series(t, raw)
    assert raw.count(0) == 1 and all(intentional)


def test_bad_time_and_config():
    smoother = MovingWindowSmoother()
    smoother.update(1.0, 1)
    with pytest.raises(ValueError, match="must not decrease"):
        smoother.update(0.5, 1)
    with pytest.raises(ValueError, match="finite"):
        smoother.update(math.nan, 1)
    with pytest.raises(ValueError, match="window_s"):
        SmoothingConfig(window_s=0.0)
    with pytest.raises(ValueError, match="threshold"):
        SmoothingConfig(threshold=1.5)
