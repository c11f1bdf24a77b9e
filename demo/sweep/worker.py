"""One sweep task: one episode under one fault, Case 1 then Case 2 on the same script and seeds.

This is what runs in a worker process (joblib/loky, or a Ray task): it builds each case's
:class:`demo.env.CellEnv` (no video, the dataset's rates), attaches the peak-force hook, runs the
case to its end and turns its frames into one CSV row and one details record. The robot's
classifier is trained once per worker process and cached.
"""
from __future__ import annotations

import functools
import time
import warnings
from dataclasses import dataclass

from demo.dataset.planner import EpisodePlan
from demo.safety import Case


@dataclass(frozen=True)
class PairTask:
    episode: int
    seed: int
    plan: EpisodePlan
    fault: str                            # the CSV's name for it ("none", "camera_freeze", ...)
    fault_spec: str | None                # what parse_fault reads, window included; None: no fault
    window: tuple[float, float] | None
    cases: tuple[str, ...] = ("case1", "case2")   # the rows still missing
    physics_hz: float = 250.0
    pipeline_hz: float = 4.0

    @property
    def name(self) -> str:
        return f"sweep-e{self.episode:04d}"


@dataclass
class PairResult:
    task: PairTask
    rows: list[dict]      # one per case run, CSV columns (python values)
    details: list[dict]   # one per case run, for the summary and the report
    wall_s: float


@functools.lru_cache(maxsize=1)
def robot_model():
    from demo.classifier import train_robot_model

    return train_robot_model(None)


def run_case(task: PairTask, case: Case, model) -> tuple[dict, dict]:
    from demo.case import CaseConfig
    from demo.env import CellEnv
    from demo.sensors.faults import parse_fault
    from demo.sweep.contact import PeakForceHook, max_iso_ratio, peak_summary, rounded_peaks
    from demo.sweep.metrics import case_metrics
    from demo.sweep.truth import Truth

    start, cpu_start = time.perf_counter(), time.process_time()
    faults = (parse_fault(task.fault_spec),) if task.fault_spec else ()
    # Case 2 decides on the pads alone: it runs without the camera (nothing rendered), which
    # leaves its arm, hence every figure of its row but invalid_fraction, as with one
    config = CaseConfig(case=case, seed=task.seed, physics_hz=task.physics_hz, pipeline_hz=task.pipeline_hz,
                        video=None, faults=faults, progress=False, camera=case.safety_stop)
    records = []
    # the scripted person warns of reaches it cannot complete: counted, not printed
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)
        with CellEnv(task.plan.scenario(task.name), config, model) as env:
            hook = PeakForceHook(env)
            env.reset()
            terminated = False
            while not terminated:
                _, _, terminated, _, info = env.step()
                records.append(info["record"])
            truth = Truth.from_script(env.script, env.duration)
            m = case_metrics(records, truth, end_s=env.world.t)
            contact = bool(env.world.tool_contacts)
            errors, trips, refused = len(env.errors), env.watchdog_trips, env.refused_frames
            peaks, bump_peaks = dict(hook.peaks), dict(hook.bump_peaks)
            sustained, sustained_bump = dict(hook.sustained_peaks), dict(hook.sustained_bump_peaks)
    peak_n, region, ratio = peak_summary(peaks)
    row = {
        "episode": task.episode, "seed": task.seed, "fault": task.fault, "case": case.file_stem,
        "build": task.plan.build, "unsafe_follow_s": m.unsafe_follow_s, "unsafe_follow_pushed_s": m.unsafe_follow_pushed_s,
        "false_stop_s": m.false_stop_s, "tool_workpiece_contact": int(contact),
        "unsafe_follow_pushed_excess_s": m.unsafe_follow_pushed_excess_s, "stiffen_latency_s": m.stiffen_latency_s,
        "regain_latency_s": m.regain_latency_s, "ee_travel_unintentional_m": m.ee_travel_unintentional_m,
        "peak_force_n": peak_n, "peak_force_region": region, "peak_force_ratio_iso": ratio,
        "invalid_fraction": m.invalid_fraction if config.camera else None, "errors": errors,
    }
    details = {
        "episode": task.episode, "seed": task.seed, "fault": task.fault, "case": case.file_stem,
        "window": list(task.window) if task.window else None, "kinds": [s.kind for s in task.plan.segments],
        "intentional_s": round(m.intentional_s, 6), "unintentional_s": round(m.unintentional_s, 6),
        "stiffen": [e.to_list() for e in m.stiffen], "regain": [e.to_list() for e in m.regain],
        "false_stop_by_cause_s": {k: round(v, 6) for k, v in m.false_stop_by_cause_s.items()},
        "false_stop_beyond_delay_s": round(m.false_stop_beyond_delay_s, 6),
        "peak_force_by_region_n": rounded_peaks(peaks), "max_ratio_iso": round(max_iso_ratio(peaks), 6),
        "bump_peak_force_n": round(peak_summary(bump_peaks)[0], 6),
        "bump_peak_force_by_region_n": rounded_peaks(bump_peaks),
        "sustained_peak_force_by_region_n": rounded_peaks(sustained),
        "sustained_max_ratio_iso": round(max_iso_ratio(sustained), 6),
        "sustained_bump_peak_force_n": round(peak_summary(sustained_bump)[0], 6),
        "script_warnings": len(caught), "watchdog_trips": trips, "refused_frames": refused,
        "frames": len(records),
        "wall_s": round(time.perf_counter() - start, 3), "cpu_s": round(time.process_time() - cpu_start, 3),
    }
    return row, details


def run_pair(task: PairTask) -> PairResult:
    """Both cases of the task (those still missing), in sequence, in this process."""
    start = time.perf_counter()
    model = robot_model()
    rows, details = [], []
    for stem in task.cases:
        row, detail = run_case(task, Case.from_file_stem(stem), model)
        rows.append(row)
        details.append(detail)
    return PairResult(task, rows, details, time.perf_counter() - start)


@dataclass
class PairFailure:
    """A task that raised outside CellEnv's own fail-safe (a bug): its traceback, no rows."""

    task: PairTask
    traceback: str


def run_pair_safe(task: PairTask) -> PairResult | PairFailure:
    """:func:`run_pair`, with an escaping exception returned instead of raised, so one broken
    pair neither stops the sweep nor loses the others (it is not written, so it runs again)."""
    import traceback

    try:
        return run_pair(task)
    except Exception:  # noqa: BLE001 -- reported by the runner, with its traceback
        return PairFailure(task, traceback.format_exc())
