"""Does one frame set the data's distance scale? A check of a generated data set.

d_max is the largest hand-to-pad distance of the touch frames (the paper's scaling), so one bad
frame can set it: a false skeleton on the floor 3.5 m away, taken for the user, once made it
3.53 m where the rest of the touches reached 1.07 m, and every d' shrank to a third (sim-to-real
F1 43 %). In healthy data the largest touch distance lies within a few per cent of the 99th
percentile (1.27 against 1.23 m for the default data), so a scaled d' whose 99th percentile
is far below 1 points at a lone maximum.
"""
from __future__ import annotations

import numpy as np

from pipeline.feature_sets import DATASET_COLUMNS

TS, HP = DATASET_COLUMNS.index("TS"), DATASET_COLUMNS.index("HP")
MIN_TOUCH_FRAMES = 100  # fewer, and the 99th percentile says little
LONE_RATIO = 1.5  # d_max this many times the 99th percentile of the touch distances


def lone_distance_maximum(X: np.ndarray, episodes=None, t=None) -> str | None:
    """A one-line note when the touch frames' scaled d' (column HP) reaches 1 in a frame or two
    while their 99th percentile stays below 1 / ``LONE_RATIO``; None otherwise. ``episodes`` and
    ``t`` (the sidecar's) name the frame."""
    X = np.asarray(X, dtype=float)
    touch = X[:, TS] == 1
    d = X[touch, HP]
    if d.size < MIN_TOUCH_FRAMES:
        return None
    p99 = float(np.percentile(d, 99))
    if p99 * LONE_RATIO >= 1.0:
        return None
    where = ""
    if episodes is not None and t is not None:
        i = np.flatnonzero(touch)[int(np.argmax(d))]
        where = f" (episode {episodes[i]} at {float(t[i]):.3f} s)"
    return (f"the distance scale d_max comes from one frame{where}: the touch frames' 99th percentile of "
            f"d' is {p99:.2f} of it; check that frame's skeleton (a keypoint far from the person?) "
            "before training on this data")
