"""`run` and `compare` as a user drives them: scenario files from anywhere, outputs that say what
made them, folders never mixed with another run's outputs, a clean stop on SIGINT / SIGTERM."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest

from demo import cli

REPO = Path(__file__).resolve().parents[2]

MY_SCENARIO = textwrap.dedent('''
    import math
    from demo.scenarios import Scenario
    from demo.script import Script

    def script(seed: int) -> Script:
        return (Script(seed)
                .at(0.0).stand_at((1.2, -0.3), yaw=math.radians(-171)).look_at("workpiece").mark("A")
                .at(0.6).reach("right", "right_wrist", duration=1.2)
                .at(2.0).grasp("right").mark("B")
                .at(2.4).guide("right", velocity=(0.012, 0.0, 0.0), duration=1.5).mark("C")
                .at(4.0).release("right")
                .end_at(4.5))

    SCENARIO = Scenario("{name}", "My scenario", script, build="female_p50")
''')


def scenario_file(folder: Path, name: str = "my_scenario", declared: str | None = None) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.py"
    path.write_text(MY_SCENARIO.format(name=declared or name))
    return path


def test_a_scenario_file_outside_the_repository_runs_and_says_what_made_it(tmp_path):
    path = scenario_file(tmp_path / "my_scenarios")
    out = tmp_path / "out"
    assert cli.main(["run", str(path), "--safety", "on", "--no-video", "--out", str(out), "--seed", "3"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    case = summary["my_scenario"]["case1"]
    assert case["tool_workpiece_contact"] is False and set(case["phase_accuracy"]) == {"A", "B", "C"}
    run = json.loads((out / "run.json").read_text())
    assert run["scenarios"] == ["my_scenario"] and run["seed"] == 3 and run["cases"] == ["case1"]
    assert run["model"]["path"].endswith("default_train.csv") and len(run["model"]["sha256"]) == 64
    assert {"python", "pybullet", "numpy"} <= set(run["versions"]) and run["faults"] == []
    assert (out / "my_scenario" / "timeline.png").is_file() and (out / "my_scenario" / "frames.csv").is_file()


def test_a_folder_with_another_runs_outputs_is_refused_unless_overwrite(tmp_path, capsys):
    path = scenario_file(tmp_path / "s")
    out = tmp_path / "out"
    args = ["run", str(path), "--safety", "off", "--no-video", "--out", str(out)]
    assert cli.main(args) == 0
    (out / "notes.txt").write_text("mine")
    assert cli.main(args) == 2
    assert "holds another run's outputs" in capsys.readouterr().err
    assert cli.main(args[:1] + ["--safety", "on"] + args[1:2] + args[4:] + ["--overwrite"]) == 0
    frames = (out / "my_scenario" / "frames.csv").read_text().splitlines()
    assert all(",off," not in row for row in frames[1:])  # the old Case 2 is gone, not merged
    assert not (out / "my_scenario" / "case2_frames.csv").exists() and (out / "notes.txt").is_file()


def test_overwrite_clears_only_what_a_run_wrote_and_checks_the_training_data_first(tmp_path, capsys):
    path = scenario_file(tmp_path / "s")
    out = tmp_path / "out"
    args = ["run", str(path), "--safety", "off", "--no-video", "--out", str(out)]
    assert cli.main(args) == 0
    site = out / "website"  # someone's own folder beside the outputs, with files of the same names
    site.mkdir()
    for name in ("summary.json", "index.html", "frames.csv"):
        (site / name).write_text("mine")
    few = tmp_path / "few.csv"
    few.write_text("1,0.1,0,0.1,0,1\n0,1,0,1,0,0\n1,0.2,0,0.1,0,1\n")
    before = sorted(p.relative_to(out) for p in out.rglob("*"))
    assert cli.main(args + ["--overwrite", "--train-data", str(few)]) == 2  # refused before clearing anything
    assert "knn11 needs at least 11 rows" in capsys.readouterr().err
    assert sorted(p.relative_to(out) for p in out.rglob("*")) == before
    assert cli.main(args + ["--overwrite"]) == 0
    assert all((site / name).read_text() == "mine" for name in ("summary.json", "index.html", "frames.csv"))


def test_a_folder_of_someone_elses_pages_is_refused_without_suggesting_overwrite(tmp_path, capsys):
    # the first answer said "add --overwrite", which was then refused too
    path = scenario_file(tmp_path / "s")
    out = tmp_path / "site"
    out.mkdir()
    (out / "index.html").write_text("<html>")
    args = ["run", str(path), "--safety", "on", "--no-video", "--out", str(out)]
    for extra in ([], ["--overwrite"]):
        assert cli.main(args + extra) == 2
        err = capsys.readouterr().err
        assert "were not written by a `phri-demo run`" in err and "add --overwrite" not in err
    assert (out / "index.html").read_text() == "<html>"


def test_a_sweep_and_a_run_do_not_share_a_folder(tmp_path, capsys):
    path = scenario_file(tmp_path / "s")
    run_out, sweep_out = tmp_path / "run", tmp_path / "sweep"
    assert cli.main(["run", str(path), "--safety", "off", "--no-video", "--out", str(run_out)]) == 0
    summary = (run_out / "summary.json").read_text()
    assert cli.main(["sweep", "--episodes", "1", "--faults", "none", "--out", str(run_out), "--no-progress"]) == 2
    assert "holds a run's outputs" in capsys.readouterr().err
    assert (run_out / "summary.json").read_text() == summary
    sweep_out.mkdir()
    (sweep_out / "sweep.csv").mkdir()  # not a file
    assert cli.main(["sweep", "--episodes", "1", "--faults", "none", "--out", str(sweep_out), "--no-progress"]) == 2
    assert "sweep.csv there is not a file" in capsys.readouterr().err
    (sweep_out / "sweep.csv").rmdir()
    (sweep_out / "sweep.json").write_text("{}")
    for extra in ([], ["--overwrite"]):  # a sweep's folder, even with --overwrite
        assert cli.main(["run", str(path), "--safety", "off", "--no-video", "--out", str(sweep_out), *extra]) == 2
        assert "holds a sweep's outputs (sweep.json)" in capsys.readouterr().err
    assert (sweep_out / "sweep.json").read_text() == "{}"


def test_a_scenario_named_unlike_its_file_fails_before_any_simulation(tmp_path, capsys):
    path = scenario_file(tmp_path, "wrong", declared="other")
    start = time.perf_counter()
    assert cli.main(["run", str(path), "--safety", "on", "--out", str(tmp_path / "o")]) == 2
    assert "named 'other' but the file is 'wrong'" in capsys.readouterr().err
    assert time.perf_counter() - start < 5.0 and not (tmp_path / "o").exists()


def test_a_model_file_runs_the_robot_and_is_named_when_given_as_data(tmp_path, capsys):
    model = tmp_path / "m.json"
    assert cli.main(["train", "--data", "default", "--out", str(model)]) == 0
    path = scenario_file(tmp_path / "s")
    out = tmp_path / "out"
    assert cli.main(["run", str(path), "--safety", "on", "--no-video", "--out", str(out), "--model", str(model)]) == 0
    assert json.loads((out / "run.json").read_text())["model"]["kind"] == "model file"
    capsys.readouterr()
    assert cli.main(["run", str(path), "--safety", "on", "--out", str(tmp_path / "o2"), "--train-data", str(model)]) == 2
    assert "is a model file" in capsys.readouterr().err


def _children(pid: int) -> list[int]:
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True, text=True).stdout
    return [int(p) for p in out.split()]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as f:  # a zombie is gone for our purpose
        return f.read().split()[2] != "Z"


@pytest.mark.parametrize("sig, code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_compare_stops_its_workers_on_a_signal_and_exits_with_one_line(tmp_path, sig, code):
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "demo.cli", "compare", "--no-video", "--out", str(out),
                             "--scenarios", "body_collision"], cwd=REPO, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    workers: list[int] = []
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not list(out.glob("*/case*_frames.csv")):
        workers = _children(proc.pid) or workers
        time.sleep(0.2)
    time.sleep(1.0)
    workers = _children(proc.pid) or workers
    assert workers, "compare started no workers"
    start = time.monotonic()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=20)
    assert proc.returncode == code
    assert "Traceback" not in err and f"stopped by {signal.Signals(sig).name}" in err
    time.sleep(max(0.0, 2.0 - (time.monotonic() - start)))
    assert not [w for w in workers if _alive(w)]  # no orphan keeps writing into --out
    # what is left says it is unfinished (the index called it "one case per scenario (phri-demo run)")
    assert json.loads((out / "run.json").read_text())["stopped"] == signal.Signals(sig).name
    index = (out / "index.html").read_text()
    assert "This run was stopped" in index and "one case per scenario" not in index
    assert "Not finished" in (out / "body_collision" / "index.html").read_text()


@pytest.mark.parametrize("command", [
    ["dataset", "--episodes", "6", "--seconds", "20", "--jobs", "2", "--out", "{out}/data.csv"],
    ["sweep", "--episodes", "6", "--faults", "none", "--jobs", "2", "--out", "{out}/sweep"],
])
def test_sigterm_stops_the_joblib_workers_of_dataset_and_sweep(tmp_path, command):
    # SIGTERM's default action killed the parent alone: its loky workers went on simulating
    out = tmp_path / "out"
    out.mkdir()
    argv = [a.replace("{out}", str(out)) for a in command]
    proc = subprocess.Popen([sys.executable, "-m", "demo.cli", *argv], cwd=REPO, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    workers: list[int] = []
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(workers) < 2:
        workers = _children(proc.pid)
        time.sleep(0.2)
    time.sleep(3.0)  # the workers are simulating
    workers = _children(proc.pid) or workers
    assert len(workers) >= 2, f"{command[0]} started no workers"
    proc.send_signal(signal.SIGTERM)
    said, err = proc.communicate(timeout=30)
    assert proc.returncode == 143 and "Traceback" not in err, err[-2000:]  # 128 + SIGTERM, as compare
    assert "stopped" in err or "interrupted" in said  # the sweep writes its summary and says so
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and [w for w in workers if _alive(w)]:
        time.sleep(0.2)
    assert not [w for w in workers if _alive(w)]


@pytest.mark.parametrize("command", [
    ["compare", "--no-video", "--out", "{out}/run", "--scenarios", "body_collision"],
    # joblib's loky workers outlived a killed dataset run for minutes, one blocked writing to it
    ["dataset", "--episodes", "6", "--seconds", "20", "--jobs", "2", "--out", "{out}/data.csv"],
    ["sweep", "--episodes", "6", "--faults", "none", "--jobs", "2", "--out", "{out}/sweep"],
])
def test_workers_end_themselves_when_the_command_is_killed(tmp_path, command):
    out = tmp_path / "out"
    out.mkdir()
    argv = [a.replace("{out}", str(out)) for a in command]
    proc = subprocess.Popen([sys.executable, "-m", "demo.cli", *argv], cwd=REPO, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    workers: list[int] = []
    while time.monotonic() < deadline and len(workers) < 2:
        workers = _children(proc.pid)
        time.sleep(0.2)
    time.sleep(3.0)  # the workers are simulating
    workers = _children(proc.pid) or workers
    proc.kill()
    proc.wait()
    deadline = time.monotonic() + 5.0
    while time.monotonic() < deadline and [w for w in workers if _alive(w)]:
        time.sleep(0.2)
    assert workers and not [w for w in workers if _alive(w)]


def test_a_metrics_function_that_fails_costs_its_numbers_not_the_case(tmp_path):
    path = tmp_path / "listed.py"
    path.write_text("from demo.scenarios import Scenario\nfrom demo.script import Script\n"
                    "SCENARIO = Scenario('listed', 't', lambda s: Script(s).at(0).stand_at((1.2, -0.3)).end_at(2),\n"
                    "                    metrics=lambda case: [1, 2])\n")
    out = tmp_path / "out"
    with pytest.warns(UserWarning, match="its metrics failed"):
        assert cli.main(["run", str(path), "--safety", "on", "--no-video", "--out", str(out)]) == 0
    case = json.loads((out / "summary.json").read_text())["listed"]["case1"]
    assert "returned a list, not a dict" in case["metrics_error"] and case["errors"] == 0
    assert (out / "listed" / "case1_frames.csv").is_file() and (out / "listed" / "timeline.png").is_file()


def test_compare_takes_a_metrics_function_of_its_own_numbers(tmp_path):
    """A user's metrics need not give the generic keys (wall_s, sim_s): the case adds them."""
    path = tmp_path / "own.py"
    path.write_text("from demo.scenarios import Scenario\nfrom demo.script import Script\n\n\n"
                    "def numbers(case):\n    return {'frames': len(case.records)}\n\n\n"
                    "SCENARIO = Scenario('own', 't', lambda s: Script(s).at(0).stand_at((1.2, -0.3)).end_at(2),\n"
                    "                    metrics=numbers)\n")
    out = tmp_path / "out"
    assert cli.main(["compare", "--scenarios", str(path), "--no-video", "--jobs", "1", "--out", str(out)]) == 0
    cases = json.loads((out / "summary.json").read_text())["own"]
    assert set(cases) == {"case1", "case2"}
    assert all(c["frames"] > 0 and c["sim_s"] == pytest.approx(2.0, abs=0.11) for c in cases.values())


@pytest.mark.parametrize("name", ["..", ".", "", "a/b", 3])
def test_a_scenario_name_is_one_plain_folder_name(name):
    from demo.scenarios import Scenario

    with pytest.raises(ValueError, match="plain folder name"):
        Scenario(name, "t", lambda s: None)


def test_a_scenario_build_is_a_name_and_metrics_must_fit_json():
    from types import SimpleNamespace

    from demo.runs.cases import scenario_numbers
    from demo.scenarios import Scenario

    with pytest.raises(ValueError, match="build must be a build's name"):
        Scenario("x", "t", lambda s: None, build=["male_p50"])
    odd = Scenario("x", "t", lambda s: None, metrics=lambda case: {"frames": {1, 2}})
    with pytest.warns(UserWarning, match="its metrics failed"):
        numbers = scenario_numbers(odd, SimpleNamespace(records=[]))
    assert "metrics" in numbers["metrics_error"]


def test_the_parent_watch_never_runs_in_the_process_that_made_the_pool():
    # joblib may run the tasks in the calling process: watching there, a closing shell ended the run
    from demo.runs import pool

    pool.watch_parent(os.getpid())
    assert not pool._watching_parent
    assert not [t for t in threading.enumerate() if t.name == "watch-parent"]


def test_a_run_stopped_by_ctrl_c_leaves_a_folder_that_says_so(tmp_path):
    # compare marked its folder stopped; run left run.json and partial files that looked finished
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "demo.cli", "run", "distracted_guidance", "--safety", "on",
                             "--no-video", "--out", str(out)], cwd=REPO, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (out / "run.json").is_file():
        time.sleep(0.1)
    time.sleep(1.0)  # into the case's 20 s of simulation
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130 and "Traceback" not in err
    assert json.loads((out / "run.json").read_text())["stopped"] == "SIGINT"
    assert "This run was stopped" in (out / "index.html").read_text()
