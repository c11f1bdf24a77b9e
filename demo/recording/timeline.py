"""The timeline plot of a demonstration run, after the paper's Fig. 7b.

Stacked panels over time: the reduced features d' and alpha', the interaction force, the
end-effector position (relative to its start, so centimetre motions stay visible) and speed,
the reduced classifier's raw and smoothed output with the 0.5 threshold, and the full-feature
classifier beside it. Green bands mark the periods the ground truth calls intentional; dashed
lines mark the scenario's events A-E; a grey strip atop the force panel marks when the arm was
stiff (the safety stop acting); hatched bands mark the sensor faults acting (``fault`` in
frames.csv), named atop the first panel. Case 1 and Case 2 sit in two columns with shared axes.
"""
from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure  # used without pyplot: Agg rendering, no display, no global state
from matplotlib.patches import Patch

from demo.safety import Case
from demo.recording.records import FrameRecord

THRESHOLD = 0.5
TRUTH_COLOUR = "#b8e6b8"
FAULT_COLOUR = "tab:orange"
PANELS = ("features", "force", "position", "speed", "reduced", "full")


def _column(records: Sequence[FrameRecord], name: str) -> np.ndarray:
    return np.array([getattr(r, name) for r in records], dtype=float)


def true_intervals(records: Sequence[FrameRecord]) -> list[tuple[float, float]]:
    """(start, end) time intervals where the ground truth is intentional.

    A true frame covers the time up to the next frame, so single-frame periods still show.
    """
    t = [r.t for r in records]
    intervals: list[tuple[float, float]] = []
    for i, r in enumerate(records):
        if not r.ground_truth:
            continue
        end = t[i + 1] if i + 1 < len(t) else t[i] + (t[i] - t[i - 1] if i else 0.0)
        if intervals and intervals[-1][1] == t[i]:
            intervals[-1] = (intervals[-1][0], end)
        else:
            intervals.append((t[i], end))
    return intervals


def fault_intervals(records: Sequence[FrameRecord]) -> list[tuple[float, float, str]]:
    """(start, end, faults) where the same sensor faults act (``fault`` non-empty), each frame
    covering the time up to the next one, as :func:`true_intervals`."""
    intervals: list[tuple[float, float, str]] = []
    for i, r in enumerate(records):
        if not r.fault:
            continue
        end = records[i + 1].t if i + 1 < len(records) else r.t + (r.t - records[i - 1].t if i else 0.0)
        if intervals and intervals[-1][1] == r.t and intervals[-1][2] == r.fault:
            intervals[-1] = (intervals[-1][0], end, r.fault)
        else:
            intervals.append((r.t, end, r.fault))
    return intervals


def _draw_case(axes, records: Sequence[FrameRecord], events: Mapping[str, float], case_title: str) -> None:
    t = _column(records, "t")
    faults = fault_intervals(records)
    for ax in axes:
        for start, end in true_intervals(records):
            ax.axvspan(start, end, color=TRUTH_COLOUR, alpha=0.6, lw=0, zorder=0)
        for start, end, _ in faults:
            ax.axvspan(start, end, facecolor="none", edgecolor=FAULT_COLOUR, hatch="//", alpha=0.5, lw=0, zorder=1)
        for letter, time in events.items():
            ax.axvline(time, color="0.35", ls="--", lw=0.9, zorder=2)
    for k, (start, end, name) in enumerate(faults):  # staggered: neighbouring windows' labels overlapped
        axes[0].annotate(name, ((start + end) / 2, 0.02 + 0.11 * (k % 3)), xycoords=("data", "axes fraction"),
                         ha="center", va="bottom", fontsize=7, color=FAULT_COLOUR, clip_on=True, parse_math=False)
    for letter, time in events.items():
        axes[0].annotate(letter, (time, 1.0), xycoords=("data", "axes fraction"), xytext=(0, 3),
                         textcoords="offset points", ha="center", va="bottom", fontsize=11, fontweight="bold",
                         parse_math=False)
    # a scenario's own words are shown as written: "$" in a title is no mathtext
    axes[0].set_title(case_title, fontsize=12, pad=18, parse_math=False)

    ax = axes[0]
    ax.plot(t, _column(records, "d"), color="tab:blue", lw=1.6, label="d' (hand distance)")
    ax.plot(t, _column(records, "alpha"), color="tab:orange", lw=1.6, label="α' (gaze angle)")
    ax.set_ylim(-0.05, 1.05)
    ax.set_ylabel("feature")

    axes[1].plot(t, _column(records, "force_n"), color="tab:red", lw=1.4, label="interaction force")
    stiff = np.array([r.stiffness == "stiff" for r in records])
    if np.any(stiff):  # a strip along the top: when the arm was stiff (the safety stop acting)
        axes[1].fill_between(t, 0.9, 1.0, where=stiff, step="post", transform=axes[1].get_xaxis_transform(),
                             color="0.3", alpha=0.5, lw=0, label="arm stiff")
    axes[1].set_ylabel("force (N)")

    positions = np.column_stack([_column(records, n) for n in ("ee_x_m", "ee_y_m", "ee_z_m")])
    if len(records):
        positions = positions - positions[0]
    for k, (axis, colour) in enumerate(zip("xyz", ("tab:red", "tab:green", "tab:blue"))):
        axes[2].plot(t, positions[:, k], color=colour, lw=1.4, label=f"{axis}")
    axes[2].set_ylabel("EE pos. −\nstart (m)")

    axes[3].plot(t, _column(records, "ee_speed_mps"), color="tab:purple", lw=1.4)
    axes[3].set_ylabel("EE speed\n(m/s)")

    ax = axes[4]
    ax.step(t, _column(records, "raw"), where="post", color="0.2", lw=1.0, label="raw")
    ax.plot(t, _column(records, "smoothed"), color="tab:blue", lw=1.8, label="smoothed (1 s)")
    ax.axhline(THRESHOLD, color="tab:red", ls=":", lw=1.2, label="threshold 0.5")
    invalid = [r.t for r in records if not r.valid]
    if invalid:
        ax.plot(invalid, np.full(len(invalid), -0.08), "x", color="tab:red", ms=4, label="perception invalid")
    ax.set_ylim(-0.15, 1.1)
    ax.set_ylabel("reduced\nfeatures")

    ax = axes[5]
    raw_full = _column(records, "raw_full")
    if np.any(np.isfinite(raw_full)):
        ax.step(t, raw_full, where="post", color="0.6", lw=1.4, label="raw (full)")
        decision = np.array([np.nan if r.intentional_full is None else float(r.intentional_full) for r in records])
        ax.step(t, decision, where="post", color="0.25", lw=1.0, ls="--", label="decision (full)")
    else:
        ax.text(0.5, 0.5, "full-feature classifier not recorded", transform=ax.transAxes,
                ha="center", va="center", color="0.4")
    ax.axhline(THRESHOLD, color="tab:red", ls=":", lw=1.2)
    ax.set_ylim(-0.15, 1.1)
    ax.set_ylabel("full\nfeatures")
    ax.set_xlabel("time (s)")


def _case_title(records: Sequence[FrameRecord], default_safety: str) -> str:
    """The column's title from what the records say (a lone Case 2 stays Case 2)."""
    return Case.from_switch(records[0].safety if records else default_safety).label


def build_timeline_figure(
    records_case1: Sequence[FrameRecord],
    records_case2: Sequence[FrameRecord] | None,
    events: Mapping[str, float],
    title: str,
) -> Figure:
    """The timeline figure (one column per case, one row per entry of `PANELS`)."""
    cases = [(_case_title(records_case1, "on"), records_case1)]
    if records_case2 is not None:
        cases.append((_case_title(records_case2, "off"), records_case2))
    n_cols = len(cases)
    fig = Figure(figsize=(6.5 * n_cols, 11.0))
    axes = fig.subplots(
        len(PANELS), n_cols, sharex=True, sharey="row", squeeze=False,
        gridspec_kw={"height_ratios": (1.2, 1, 1, 0.8, 1, 0.8)},
    )
    for col, (case_title, records) in enumerate(cases):
        _draw_case(axes[:, col], records, events, case_title)
        for ax in axes[:, col]:
            ax.grid(True, color="0.9", lw=0.6)
            ax.tick_params(labelsize=9)
        if col > 0:
            for ax in axes[:, col]:
                ax.set_ylabel("")
    for row in (0, 1, 2, 4, 5):
        handles, labels = axes[row, -1].get_legend_handles_labels()
        if handles:
            axes[row, -1].legend(handles, labels, loc="upper right", fontsize=8, framealpha=0.85)
    legend = [Patch(color=TRUTH_COLOUR, label="intentional (ground truth)")]
    if any(r.fault for _, records in cases for r in records):
        legend.append(Patch(facecolor="none", edgecolor=FAULT_COLOUR, hatch="//", label="sensor fault acting"))
    fig.legend(handles=legend, loc="upper right", fontsize=9, frameon=False, ncol=len(legend))
    fig.suptitle(title, fontsize=14, x=0.02, ha="left", parse_math=False)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return fig


def plot_timeline(
    records_case1: Sequence[FrameRecord],
    records_case2: Sequence[FrameRecord] | None,
    events: Mapping[str, float],
    path_png: str | Path,
    title: str,
    dpi: int = 100,
) -> Path:
    """Write the timeline PNG (Case 2 column only when its records are given)."""
    if not records_case1:
        raise ValueError(f"{path_png}: no frame records to plot for Case 1")
    path_png = Path(path_png)
    path_png.parent.mkdir(parents=True, exist_ok=True)
    build_timeline_figure(records_case1, records_case2, events, title).savefig(path_png, dpi=dpi)
    return path_png
