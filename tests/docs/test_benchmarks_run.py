"""The quick benchmark scripts run at their smallest sizes and write the figures they promise
(their numbers are for people to read, not for a test to judge), and a bad size is one line."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def run(script: str, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(REPO / "benchmarks" / script), *args], cwd=cwd,
                          capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("script, args, keys", [
    ("pipeline_latency.py", ["--frames", "200"], None),
    ("sim_step.py", ["--seconds", "0.5", "--frames", "3"], {"physics_rtf_1khz", "fps_320_tiny"}),
    ("perception_frame.py", ["--frames", "3"], None),
    ("dataset_speed.py", ["--episodes", "1", "--seconds", "8", "--physics-hz", "250"], {"results"}),
])
def test_a_quick_benchmark_runs_small_and_writes_its_json(tmp_path, script, args, keys):
    done = run(script, *args, "--json", str(tmp_path / "b.json"), cwd=tmp_path)
    assert done.returncode == 0, done.stderr[-2000:]
    figures = json.loads((tmp_path / "b.json").read_text())
    assert figures and (keys is None or keys <= set(figures))
    assert "Traceback" not in done.stderr


@pytest.mark.parametrize("script, args, message", [
    ("pipeline_latency.py", ["--frames", "0"], "must be >= 1"),
    ("dataset_speed.py", ["--episodes", "0"], "episodes must be a whole number >= 1"),
    ("safety_page.py", ["nowhere"], "nowhere: no summary.json there"),
])
def test_a_bad_size_or_folder_is_one_line(tmp_path, script, args, message):
    done = run(script, *args, cwd=tmp_path)
    assert done.returncode == 2 and message in done.stderr and "Traceback" not in done.stderr


def test_the_safety_page_is_not_made_without_the_commands_that_made_it(tmp_path):
    # a page whose "Made with" block lost its commands cannot be made again from them
    (tmp_path / "rows").mkdir()
    (tmp_path / "rows" / "summary.json").write_text("{}")
    done = run("safety_page.py", "rows", "--out", str(tmp_path / "page.md"), cwd=tmp_path)
    assert done.returncode == 2 and "give --command" in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "page.md").exists()


def test_the_committed_safety_page_shows_the_commands_that_made_it():
    sys.path.insert(0, str(REPO / "benchmarks"))
    try:
        from safety_page import shown_command
    finally:
        sys.path.remove(str(REPO / "benchmarks"))
    command = shown_command(REPO / "docs" / "safety.md")
    assert command and "phri-demo sweep --episodes 200 --faults none" in command
    assert "benchmarks/safety_page.py" in command
