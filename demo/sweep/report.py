"""``report.png``: per fault, Case 1 beside Case 2 (means with 95 % intervals): unsafe-follow time
(all of it, and the pushed part beyond the designed delay), false stops as a share of the
intentional time stacked by cause, the tool-workpiece contact rate; and the distribution of the
stiffen latency per fault and case."""
from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from demo.safety import CASE_STEMS, CASES
from demo.sweep.metrics import FALSE_STOP_CAUSES
from demo.sweep.summary import Pair, latency_events

COLOURS = {"case1": "#2b8a3e", "case2": "#c92a2a"}


def _bars(ax, summary: dict, faults: Sequence[str], metric: str, key: str, title: str, unit: str) -> None:
    x = np.arange(len(faults))
    width = 0.38
    for k, case in enumerate(CASES):
        stem = case.file_stem
        values, low, high = [], [], []
        for fault in faults:
            stat = summary["faults"][fault][stem][metric]
            v = stat.get(key)
            v = 0.0 if v is None else v
            lo, hi = stat.get("ci95") or (v, v)
            values.append(v)
            low.append(max(0.0, v - max(lo, 0.0)))  # every figure here is >= 0
            high.append(max(0.0, hi - v))
        ax.bar(x + (k - 0.5) * width, values, width, yerr=[low, high], capsize=3, color=COLOURS[stem],
               label=case.label)
    _axis(ax, faults, title, unit)


def _axis(ax, faults: Sequence[str], title: str, unit: str) -> None:
    """A per-fault panel's ticks, title, label and grid."""
    ax.set_xticks(np.arange(len(faults)), faults, rotation=30, ha="right", fontsize=7)
    ax.set_title(title)
    ax.set_ylabel(unit)
    ax.grid(axis="y", alpha=0.3)


CAUSE_SHADES = (1.0, 0.7, 0.45, 0.25)  # alpha per cause, in FALSE_STOP_CAUSES order


def _false_stop_causes(ax, summary: dict, faults: Sequence[str]) -> None:
    """False stops as a share of the intentional time, each case's bar stacked by cause."""
    x = np.arange(len(faults))
    width = 0.38
    for k, case in enumerate(CASES):
        stem = case.file_stem
        bottom = np.zeros(len(faults))
        for (cause, label), alpha in zip(FALSE_STOP_CAUSES.items(), CAUSE_SHADES):
            share = np.array([summary["faults"][f][stem]["false_stop_by_cause_fraction"][cause] for f in faults])
            ax.bar(x + (k - 0.5) * width, share, width, bottom=bottom, color=COLOURS[stem], alpha=alpha,
                   edgecolor="white", linewidth=0.5, label=label if k == 0 else None)
            bottom += share
    _axis(ax, faults, "false stops (stiff, intentional) by cause", "share of the intentional time")
    ax.set_ylim(0, 1.0)
    ax.legend(fontsize=7, loc="upper left", ncol=2, title="Case 1 (left bars; Case 2 alike, in red)",
              title_fontsize=7)


def _latencies(ax, pairs: Sequence[Pair], faults: Sequence[str], end_s: float | None = None) -> None:
    data, positions, colours, labels = [], [], [], []
    missed_text = []
    for i, fault in enumerate(faults):
        for k, case in enumerate(CASES):
            stem = case.file_stem
            events, _ = latency_events([p for p in pairs if p.fault == fault], stem, "stiffen", end_s=end_s)
            found = [v for v in events if v is not None]
            data.append(found)
            positions.append(i + (k - 0.5) * 0.38)
            colours.append(COLOURS[stem])
            missed_text.append((positions[-1], len(events) - len(found), len(events)))
        labels.append(fault)
    shown = [k for k, d in enumerate(data) if len(d)]
    if shown:
        boxes = ax.boxplot([data[k] for k in shown], positions=[positions[k] for k in shown], widths=0.3,
                           patch_artist=True, showfliers=False, whis=(5, 95))
        for box, k in zip(boxes["boxes"], shown):
            box.set_facecolor(colours[k])
            box.set_alpha(0.45)
    for d, pos, colour in zip(data, positions, colours):
        ax.plot(np.full(len(d), pos), d, ".", color=colour, alpha=0.7, markersize=4)
    ax.set_ylim(bottom=0.0, top=max([1.2] + [max(d) * 1.35 for d in data if len(d)]))
    top = ax.get_ylim()[1]
    for pos, missed, n in missed_text:  # upright, one per box, so that 14 faults x 2 cases do not overlap
        ax.text(pos, top, f"{missed}/{n} missed", ha="center", va="top", fontsize=6, rotation=90)
    ax.axhline(0.7, color="k", ls="--", lw=0.8, label="goal: median 0.7 s")
    ax.axhline(1.0, color="k", ls=":", lw=0.8, label="goal: p95 1.0 s")
    ax.set_xticks(np.arange(len(faults)), labels, rotation=30, ha="right", fontsize=7)
    ax.set_title("stiffen latency (box: quartiles, whiskers p5-p95)")
    ax.set_ylabel("s")
    ax.legend(fontsize=7, loc="center right")
    ax.grid(axis="y", alpha=0.3)


def write_report(path: Path, summary: dict, pairs: Sequence[Pair], faults: Sequence[str]) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5))
    _bars(axes[0, 0], summary, faults, "unsafe_follow_s", "mean", "unsafe follow (compliant, unintentional)",
          "s per episode")
    _bars(axes[0, 1], summary, faults, "unsafe_follow_pushed_excess_s", "mean",
          "pushed unsafe follow beyond the 1 s designed delay", "s per episode")
    if all(summary["faults"][f][c].get("false_stop_by_cause_fraction") for f in faults for c in CASE_STEMS):
        _false_stop_causes(axes[0, 2], summary, faults)
    else:  # a sweep from before the causes were recorded
        _bars(axes[0, 2], summary, faults, "false_stop_s", "mean", "false stops (stiff, intentional)", "s per episode")
    _bars(axes[1, 0], summary, faults, "tool_workpiece_contact", "rate", "tool-workpiece contact", "share of episodes")
    axes[1, 0].set_ylim(0, 1.05)
    _latencies(axes[1, 1], pairs, faults, summary["settings"].get("seconds"))
    _bars(axes[1, 2], summary, faults, "peak_force_ratio_iso", "mean",
          "peak contact force / ISO/TS 15066 transient limit", "ratio")
    axes[0, 0].legend(fontsize=8, loc="upper left")
    s = summary["settings"]
    n = {f: summary["faults"][f]["n"] for f in faults}
    if len(n) <= 4:
        which = ", ".join(f"{f} (n={k})" for f, k in n.items())
    else:  # a list of every fault would run off the figure
        low, high = min(n.values()), max(n.values())
        which = f"{len(n)} fault settings, n={low}" + (f"-{high}" if high != low else "") + " paired episodes each"
    fig.suptitle(f"phri-demo sweep: {which}; {s['seconds']:g} s episodes, "
                 f"physics {s['physics_hz']:g} Hz, pipeline {s['pipeline_hz']:g} Hz, seed {s['seed']}")
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
