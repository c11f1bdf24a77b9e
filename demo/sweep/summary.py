"""``summary.json``: per fault and case, means with 95 % confidence intervals, the latency
distributions, and the goals the sweep measures (reported, never tuned for).

Only complete pairs count (both cases of an episode under a fault). Means carry a Student-t
interval (none below two episodes); rates a Wilson score interval. A latency event the arm never
answered within its period (missed) counts as infinitely late in the quantiles, so a p95 of
``null`` says more than 5 % were missed; ``detected_median_s`` is the median of the answered ones.
An event whose period lasted less than ``CENSOR_S`` (the smoothing's 1 s design delay) is
*censored*, answered or not: the episode's end, or the script's next change of intent, came
before an answer was due. Censored events are counted apart and left out of the quantiles (all
of them, not only the unanswered ones, which would bias the quantiles low); the goals also give
the raw figure, every event counted and the unanswered ones as missed. Details from before the
period length was recorded censor by the old rule (unanswered, less than ``CENSOR_S`` before the
episode's end).

False stops are also given by cause (``false_stop_by_cause_fraction``, fractions of the
intentional time: no touch sensed, frame unperceived, smoothing window, classifier) and beyond
the design delay (``false_stop_beyond_delay_fraction``), as :mod:`demo.sweep.metrics` defines them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from demo.safety import CASE_STEMS
from demo.sweep.metrics import DESIGNED_DELAY_S, FALSE_STOP_CAUSES

CENSOR_S = DESIGNED_DELAY_S

MEAN_COLUMNS = ("unsafe_follow_s", "unsafe_follow_pushed_s", "unsafe_follow_pushed_excess_s", "false_stop_s",
                "stiffen_latency_s", "regain_latency_s", "ee_travel_unintentional_m", "peak_force_n",
                "peak_force_ratio_iso", "invalid_fraction", "errors")
SUM_COLUMNS = ("unsafe_follow_s", "unsafe_follow_pushed_s", "unsafe_follow_pushed_excess_s", "false_stop_s")
GOALS = {
    "excess_ratio_max": 0.05, "stiffen_median_max_s": 0.7, "stiffen_p95_max_s": 1.0, "regain_median_max_s": 1.0,
    "false_stop_fraction_max": 0.15, "throughput_min_pairs_per_min": 15.0, "distracted_hit_rate_max": 0.05,
}
DISTRACTED_KIND = "distracted"  # the planner's kind: the eyes leave the task while the hand pushes on


@dataclass
class Pair:
    episode: int
    fault: str
    rows: dict[str, dict]      # case stem -> CSV row
    details: dict[str, dict]   # case stem -> details record ({} if missing)


def pairs_from(rows: dict, details: dict, keys: Iterable[tuple]) -> list[Pair]:
    """Complete pairs among ``keys`` ((episode, seed, fault) of the sweep asked for)."""
    out = []
    for episode, seed, fault in keys:
        got = {c: rows.get((episode, seed, fault, c)) for c in CASE_STEMS}
        if all(got.values()):
            out.append(Pair(episode, fault, got, {c: details.get((episode, seed, fault, c), {}) for c in CASE_STEMS}))
    return out


def mean_ci(values: Sequence) -> dict:
    x = np.array([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if x.size == 0:
        return {"mean": None, "ci95": None, "n": 0}
    mean = float(x.mean())
    if x.size < 2:
        return {"mean": mean, "ci95": None, "n": 1}
    from scipy.stats import t as student_t

    half = float(student_t.ppf(0.975, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size))
    return {"mean": mean, "ci95": [mean - half, mean + half], "n": int(x.size)}


def rate_ci(flags: Sequence[bool]) -> dict:
    n = len(flags)
    if n == 0:
        return {"rate": None, "ci95": None, "n": 0}
    k, z = sum(bool(f) for f in flags), 1.959963984540054
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    # the Wilson bounds are exactly 0 for k = 0 and 1 for k = n; rounding must not put the rate outside
    low = 0.0 if k == 0 else min(p, max(0.0, centre - half))
    high = 1.0 if k == n else max(p, min(1.0, centre + half))
    return {"rate": p, "ci95": [low, high], "n": n}


def latency_stats(latencies: Sequence, censored: int = 0) -> dict:
    """``latencies``: one per event, None where missed; ``censored``: events left out (see the
    module's docstring), only counted."""
    n = len(latencies)
    found = sorted(float(v) for v in latencies if v is not None)
    if n == 0:
        return {"events": 0, "missed": 0, "censored": censored, "median_s": None, "p95_s": None,
                "detected_median_s": None}
    padded = np.array(found + [math.inf] * (n - len(found)))
    median, p95 = (float(np.quantile(padded, q, method="inverted_cdf")) for q in (0.5, 0.95))
    return {"events": n, "missed": n - len(found), "censored": censored,
            "median_s": median if math.isfinite(median) else None,
            "p95_s": p95 if math.isfinite(p95) else None,
            "detected_median_s": float(np.median(found)) if found else None,
            "_median": median, "_p95": p95}


def _bump_peak(pair: Pair, case: str) -> float:
    """The largest contact force during the script's bumps (the whole case's if not recorded)."""
    value = pair.details[case].get("bump_peak_force_n")
    return float(value if value is not None else pair.rows[case]["peak_force_n"] or 0.0)


def _sustained_bump_peak(pair: Pair, case: str) -> float | None:
    """The largest 20 ms mean contact force during the bumps (None in a sweep from before it)."""
    value = pair.details[case].get("sustained_bump_peak_force_n")
    return None if value is None else float(value)


def latency_events(pairs: Sequence[Pair], case: str, which: str, kind: str | None = None,
                   end_s: float | None = None, censor: bool = True) -> tuple[list, int]:
    """(latencies of the events, None where missed; how many were censored)."""
    events = [e for p in pairs for e in p.details[case].get(which, []) if kind is None or e[2] == kind]
    kept = [e for e in events if not (censor and _censored(e, end_s))]
    return [e[1] for e in kept], len(events) - len(kept)


def _censored(event, end_s: float | None) -> bool:
    t, latency = event[0], event[1]
    period = event[3] if len(event) > 3 else None
    if period is not None:
        return period < CENSOR_S
    return end_s is not None and latency is None and t > end_s - CENSOR_S


def _latency_stats(pairs: Sequence[Pair], case: str, which: str, kind: str | None = None,
                   end_s: float | None = None) -> dict:
    latencies, censored = latency_events(pairs, case, which, kind, end_s)
    return latency_stats(latencies, censored)


def case_block(pairs: Sequence[Pair], case: str, end_s: float | None = None) -> dict:
    """``end_s``: the episodes' length, to censor latency events recorded without their period's
    length (none: those are not censored; events with it are, by their period)."""
    rows = [p.rows[case] for p in pairs]
    block = {name: mean_ci([r[name] for r in rows]) for name in MEAN_COLUMNS}
    for name in SUM_COLUMNS:
        block[name]["total"] = float(sum(r[name] or 0.0 for r in rows))
    block["tool_workpiece_contact"] = rate_ci([bool(r["tool_workpiece_contact"]) for r in rows])
    block["stiffen_latency_events"] = _public(_latency_stats(pairs, case, "stiffen", end_s=end_s))
    block["regain_latency_events"] = _public(_latency_stats(pairs, case, "regain", end_s=end_s))
    block["regain_latency_attention_events"] = _public(_latency_stats(pairs, case, "regain", "attention", end_s))
    intentional = sum(p.details[case].get("intentional_s", 0.0) for p in pairs)
    block["intentional_s_total"] = intentional
    block["false_stop_fraction"] = (block["false_stop_s"]["total"] / intentional) if intentional > 0 else None
    block.update(false_stop_split(pairs, case, intentional))
    block["errors_total"] = int(sum(r["errors"] or 0 for r in rows))
    block["bump_peak_force_n"] = mean_ci([_bump_peak(p, case) for p in pairs
                                          if "bump" in p.details[case].get("kinds", [])])
    # episodes over an ISO/TS 15066 transient limit, by the single-step peak and by the 20 ms mean
    block["iso_exceeded_episodes"] = {
        "single_step": sum(1 for p in pairs if (p.details[case].get("max_ratio_iso") or 0.0) > 1.0),
        "sustained_20ms": sum(1 for p in pairs if (p.details[case].get("sustained_max_ratio_iso") or 0.0) > 1.0),
        "episodes": len(pairs)}
    block["script_warnings_total"] = int(sum(p.details[case].get("script_warnings", 0) for p in pairs))
    block["watchdog_trips_total"] = int(sum(p.details[case].get("watchdog_trips", 0) for p in pairs))
    return block


def false_stop_split(pairs: Sequence[Pair], case: str, intentional: float) -> dict:
    """The false stop's causes and its part beyond the design delay, as fractions of the
    intentional time (None from details that do not have them)."""
    have = [p.details[case] for p in pairs if "false_stop_by_cause_s" in p.details[case]]
    if not have or intentional <= 0 or len(have) < len(pairs):
        return {"false_stop_by_cause_fraction": None, "false_stop_beyond_delay_fraction": None}
    return {"false_stop_by_cause_fraction": {c: sum(d["false_stop_by_cause_s"].get(c, 0.0) for d in have) / intentional
                                             for c in FALSE_STOP_CAUSES},
            "false_stop_beyond_delay_fraction": sum(d["false_stop_beyond_delay_s"] for d in have) / intentional}


def _public(stats: dict) -> dict:
    return {k: v for k, v in stats.items() if not k.startswith("_")}


def goals(pairs: Sequence[Pair], throughput: float | None = None, nominal: Sequence[Pair] | None = None,
          end_s: float | None = None, crashed_pairs: int = 0) -> dict:
    """Each goal: its value, its threshold and whether it is met (None: nothing to judge).
    ``crashed_pairs``: pairs that crashed outside the fail-safe this run (they wrote no rows)."""
    g = GOALS
    c1 = sum(p.rows["case1"]["unsafe_follow_pushed_excess_s"] or 0.0 for p in pairs)
    c2 = sum(p.rows["case2"]["unsafe_follow_pushed_excess_s"] or 0.0 for p in pairs)
    ratio = c1 / c2 if c2 > 0 else None
    only_c1 = [p for p in pairs
               if p.rows["case1"]["tool_workpiece_contact"] and not p.rows["case2"]["tool_workpiece_contact"]]
    distracted = [p for p in pairs if DISTRACTED_KIND in p.details["case1"].get("kinds", [])]
    hit_rates = {c: rate_ci([bool(p.rows[c]["tool_workpiece_contact"]) for p in distracted]) for c in CASE_STEMS}
    stiffen = _latency_stats(pairs, "case1", "stiffen", end_s=end_s)
    regain = _latency_stats(pairs, "case1", "regain", end_s=end_s)
    uncensored_p95 = latency_stats(latency_events(pairs, "case1", "stiffen", censor=False)[0]).get("_p95", math.inf)
    uncensored_regain = latency_stats(latency_events(pairs, "case1", "regain", censor=False)[0]).get("_median", math.inf)
    crashed = [(p.episode, c) for p in pairs for c in CASE_STEMS if (p.rows[c]["errors"] or 0) > 0]
    bumps = [p for p in pairs if "bump" in p.details["case1"].get("kinds", [])]
    # paired within each (episode, fault) pair: keyed by the episode alone, a sweep of several
    # faults compared every pair with the last fault's forces
    differences = [(p, _bump_peak(p, "case1") - _bump_peak(p, "case2")) for p in bumps]
    higher = [(p, d) for p, d in differences if d > 0]
    sustained = [(_sustained_bump_peak(p, "case1"), _sustained_bump_peak(p, "case2")) for p in bumps]
    sustained_higher = sum(1 for c1, c2 in sustained if c1 is not None and c2 is not None and c1 > c2)
    out = {
        "pushed_excess_case1_over_case2": {"value": ratio, "case1_s": c1, "case2_s": c2, "max": g["excess_ratio_max"],
                                           "met": None if ratio is None else ratio <= g["excess_ratio_max"]},
        "workpiece_hit_case1_not_case2": {"value": len(only_c1), **_where(only_c1), "max": 0,
                                          "met": None if not pairs else not only_c1},
        "workpiece_hit_rate_distracted_case1": {"value": hit_rates["case1"]["rate"], "ci95": hit_rates["case1"]["ci95"],
                                                "case2_value": hit_rates["case2"]["rate"],
                                                "distracted_episodes": len(distracted), "max": g["distracted_hit_rate_max"],
                                                "met": None if not distracted else
                                                hit_rates["case1"]["rate"] <= g["distracted_hit_rate_max"]},
        "stiffen_latency_case1": {"median_s": _public(stiffen)["median_s"], "p95_s": _public(stiffen)["p95_s"],
                                  "events": stiffen["events"], "missed": stiffen["missed"],
                                  "censored": stiffen["censored"],
                                  "p95_with_censored_as_missed_s": uncensored_p95 if math.isfinite(uncensored_p95) else None,
                                  "median_max_s": g["stiffen_median_max_s"], "p95_max_s": g["stiffen_p95_max_s"],
                                  "met": None if not stiffen["events"] else
                                  stiffen["_median"] <= g["stiffen_median_max_s"] and stiffen["_p95"] <= g["stiffen_p95_max_s"]},
        "regain_latency_case1": {"median_s": _public(regain)["median_s"], "events": regain["events"],
                                 "missed": regain["missed"], "censored": regain["censored"],
                                 "median_with_censored_s": uncensored_regain if math.isfinite(uncensored_regain) else None,
                                 "median_max_s": g["regain_median_max_s"],
                                 "met": None if not regain["events"] else regain["_median"] <= g["regain_median_max_s"]},
        "crashed_episodes": {"value": len(crashed) + crashed_pairs, "rows": crashed, "pairs_without_rows": crashed_pairs,
                             "max": 0, "met": None if not (pairs or crashed_pairs) else not (crashed or crashed_pairs)},
        "bump_peak_force_case1_above_case2": {"value": len(higher), "bump_episodes": len(bumps),
                                              "largest_excess_n": max((d for _, d in higher), default=None),
                                              **_where([p for p, _ in higher]), "max": 0,
                                              "sustained_20ms_value": sustained_higher,
                                              # how much higher, paired: Case 1's minus Case 2's peak
                                              "mean_difference_n": mean_ci([d for _, d in differences]),
                                              "met": None if not bumps else not higher},
    }
    if nominal is not None:
        false_stop = sum(p.rows["case1"]["false_stop_s"] or 0.0 for p in nominal)
        intentional = sum(p.details["case1"].get("intentional_s", 0.0) for p in nominal)
        fraction = false_stop / intentional if intentional > 0 else None
        split = false_stop_split(nominal, "case1", intentional)
        out["false_stop_fraction_case1_no_fault"] = {
            "value": fraction, "max": g["false_stop_fraction_max"],
            "beyond_delay_value": split["false_stop_beyond_delay_fraction"],
            "by_cause": split["false_stop_by_cause_fraction"],
            "met": None if fraction is None else fraction <= g["false_stop_fraction_max"]}
    if throughput is not None:
        out["throughput_pairs_per_min"] = {"value": throughput, "min": g["throughput_min_pairs_per_min"],
                                           "met": throughput >= g["throughput_min_pairs_per_min"]}
    return out


def _where(pairs: Sequence[Pair]) -> dict:
    """Which pairs a goal's count is of: each episode once, and each (episode, fault) pair (in a
    sweep of several faults an episode runs once per fault)."""
    return {"episodes": sorted({p.episode for p in pairs}),
            "pairs": [{"episode": p.episode, "fault": p.fault} for p in pairs]}


def build_summary(pairs: Sequence[Pair], faults: Sequence[str], settings: dict, throughput: float | None,
                  run: dict) -> dict:
    end_s = settings.get("seconds")  # the episodes' length: censors events of details without periods
    by_fault = {}
    for fault in faults:
        mine = [p for p in pairs if p.fault == fault]
        block = {"n": len(mine)}
        block.update({case: case_block(mine, case, end_s) for case in CASE_STEMS})
        block["goals"] = goals(mine, nominal=mine if fault == "none" else None, end_s=end_s)
        by_fault[fault] = block
    nominal = [p for p in pairs if p.fault == "none"] if "none" in faults else None
    cpu = [sum(p.details[c].get("cpu_s", math.nan) for c in CASE_STEMS) for p in pairs]
    cpu_pair = mean_ci(cpu)["mean"]
    run = {**run, "cpu_s_per_pair_mean": cpu_pair,
           # what the jobs would give with their cores to themselves (others' load on a shared machine)
           "throughput_cpu_bound_pairs_per_min": 60.0 * run["jobs"] / cpu_pair if cpu_pair and "jobs" in run else None}
    crashed_pairs = int(run.get("crashed_pairs") or 0)
    return {"settings": settings, "faults": by_fault, "goals": goals(pairs, throughput, nominal, end_s, crashed_pairs),
            "throughput_pairs_per_min": throughput, "run": run}


def goal_lines(summary: dict) -> list[str]:
    """One line per goal, for the end of the run."""
    lines = []
    for name, goal in summary["goals"].items():
        met = {True: "met", False: "NOT met", None: "n/a"}[goal["met"]]
        shown = {k: v for k, v in goal.items() if k not in ("met", "episodes", "pairs", "rows")}
        text = ", ".join(f"{k} {format_figure(v)}" for k, v in shown.items())
        lines.append(f"  {name}: {met} ({text})")
    return lines


def format_figure(v) -> str:
    """A goal's figure in a line: 3 significant digits, nested figures in braces."""
    if isinstance(v, float):
        return f"{v:.3g}"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} {format_figure(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)) and all(isinstance(x, float) for x in v):
        return "[" + ", ".join(format_figure(x) for x in v) + "]"
    return "none" if v is None else str(v)
