"""What `phri-demo sweep` prints at the end: per fault, Case 1 beside Case 2; the goals; the
throughput."""
from __future__ import annotations

from demo.sweep.files import CSV_NAME, ERRORS_NAME, REPORT_NAME, SUMMARY_NAME
from demo.sweep.summary import goal_lines

SHOWN = (("unsafe_follow_s", "unsafe follow s", "mean"), ("unsafe_follow_pushed_excess_s", "pushed excess s", "mean"),
         ("false_stop_s", "false stop s", "mean"), ("tool_workpiece_contact", "contact rate", "rate"),
         ("stiffen_latency_events", "stiffen median s", "median_s"),
         ("regain_latency_events", "regain median s", "median_s"), ("peak_force_n", "peak force N", "mean"))


def _fmt(v) -> str:
    return "-" if v is None else f"{v:.3g}"


def fault_table(summary: dict) -> list[str]:
    lines = [f"{'fault':<22}{'n':>4}  " + "  ".join(f"{label:>22}" for _, label, _ in SHOWN)]
    lines.append(" " * 28 + "  ".join(f"{'case1 / case2':>22}" for _ in SHOWN))
    for fault, block in summary["faults"].items():
        cells = []
        for metric, _, key in SHOWN:
            a, b = (block[c][metric].get(key) for c in ("case1", "case2"))
            cells.append(f"{_fmt(a) + ' / ' + _fmt(b):>22}")
        lines.append(f"{fault:<22}{block['n']:>4}  " + "  ".join(cells))
    return lines


def print_outcome(outcome) -> None:
    s = outcome.summary
    print("\n".join(fault_table(s)))
    print("goals:")
    print("\n".join(goal_lines(s)))
    run, settings = s["run"], s["settings"]
    if outcome.crashed:
        print(f"{len(outcome.crashed)} pairs crashed outside the fail-safe (not written; they run again next time): "
              f"see {outcome.out / ERRORS_NAME}")
    if outcome.interrupted:
        print(f"interrupted: {outcome.pairs_run} pairs written; run the same command again to go on")
    tp = s["throughput_pairs_per_min"]
    rate = f"{tp:.1f} pairs/min" if tp is not None else "no throughput (nothing run)"
    if run.get("throughput_from_previous_run"):
        rate += " when the pairs ran (nothing to run now: summary and report made again)"
    print(f"throughput: {outcome.pairs_run} pairs in {outcome.wall_s:.1f} s = {rate} ({run['backend']}, "
          f"{run['jobs']} job(s); {settings['rates']}, {settings['seconds']:g} s episodes); "
          f"{outcome.pairs_skipped} pairs already done")
    if run.get("throughput_cpu_bound_pairs_per_min"):
        print(f"CPU time per pair {run['cpu_s_per_pair_mean']:.1f} s: {run['throughput_cpu_bound_pairs_per_min']:.1f} "
              f"pairs/min if the {run['jobs']} job(s) had their cores to themselves")
    written = [outcome.out / name for name in (CSV_NAME, SUMMARY_NAME, REPORT_NAME) if (outcome.out / name).is_file()]
    print(f"wrote {', '.join(map(str, written))}" if written else "wrote nothing")
