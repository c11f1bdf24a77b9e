"""The report page of a `phri-demo compare` run: ``OUT/index.html`` and ``OUT/<scenario>/index.html``.

Per scenario: the side-by-side video (its GIF as the poster, and in its place where the browser
cannot decode the MP4), each case's own video, the timeline, and the summary as a table, Case 1
beside Case 2, with one line on what each number means. The pages open from the folder itself
(file://) or any static server: relative links only, to files that exist; inline CSS; no font,
script or style from the network. Every text is escaped.

A small inline script writes each video's ``readyState`` (``data-ready-state``) and, on a
decoding error, the error code (``data-error``) into the page, so a reader (or a test in a
headless browser) can see whether the browser could open it.
"""
from __future__ import annotations

import html
import math
from pathlib import Path
from typing import Any, Iterable, Mapping
from urllib.parse import quote

from demo.recording.metrics import to_json_safe
from demo.safety import CASES

# What summary.json's numbers mean (README, "What phri-demo writes"), in the order shown.
MEANINGS = {
    "tool_workpiece_contact": "whether the tool touched the workpiece (the safety stop should prevent it)",
    "first_contact_s": "when the tool first touched the workpiece (s from the start)",
    "distraction_onset_s": "mark D: the user looks away while still pushing",
    "attention_return_s": "mark E: the user looks back at the task",
    "stiff_after_s": "from D until the smoothed output first says unintentional (before E)",
    "regain_after_s": "from E until the smoothed output says intentional again",
    "ee_travel_during_distraction_m": "path length of the tool tip between D and E",
    "raw_flips_hidden": "frames the 1 s smoothing kept intentional while the raw output said "
                        "unintentional and the user attended",
    "intentional_frames_smoothed": "frames the smoothed output called intentional (a bump should give none)",
    "ee_deviation_m": "largest distance of the tool tip from where it started",
    "frame_accuracy": "share of frames whose smoothed decision matches the script's ground truth",
    "phase_accuracy": "frame_accuracy within each phase of the storyboard: from a mark to the next",
    "n_frames": "pipeline frames recorded",
    "invalid_frames": "frames perception could not use (each counts as unintentional)",
    "invalid_fraction": "share of the frames perception could not use",
    "errors": "exceptions caught in the per-frame path (each made its frame stiff)",
    "refused_frames": "frames whose camera input was lost, seen before or too old (each stiffens the arm with the safety stop on)",
    "watchdog_trips": "times the watchdog stiffened the arm for want of a valid estimate",
    "faults": "sensor faults that acted in this scenario (one whose window starts after its end is left out)",
    "reach_misses": "reaches and grasps that ended more than 5 mm from their pad, and bumps that never touched "
                    "the robot (action, hand or body part, link, by how much)",
    "numbers_valid": "no: a reach missed its pad or a bump never touched the robot, so the numbers above are not "
                     "those of the script's interaction",
    "metrics_error": "why the scenario's own numbers are missing (its metrics function failed)",
    "wall_s": "wall-clock time the case took",
    "sim_s": "simulated time of the case",
}
PERCENT_KEYS = ("frame_accuracy", "invalid_fraction", "phase_accuracy")

CSS = """
body { font: 15px/1.45 system-ui, sans-serif; margin: 0 auto; max-width: 1320px; padding: 1em 1.5em;
       color: #1d1d1f; background: #fafafa; }
h1 { font-size: 1.5em; margin: 0.3em 0; } h2 { font-size: 1.2em; margin: 1.4em 0 0.4em; }
nav, .note { color: #555; font-size: 0.92em; }
.warning { background: #fff3cd; border-left: 4px solid #d39e00; padding: 0.5em 0.8em; }
a { color: #0b62b5; }
video, img { max-width: 100%; height: auto; background: #fff; border: 1px solid #ddd; }
video.wide { width: 100%; }
.cases { display: flex; gap: 1em; flex-wrap: wrap; } .cases figure { flex: 1 1 420px; margin: 0; }
figcaption { font-size: 0.9em; color: #444; }
table { border-collapse: collapse; background: #fff; margin: 0.4em 0; }
th, td { border: 1px solid #ddd; padding: 0.3em 0.6em; text-align: left; vertical-align: top; }
th { background: #eef2f6; } td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.meaning { color: #444; font-size: 0.92em; }
ul.scenarios { list-style: none; padding: 0; } ul.scenarios li { margin: 0 0 1.5em; }
ul.scenarios img { max-width: 640px; display: block; margin-top: 0.3em; }
"""

# Runs once the page is parsed; the video events come later, so none is missed.
SCRIPT = """
document.querySelectorAll("video").forEach(function (video) {
  function note() { video.dataset.readyState = String(video.readyState); }
  function failed() {
    video.dataset.error = video.error ? String(video.error.code) : "unknown";
    var gif = video.dataset.fallback;
    if (gif && !video.hidden) {
      var img = document.createElement("img");
      img.src = gif;
      img.alt = video.getAttribute("aria-label") || "";
      video.hidden = true;
      video.after(img);
    }
  }
  video.addEventListener("loadedmetadata", note);
  video.addEventListener("error", failed);
  note();
  if (video.error) { failed(); }
});
"""


def write_report_page(out_dir: str | Path, summary: Mapping[str, Mapping[str, Mapping[str, Any]]],
                      scenarios: Iterable, paired: bool | None = None, stopped: str | None = None) -> Path:
    """Write the report pages of a run folder; returns ``out_dir/index.html``.

    ``summary``: what ``summary.json`` holds, ``{scenario: {"case1": {...}, "case2": {...}}}``.
    ``scenarios``: :class:`demo.scenarios.Scenario` objects, ``(name, title)`` pairs, or names
    (their titles are then looked up in ``demo.scenarios``). A scenario without a folder in
    ``out_dir`` gets no page; the index says so. ``paired``: the run meant both cases of each
    scenario (``compare``; None: as the summary shows). ``stopped``: the signal that stopped the
    run, whose unfinished cases' files are partial: the pages say so and do not show them.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    summary = to_json_safe(summary)  # the values summary.json holds: plain types, NaN as null
    entries = []
    for name, title in (_name_and_title(s) for s in scenarios):
        folder = out_dir / name
        if folder.is_dir():
            page = _scenario_page(folder, title, summary.get(name, {}), stopped)
            (folder / "index.html").write_text(page, encoding="utf-8")
        entries.append((name, title, folder.is_dir()))
    if paired is None:
        paired = all(len(summary.get(name, {})) >= 2 for name, _, there in entries if there)
    index = out_dir / "index.html"
    index.write_text(_index_page(out_dir, entries, paired, stopped), encoding="utf-8")
    return index


def _name_and_title(scenario) -> tuple[str, str]:
    if isinstance(scenario, str):
        from demo import scenarios

        scenario = scenarios.load(scenario)
    if hasattr(scenario, "name") and hasattr(scenario, "title"):
        return str(scenario.name), str(scenario.title)
    name, title = scenario
    return str(name), str(title)


# ---------------------------------------------------------------------------------------------
# Pages

def _index_page(out_dir: Path, entries: list[tuple[str, str, bool]], paired: bool, stopped: str | None) -> str:
    items = []
    for name, title, has_page in entries:
        if not has_page:
            items.append(f"<li>{_e(title)} <span class='note'>(no folder {_e(name)}/ in this run)</span></li>")
            continue
        href = f"{_url(name)}/index.html"
        thumb = next((f for f in ("side_by_side.gif", "timeline.png") if (out_dir / name / f).is_file()), None)
        image = (f"<a href='{href}'><img src='{_url(name)}/{thumb}' alt='{_e(title)}'></a>"
                 if thumb else "")
        items.append(f"<li><a href='{href}'><strong>{_e(title)}</strong></a> "
                     f"<span class='note'>({_e(name)})</span>{image}</li>")
    cases = ("<strong>Case 1</strong>, safety stop on (the arm is compliant only while a pad reads a touch "
             "and the smoothed classifier output says it is intentional), and <strong>Case 2</strong>, "
             "safety stop off (compliant whenever a pad reads a touch)")
    intro = (f"<p>Each scenario runs twice on the identical human script and seeds: {cases}.</p>" if paired else
             f"<p>This run holds one case per scenario (<code>phri-demo run</code>; <code>phri-demo compare</code> "
             f"runs both on the same script and seeds). The cases: {cases}.</p>")
    body = ["<h1>Safe physical human-robot interaction: the demonstrations</h1>", intro]
    if stopped:
        body.append(f"<p class='warning'><strong>This run was stopped ({_e(stopped)}) before it finished.</strong> "
                    "A scenario whose cases did not all finish says so on its page; the same command with "
                    "<code>--overwrite</code> runs it again.</p>")
    body.append(f"<ul class='scenarios'>{''.join(items)}</ul>")
    if (out_dir / "summary.json").is_file():
        body.append("<p class='note'>All numbers: <a href='summary.json'>summary.json</a>.</p>")
    return _page("pHRI demonstrations", "\n".join(body))


def _scenario_page(folder: Path, title: str, cases: Mapping[str, Mapping[str, Any]], stopped: str | None) -> str:
    shown = [case for case in CASES if case.file_stem in cases]
    paired = len(shown) >= 2
    unfinished = stopped is not None and not paired
    partial = {f"{c.file_stem}{suffix}" for c in CASES if c not in shown for suffix in ("_frames.csv", ".mp4")}

    def exists(name: str) -> bool:  # an unfinished case's files are partial: not shown
        return (folder / name).is_file() and not (unfinished and name in partial)

    # the index is written after the scenario pages, so this link always resolves
    body = ["<nav><a href='../index.html'>all scenarios</a></nav>", f"<h1>{_e(title)}</h1>"]
    if unfinished:
        done = " and ".join(c.label for c in shown)
        body.append(f"<p class='warning'><strong>Not finished:</strong> the run was stopped ({_e(stopped)}) "
                    f"{'after ' + _e(done) + ' finished' if done else 'before any case of this scenario finished'}; "
                    "the files of a case that did not finish are partial and not shown here.</p>")
    elif paired:
        body.append("<p class='note'>Case 1: safety stop on. Case 2: safety stop off. Same person, same script, "
                    "same seeds.</p>")
    else:
        body.append(f"<p class='note'>One case: {_e(' '.join(c.label for c in shown) or 'none recorded')} "
                    "(<code>phri-demo compare</code> runs both on the same script and seeds).</p>")

    gif = "side_by_side.gif" if exists("side_by_side.gif") else None
    case_videos = [(case, f"{case.file_stem}.mp4") for case in CASES if exists(f"{case.file_stem}.mp4")]
    if exists("side_by_side.mp4") or gif:
        body.append("<h2>Case 1 beside Case 2</h2>")
        if exists("side_by_side.mp4"):
            body.append(_video("side_by_side.mp4", f"{title}: Case 1 beside Case 2", poster=gif, wide=True))
        else:
            body.append(f"<img src='{gif}' alt='{_e(title)}: Case 1 beside Case 2'>")
    elif not case_videos:
        body.append("<p class='note'>No video in this run (it was made without video).</p>")

    body.append("<h2>Summary</h2>")
    body.append(_summary_table(cases))
    if exists("timeline.png"):
        body.append("<h2>Timeline</h2><a href='timeline.png'><img src='timeline.png' "
                    f"alt='{_e(title)}: timeline of {'both cases' if paired else 'the case'}'></a>")
        body.append("<p class='note'>Green bands: intentional by the script's ground truth; dashed lines: "
                    "the storyboard's events; grey strip: the arm was stiff; hatched: a sensor fault "
                    "acting.</p>")

    if case_videos:
        body.append(f"<h2>{'Each case on its own' if paired else 'The case'}</h2><div class='cases'>")
        for case, video in case_videos:
            body.append(f"<figure>{_video(video, case.label)}<figcaption>{_e(case.label)} "
                        f"(<a href='{video}'>{video}</a>)</figcaption></figure>")
        body.append("</div>")

    files = [f for f in ("summary.json", "frames.csv", "case1_frames.csv", "case2_frames.csv") if exists(f)]
    if files:
        body.append("<p class='note'>Data: " + ", ".join(f"<a href='{f}'>{f}</a>" for f in files) + ".</p>")
    return _page(title, "\n".join(body))


def _summary_table(cases: Mapping[str, Mapping[str, Any]]) -> str:
    shown = [case for case in CASES if case.file_stem in cases]
    if not shown:
        return "<p class='note'>No summary for this scenario.</p>"
    present = dict.fromkeys(k for c in shown for k in cases[c.file_stem])
    keys = [k for k in MEANINGS if k in present] + [k for k in present if k not in MEANINGS]
    head = "".join(f"<th>{_e(c.label)}</th>" for c in shown)
    rows = []
    for key in keys:
        values = "".join(f"<td class='num'>{_e(format_value(key, cases[c.file_stem].get(key, '')))}</td>"
                         for c in shown)
        rows.append(f"<tr><th><code>{_e(key)}</code></th>{values}"
                    f"<td class='meaning'>{_e(MEANINGS.get(key, ''))}</td></tr>")
    return (f"<table><thead><tr><th>number</th>{head}<th>what it means</th></tr></thead>"
            f"<tbody>{''.join(rows)}</tbody></table>")


def format_value(key: str, value: Any) -> str:
    """A summary value as the table shows it: units from the key's suffix, "none" for null."""
    if value is None:
        return "none"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (list, tuple)):
        return ", ".join(str(v) for v in value) or "none"
    if isinstance(value, Mapping):  # per phase, per region: each value as the key's own
        return ", ".join(f"{k} {format_value(key, v)}" for k, v in value.items()) or "none"
    if isinstance(value, float) and not math.isfinite(value):
        return "none"
    if isinstance(value, (int, float)):
        if key in PERCENT_KEYS:
            return f"{100 * value:.1f} %"
        if key.endswith("_m"):
            return f"{value:.3f} m"
        if key.endswith("_s"):
            return f"{value:.2f} s"
        return f"{value:g}"
    return str(value)


# ---------------------------------------------------------------------------------------------
# Pieces

def _video(src: str, label: str, poster: str | None = None, wide: bool = False) -> str:
    """A video that loads its metadata only until played. ``poster``: shown until then (not every
    browser draws the first frame of an unplayed video), and what the inline script puts in its
    place when the browser cannot decode it; ``wide``: the page's width (a poster smaller than
    the video would otherwise set its size)."""
    extra = f" poster='{poster}' data-fallback='{poster}'" if poster else ""
    extra += " class='wide'" if wide else ""
    return (f"<video controls muted playsinline preload='metadata' src='{src}' "
            f"aria-label='{_e(label)}'{extra}><a href='{src}'>{src}</a></video>")


def _page(title: str, body: str) -> str:
    return ("<!doctype html>\n<html lang='en'>\n<head>\n<meta charset='utf-8'>\n"
            "<meta name='viewport' content='width=device-width, initial-scale=1'>\n"
            f"<title>{_e(title)}</title>\n<style>{CSS}</style>\n</head>\n<body>\n{body}\n"
            f"<script>{SCRIPT}</script>\n</body>\n</html>\n")


def _e(text: Any) -> str:
    return html.escape(str(text), quote=True)


def _url(name: str) -> str:
    """A folder name as one relative URL path segment."""
    return html.escape(quote(name, safe=""), quote=True)
