"""The report page: written by `compare`, every link resolves, all text escaped, and in a real
headless Chromium the videos load and nothing logs an error."""
from __future__ import annotations

import html
import fcntl
import json
import os
import select
import shutil
import subprocess
import sys
import time
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import numpy as np
import pytest

from demo.recording.report_page import MEANINGS, format_value, write_report_page
from demo.recording.video import write_gif

LINK_ATTRIBUTES = ("href", "src", "poster", "data-fallback")  # what a browser (or the page's script) loads


class Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.links: list[str] = []
        self.tags: list[str] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        self.links += [value for name, value in attrs if name in LINK_ATTRIBUTES and value]


def links_of(page: Path) -> Links:
    parser = Links()
    parser.feed(page.read_text(encoding="utf-8"))
    return parser


def assert_links_resolve(page: Path) -> list[str]:
    """Every link of ``page`` is relative and names a file that exists; returns the links."""
    found = links_of(page).links
    for link in found:
        parts = urlsplit(link)
        assert not parts.scheme and not parts.netloc and not link.startswith("/"), f"{page}: not relative: {link}"
        assert (page.parent / unquote(parts.path)).is_file(), f"{page}: {link} does not exist"
    return found


@pytest.fixture(scope="module")
def run_dir(body_collision_compared) -> Path:
    """The shared paired run of the shortest scenario, with video (`compare` writes the page)."""
    return body_collision_compared[0]


def test_compare_writes_the_pages_and_every_link_resolves(run_dir):
    index, page = run_dir / "index.html", run_dir / "body_collision" / "index.html"
    assert index.is_file() and page.is_file()
    assert "body_collision/index.html" in assert_links_resolve(index)
    links = assert_links_resolve(page)
    for name in ("side_by_side.mp4", "side_by_side.gif", "case1.mp4", "case2.mp4", "timeline.png",
                 "summary.json", "../index.html"):
        assert name in links, f"the page does not link {name}"
    text = page.read_text(encoding="utf-8")
    summary = json.loads((run_dir / "summary.json").read_text())["body_collision"]
    for key, value in summary["case1"].items():
        assert f"<code>{key}</code>" in text and format_value(key, value) in text
    assert MEANINGS["ee_deviation_m"] in text
    assert "http:" not in text and "https:" not in text and "//" not in text.replace("://", "")


def test_text_is_escaped_and_only_files_that_exist_are_linked(tmp_path):
    folder = tmp_path / "odd name"
    folder.mkdir()
    (folder / "timeline.png").write_bytes(b"\x89PNG")
    summary = {"odd name": {"case1": {"<b>key</b>": "<i>x</i>", "ee_deviation_m": 0.0123, "faults": []}}}
    index = write_report_page(tmp_path, summary, [("odd name", "<script>alert(1)</script> & co"),
                                                  ("absent", "Never run")])
    page = folder / "index.html"
    text = page.read_text(encoding="utf-8")
    assert "<script>alert" not in text and "&lt;script&gt;alert(1)&lt;/script&gt; &amp; co" in text
    assert "<b>key" not in text and "<i>x" not in text and "&lt;i&gt;x&lt;/i&gt;" in text
    assert "0.012 m" in text and "Case 2" not in text.split("<table>")[1]  # only the case it has
    assert "video" not in links_of(page).tags and ".mp4" not in text and ".gif" not in text
    assert set(assert_links_resolve(page)) == {"../index.html", "timeline.png"}
    index_links = assert_links_resolve(index)
    assert "odd%20name/index.html" in index_links and not any("absent" in link for link in index_links)
    assert "Never run" in index.read_text(encoding="utf-8")


def test_a_single_case_page_speaks_of_that_case_and_its_video(tmp_path):
    """`phri-demo run ... --safety on` with video: one case, its own video, no pairing claims."""
    folder = tmp_path / "one"
    folder.mkdir()
    (folder / "case1.mp4").write_bytes(b"\x00\x00\x00\x18ftypmp42")
    (folder / "timeline.png").write_bytes(b"\x89PNG")
    index = write_report_page(tmp_path, {"one": {"case1": {"reach_misses": [], "numbers_valid": True}}},
                              [("one", "One")])
    text = (folder / "index.html").read_text(encoding="utf-8")
    assert "One case: Case 1" in text and "Case 1 beside Case 2" not in text and "both cases" not in text
    assert "without video" not in text and "case1.mp4" in text and "<h2>The case</h2>" in text
    assert html.escape(MEANINGS["reach_misses"]) in text and html.escape(MEANINGS["numbers_valid"]) in text
    top = index.read_text(encoding="utf-8")
    assert "runs twice" not in top and "one case per scenario" in top
    assert "only while a pad reads a touch and the smoothed classifier output" in top


def test_values_read_with_their_units():
    assert format_value("first_contact_s", None) == "none"
    assert format_value("tool_workpiece_contact", True) == "yes"
    assert format_value("stiff_after_s", 0.5) == "0.50 s"
    assert format_value("ee_travel_during_distraction_m", 0.07986) == "0.080 m"
    assert format_value("frame_accuracy", 0.85075) == "85.1 %"
    assert format_value("raw_flips_hidden", 21) == "21"
    assert format_value("faults", ["pad_delay:0.3"]) == "pad_delay:0.3"


# ---------------------------------------------------------------------------------------------
# In a real browser

def find_browser() -> str | None:
    return next((path for path in map(shutil.which, ("chromium", "chromium-browser", "google-chrome")) if path),
                None)


LAUNCHER = ("import os, sys; os.dup2(int(sys.argv[1]), 3); os.dup2(int(sys.argv[2]), 4); "
            "os.execv(sys.argv[3], sys.argv[3:])")


class DevTools:
    """Chromium's DevTools protocol over ``--remote-debugging-pipe`` (no websocket library):
    JSON messages ended by a NUL byte, commands on the browser's fd 3, replies and events on fd 4."""

    def __init__(self, browser: str, profile: Path):
        to_browser, self._out = os.pipe()
        self._in, from_browser = os.pipe()
        # the launcher moves them onto 3 and 4, so they must not be 3 or 4 already
        to_browser, from_browser = (_above_four(fd) for fd in (to_browser, from_browser))
        self.proc = subprocess.Popen(
            [sys.executable, "-c", LAUNCHER, str(to_browser), str(from_browser), browser, "--headless",
             "--no-sandbox", "--disable-gpu", "--no-first-run", "--remote-debugging-pipe",
             f"--user-data-dir={profile}", "about:blank"],
            pass_fds=(to_browser, from_browser), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_browser)
        os.close(from_browser)
        self._buffer, self._id, self.events = b"", 0, []

    def send(self, method: str, session: str | None = None, **params) -> dict:
        self._id += 1
        message = {"id": self._id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        os.write(self._out, json.dumps(message).encode() + b"\0")
        while True:
            reply = self._read()
            if reply.get("id") == self._id:
                assert "error" not in reply, f"{method}: {reply['error']}"
                return reply.get("result", {})
            self.events.append(reply)

    def wait_for(self, method: str, timeout_s: float = 30.0) -> None:
        deadline = time.monotonic() + timeout_s
        while not any(e.get("method") == method for e in self.events):
            self.events.append(self._read(deadline - time.monotonic()))

    def _read(self, timeout_s: float = 30.0) -> dict:
        while b"\0" not in self._buffer:
            ready, _, _ = select.select([self._in], [], [], max(timeout_s, 0.0))
            assert ready, "the browser did not answer in time"
            chunk = os.read(self._in, 1 << 16)
            assert chunk, "the browser closed its DevTools pipe"
            self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(message)

    def close(self) -> None:
        try:
            self.send("Browser.close")
            self.proc.wait(timeout=10)
        except (AssertionError, OSError, subprocess.TimeoutExpired):
            self.proc.kill()
        finally:
            os.close(self._out)
            os.close(self._in)


def _above_four(fd: int) -> int:
    high = fcntl.fcntl(fd, fcntl.F_DUPFD, 10)
    os.close(fd)
    return high


VIDEO_STATES = ("Array.from(document.querySelectorAll('video'), v => ({src: v.getAttribute('src'), "
                "state: Number(v.dataset.readyState), error: v.dataset.error || null}))")


def open_in_browser(browser: str, page: Path, profile: Path) -> tuple[list[dict], list[str], int]:
    """Load ``page``, wait until every video has loaded its metadata or failed (the page's own
    script notes both in data attributes); returns the videos, the console/log/exception errors,
    and the number of <img> elements shown."""
    tools = DevTools(browser, profile)
    try:
        target = tools.send("Target.createTarget", url="about:blank")["targetId"]
        session = tools.send("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            tools.send(f"{domain}.enable", session)
        tools.send("Page.navigate", session, url=page.as_uri())
        tools.wait_for("Page.loadEventFired")
        deadline = time.monotonic() + 20
        while True:
            videos = tools.send("Runtime.evaluate", session, expression=VIDEO_STATES, returnByValue=True)
            videos = videos["result"]["value"]
            if all(v["state"] >= 1 or v["error"] for v in videos) or time.monotonic() > deadline:
                break
            time.sleep(0.1)
        shown = tools.send("Runtime.evaluate", session, returnByValue=True,
                           expression="Array.from(document.images).filter(i => !i.hidden && i.complete "
                                      "&& i.naturalWidth > 0).length")["result"]["value"]
    finally:
        tools.close()
    errors = []
    for event in tools.events:
        method, params = event.get("method"), event.get("params", {})
        if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            errors.append(f"console.{params['type']}: {[a.get('value') for a in params.get('args', [])]}")
        elif method == "Runtime.exceptionThrown":
            errors.append(f"exception: {params['exceptionDetails'].get('text')}")
        elif method == "Log.entryAdded" and params["entry"].get("level") == "error":
            errors.append(f"log: {params['entry'].get('text')} {params['entry'].get('url', '')}")
    return videos, errors, shown


@pytest.fixture(scope="module")
def browser() -> str:
    path = find_browser()
    if path is None:
        pytest.skip("no chromium, chromium-browser or google-chrome on PATH (apt-get install -y chromium)")
    return path


def test_in_chromium_the_videos_load_and_nothing_logs_an_error(run_dir, browser, tmp_path):
    videos, errors, shown = open_in_browser(browser, run_dir / "body_collision" / "index.html", tmp_path)
    assert sorted(v["src"] for v in videos) == ["case1.mp4", "case2.mp4", "side_by_side.mp4"]
    for video in videos:
        assert video["error"] is None and video["state"] >= 1, f"{browser} could not open {video}"
    assert errors == []
    assert shown >= 1  # the timeline
    _, errors, shown = open_in_browser(browser, run_dir / "index.html", tmp_path)
    assert errors == [] and shown == 1  # the GIF thumbnail


def test_in_chromium_an_undecodable_video_gives_way_to_its_gif_and_errors_are_seen(browser, tmp_path):
    folder = tmp_path / "broken"
    folder.mkdir()
    (folder / "side_by_side.mp4").write_bytes(b"not a video at all" * 64)
    write_gif([np.full((16, 32, 3), c, np.uint8) for c in (40, 200)], folder / "side_by_side.gif")
    write_report_page(tmp_path, {}, [("broken", "Broken video")])
    videos, errors, shown = open_in_browser(browser, folder / "index.html", tmp_path / "profile")
    assert len(videos) == 1 and videos[0]["error"] is not None
    assert shown == 1  # the GIF in the video's place
    # the harness does see errors: a page that logs one and misses a file
    (tmp_path / "faulty.html").write_text("<img src='missing.png'><script>console.error('seen')</script>")
    _, errors, _ = open_in_browser(browser, tmp_path / "faulty.html", tmp_path / "profile2")
    assert any("seen" in e for e in errors) and any("missing.png" in e or "ERR_FILE_NOT_FOUND" in e for e in errors)


def test_a_stopped_compare_says_what_did_not_finish_and_hides_its_partial_files(tmp_path):
    done = {"case1": {"frame_accuracy": 0.9}, "case2": {"frame_accuracy": 0.5}}
    for name in ("a", "b"):
        (tmp_path / name).mkdir()
    for stem in ("case1", "case2"):
        (tmp_path / "b" / f"{stem}_frames.csv").write_text("t\n0\n")  # case2's is partial
    write_report_page(tmp_path, {"a": done, "b": {"case1": done["case1"]}}, [("a", "A"), ("b", "B")],
                      paired=True, stopped="SIGINT")
    index = (tmp_path / "index.html").read_text()
    assert "This run was stopped (SIGINT)" in index and "one case per scenario" not in index
    page_b = (tmp_path / "b" / "index.html").read_text()
    assert "Not finished" in page_b and "after Case 1" in page_b
    assert "case1_frames.csv" in links_of(tmp_path / "b" / "index.html").links
    assert "case2_frames.csv" not in page_b  # partial: not offered as data
    assert "Not finished" not in (tmp_path / "a" / "index.html").read_text()


def test_per_phase_numbers_read_as_numbers_with_a_meaning():
    assert format_value("phase_accuracy", {"A": 1.0, "B": 0.8333333333333334, "C": None}) == "A 100.0 %, B 83.3 %, C none"
    assert MEANINGS["phase_accuracy"]
