"""The committed results page (docs/safety.md) from a sweep folder's summary.json and report.png.

    python benchmarks/safety_page.py SWEEP_DIR [MORE_SWEEP_DIRS ...] [--out docs/safety.md] [--command "..."]
        [--notes NOTES.md]

Several folders (say 60 episodes without faults, then 20 per fault) give one page, each its own
part with its own goals.

Prints the page too, and writes the last folder's report.png beside it as safety_report.png
(the page shows it). Without --command, the "Made with" block of the page already at --out is
kept, so the command the page shows makes it again. The figures are the sweep's own
(`phri-demo sweep` writes them); this only lays them out, per fault, Case 1 beside Case 2, with
the goals of issue 12.
"""
from __future__ import annotations

import argparse
import json
import re
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from demo.sweep.metrics import FALSE_STOP_CAUSES  # noqa: E402
from demo.sweep.summary import format_figure  # noqa: E402

METRICS = (("unsafe_follow_s", "unsafe follow (s)"), ("unsafe_follow_pushed_s", "pushed unsafe follow (s)"),
           ("unsafe_follow_pushed_excess_s", "pushed, beyond the 1 s design delay (s)"),
           ("false_stop_s", "false stops (s)"), ("ee_travel_unintentional_m", "tool travel while unintentional (m)"),
           ("peak_force_n", "peak contact force (N)"), ("peak_force_ratio_iso", "peak / ISO/TS 15066 transient limit"),
           ("invalid_fraction", "frames perception could not use"), ("errors", "errors caught per episode"))


def _mean(block: dict) -> str:
    if block is None or block.get("mean") is None:
        return "--"
    low, high = block.get("ci95", (None, None))
    ci = f" [{low:.2f}, {high:.2f}]" if low is not None and high is not None else ""
    return f"{block['mean']:.3f}{ci}"


def _latency(block: dict) -> str:
    if not block:
        return "--"
    median = "--" if block.get("median_s") is None else f"{block['median_s']:.2f}"
    p95 = "--" if block.get("p95_s") is None else f"{block['p95_s']:.2f}"
    censored = f", {block['censored']} censored" if block.get("censored") else ""
    return f"median {median}, p95 {p95} ({block['events']} events, {block['missed']} missed{censored})"


CAUSES = " / ".join(FALSE_STOP_CAUSES.values())


def _share(block: dict, key: str) -> str:
    return "--" if block.get(key) is None else f"{100 * block[key]:.0f} %"


def _causes(block: dict) -> str:
    split = block.get("false_stop_by_cause_fraction")
    return "--" if not split else " / ".join(f"{100 * v:.0f} %" for v in split.values())


def page(summaries: list[dict], command: str, notes: str = "") -> str:
    s = summaries[0]["settings"]
    out = ["# The safety stop measured: paired sweeps with and without sensor faults", "",
           "Made with:", "", "```bash", command, "```", "",
           f"Each episode a randomized person (build, place, timing, interaction kinds and distraction onsets "
           f"drawn like the training episodes), run with the safety stop on (Case 1) and off (Case 2) on the "
           f"same script and seeds (Case 2, which decides on the pads alone, without the camera); {s['rates']}, "
           f"{s['seconds']:g} s episodes. A fault without a window gets a "
           "random one overlapping an interaction. Means with 95 % confidence intervals per episode.", "",
           "Definitions: *unsafe follow*, the arm compliant while the script says the touch is unintentional; "
           "*pushed*, that while the interaction force exceeds 2 N; *false stop*, stiff while the script says "
           "intentional; *peak force*, the largest person-robot contact force, by body region, against "
           "ISO/TS 15066's transient limits (twice its quasi-static values; the table is in "
           "`demo/sweep/contact.py`), as the largest single 4 ms physics step and, beside it, as the largest "
           "mean over 20 ms (the contact solver resolves a press in a few large impulses no body feels as "
           "such; the window is this project's choice, not the standard's).", "", "![report](safety_report.png)", ""]
    if notes:
        out += [notes.strip(), ""]
    for summary in summaries:
        out += _part(summary)
    return "\n".join(out) + "\n"


def _part(summary: dict) -> list[str]:
    s = summary["settings"]
    rate, jobs = summary.get("throughput_pairs_per_min"), summary.get("run", {}).get("jobs")
    speed = (f"{rate:.1f} paired episodes a minute with --jobs {jobs}" if isinstance(rate, (int, float))
             else "throughput not measured")
    out = [f"# {s['episodes']} episodes, faults {', '.join(s['faults'])}: {speed}", ""]
    for name, fault in summary["faults"].items():
        out += [f"## {name} ({fault['n']} paired episodes)", "", "| | Case 1 (safety stop on) | Case 2 (off) |",
                "|---|---|---|"]
        c1, c2 = fault["case1"], fault["case2"]
        for key, title in METRICS:
            out.append(f"| {title} | {_mean(c1.get(key))} | {_mean(c2.get(key))} |")
        out.append(f"| false stops, share of the intentional time | {_share(c1, 'false_stop_fraction')} | "
                   f"{_share(c2, 'false_stop_fraction')} |")
        if c1.get("false_stop_by_cause_fraction") is not None:
            out.append(f"| ... of which, by cause: {CAUSES} | {_causes(c1)} | {_causes(c2)} |")
            out.append(f"| false stops beyond the 1 s design delay, share of the intentional time | "
                       f"{_share(c1, 'false_stop_beyond_delay_fraction')} | {_share(c2, 'false_stop_beyond_delay_fraction')} |")
        rate = lambda b: "--" if not b else f"{100 * b['rate']:.0f} % [{100 * b['ci95'][0]:.0f}, {100 * b['ci95'][1]:.0f}]"  # noqa: E731
        out.append(f"| tool hits the workpiece | {rate(c1.get('tool_workpiece_contact'))} | "
                   f"{rate(c2.get('tool_workpiece_contact'))} |")
        out.append(f"| stiffen latency | {_latency(c1.get('stiffen_latency_events'))} | "
                   f"{_latency(c2.get('stiffen_latency_events'))} |")
        out.append(f"| regain latency | {_latency(c1.get('regain_latency_events'))} | "
                   f"{_latency(c2.get('regain_latency_events'))} |")
        iso = lambda b: "--" if not b else (f"{b['single_step']} / {b['sustained_20ms']} of {b['episodes']}")  # noqa: E731
        out.append(f"| episodes over an ISO limit: single-step peak / 20 ms mean | "
                   f"{iso(c1.get('iso_exceeded_episodes'))} | {iso(c2.get('iso_exceeded_episodes'))} |")
        out.append("")
    out += ["## The goals of issue 12, on these episodes", "", "| goal | measured | met |", "|---|---|---|"]
    for goal, g in summary["goals"].items():
        shown = {k: v for k, v in g.items() if k not in ("met", "episodes", "rows") and not isinstance(v, list)}
        out.append(f"| `{goal}` | {', '.join(f'{k} {format_figure(v)}' for k, v in shown.items())} "
                   f"| {'yes' if g['met'] else '**no**'} |")
    return out + [""]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_dirs", type=Path, nargs="+")
    parser.add_argument("--out", type=Path, default=Path("docs/safety.md"))
    parser.add_argument("--command", default=None,
                        help="the commands that made the folders (default: those the page at --out shows)")
    parser.add_argument("--notes", type=Path, help="markdown put after the definitions (what the figures say)")
    args = parser.parse_args(argv)
    for folder in args.sweep_dirs:
        if not (folder / "summary.json").is_file():
            parser.error(f"{folder}: no summary.json there (a folder `phri-demo sweep` wrote?)")
    if args.notes is not None and not args.notes.is_file():
        parser.error(f"--notes {args.notes}: file not found")
    summaries = [json.loads((d / "summary.json").read_text()) for d in args.sweep_dirs]
    command = args.command if args.command is not None else shown_command(args.out)
    if not command:  # a page without the commands that made it cannot be made again
        parser.error(f"--out {args.out}: no \"Made with\" commands there to keep; give --command")
    text = page(summaries, command, args.notes.read_text() if args.notes else "")
    print(text)
    args.out.write_text(text)
    print(f"wrote {args.out}", file=sys.stderr)
    report = args.sweep_dirs[-1] / "report.png"  # the one with every fault
    if report.is_file():
        shutil.copyfile(report, args.out.parent / "safety_report.png")
        print(f"wrote {args.out.parent / 'safety_report.png'} (from {report})", file=sys.stderr)
    return 0


def shown_command(page_path: Path) -> str | None:
    """The commands in the "Made with" block of the page at ``page_path`` (None: no such block)."""
    try:
        text = page_path.read_text()
    except OSError:
        return None
    match = re.search(r"Made with:\n\n```bash\n(.*?)\n```", text, flags=re.S)
    return match.group(1) if match and "phri-demo sweep ..." not in match.group(1) else None


if __name__ == "__main__":
    raise SystemExit(main())
