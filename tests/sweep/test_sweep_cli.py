"""`phri-demo sweep` end to end on tiny sweeps (2 episodes of 6 s): the CSV's exact header, the
summary and report, resuming, the same rows for any --jobs or backend, and bad input."""
from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from demo.cli import main
from demo.sweep.config import PIPELINE_HZ
from demo.sweep.files import HEADER

REPO = Path(__file__).resolve().parents[2]
ARGS = ["sweep", "--episodes", "2", "--seconds", "6", "--seed", "4", "--no-progress"]
EXPECTED_HEADER = ("episode,seed,fault,case,build,unsafe_follow_s,unsafe_follow_pushed_s,false_stop_s,"
                   "tool_workpiece_contact,unsafe_follow_pushed_excess_s,stiffen_latency_s,regain_latency_s,"
                   "ee_travel_unintentional_m,peak_force_n,peak_force_region,peak_force_ratio_iso,"
                   "invalid_fraction,errors")


def lines(path: Path) -> list[str]:
    return path.read_text().splitlines()


def body(path: Path, fault: str | None = None) -> set[str]:
    """The complete rows (a line cut short by a crash is left out), of one fault or all."""
    rows = [line for line in lines(path)[1:] if line.count(",") == len(HEADER) - 1]
    return {line for line in rows if fault is None or line.split(",")[2] == fault}


def untimed_text(text: str) -> list[dict]:
    """The details records in file order, without the pair's measured CPU and wall time."""
    return [{k: v for k, v in json.loads(line).items() if k not in ("cpu_s", "wall_s")} for line in text.splitlines()]


def untimed(path: Path) -> list[dict]:
    return untimed_text(path.read_text())


@pytest.fixture(scope="module")
def two_jobs(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep") / "two"
    assert main(ARGS + ["--faults", "none,camera_freeze", "--jobs", "2", "--out", str(out)]) == 0
    return out


def test_writes_the_csv_with_exactly_the_header_and_one_row_per_episode_fault_case(two_jobs):
    rows = lines(two_jobs / "sweep.csv")
    assert rows[0] == EXPECTED_HEADER == ",".join(HEADER)
    records = list(csv.DictReader(rows))
    assert sorted((r["episode"], r["fault"], r["case"]) for r in records) == sorted(
        (e, f, c) for e in "01" for f in ("none", "camera_freeze") for c in ("case1", "case2"))
    for r in records:
        assert r["errors"] == "0" and r["tool_workpiece_contact"] in "01"
        assert float(r["unsafe_follow_s"]) >= 0.0
        # Case 2 runs on its pads alone (no camera): perception's share is Case 1's alone
        assert 0.0 <= float(r["invalid_fraction"]) <= 1.0 if r["case"] == "case1" else r["invalid_fraction"] == ""
    # both cases of a pair ran the same person
    by_pair = {}
    for r in records:
        by_pair.setdefault((r["episode"], r["fault"]), set()).add((r["seed"], r["build"]))
    assert all(len(v) == 1 for v in by_pair.values())


def test_summary_and_report(two_jobs):
    summary = json.loads((two_jobs / "summary.json").read_text())
    assert set(summary["faults"]) == {"none", "camera_freeze"}
    block = summary["faults"]["camera_freeze"]
    assert block["n"] == 2 and set(block) >= {"case1", "case2", "n"}
    assert set(block["case1"]["unsafe_follow_s"]) >= {"mean", "ci95"}
    assert summary["throughput_pairs_per_min"] > 0
    assert summary["settings"]["physics_hz"] == 250.0 and summary["settings"]["pipeline_hz"] == PIPELINE_HZ == 4.0
    assert (two_jobs / "report.png").stat().st_size > 10_000
    # the false stop's causes add up to it; Case 2 listens to the pads alone, so only "no touch"
    for fault, block in summary["faults"].items():
        for case in ("case1", "case2"):
            causes = block[case]["false_stop_by_cause_fraction"]
            assert sum(causes.values()) == pytest.approx(block[case]["false_stop_fraction"]), (fault, case)
            assert 0.0 <= block[case]["false_stop_beyond_delay_fraction"] <= block[case]["false_stop_fraction"]
        assert block["case2"]["false_stop_by_cause_fraction"]["unperceived"] == 0.0
        assert block["case2"]["false_stop_by_cause_fraction"]["classifier"] == 0.0
    details = [json.loads(line) for line in lines(two_jobs / "sweep_details.jsonl")]
    for d in details:  # every latency event carries the length of its period
        assert all(len(e) == 4 and e[3] > 0 for e in d["stiffen"] + d["regain"])
    windows = {d["window"] and tuple(d["window"]) for d in details if d["fault"] == "camera_freeze"}
    assert None not in windows and len(windows) == 2  # one drawn window per episode


def test_resumes_runs_nothing_again_and_reruns_deleted_or_cut_rows(two_jobs, capsys):
    csv_path = two_jobs / "sweep.csv"
    before = lines(csv_path)
    first = json.loads((two_jobs / "summary.json").read_text())
    assert main(ARGS + ["--faults", "none,camera_freeze", "--jobs", "2", "--out", str(two_jobs)]) == 0
    assert lines(csv_path) == before
    assert "0 pairs in" in capsys.readouterr().out
    # nothing ran: the outputs are made again, keeping the throughput measured when the pairs ran
    summary = json.loads((two_jobs / "summary.json").read_text())
    assert summary["throughput_pairs_per_min"] == first["throughput_pairs_per_min"]
    assert summary["run"]["throughput_from_previous_run"]
    assert (summary["run"]["pairs_run"], summary["run"]["wall_s"]) == (first["run"]["pairs_run"], first["run"]["wall_s"])
    # a deleted row, and the last row cut in half as by a crash
    deleted = next(line for line in before[1:] if line.split(",")[2:4] == ["camera_freeze", "case2"])
    kept = [line for line in before if line != deleted]
    csv_path.write_text("\n".join(kept[:-1]) + "\n" + kept[-1][:20])
    details_path = two_jobs / "sweep_details.jsonl"
    details_before = details_path.read_bytes()
    details_path.write_bytes(details_before + details_before[:-7])  # each record again, the last one cut
    assert main(ARGS + ["--faults", "none,camera_freeze", "--jobs", "1", "--out", str(two_jobs)]) == 0
    # the two rows re-run, the fragment gone, every line once and in order: the bytes of before
    assert lines(csv_path) == before
    assert untimed(details_path) == untimed_text(details_before.decode())


def test_a_line_cut_inside_its_last_field_is_no_row(two_jobs):
    from demo.sweep.files import read_rows

    text = (two_jobs / "sweep.csv").read_text()
    cut = two_jobs.parent / "cut"
    cut.mkdir(exist_ok=True)
    (cut / "sweep.csv").write_text(text[:-2])  # its line ending lost: every field there, yet cut
    assert len(read_rows(cut / "sweep.csv")) == len(read_rows(two_jobs / "sweep.csv")) - 1


def test_same_bytes_with_one_job(two_jobs, tmp_path):
    # rows are appended as pairs finish (two workers: in any order), and written in key order at the end
    assert main(ARGS + ["--faults", "none,camera_freeze", "--jobs", "1", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "sweep.csv").read_bytes() == (two_jobs / "sweep.csv").read_bytes()
    assert untimed(tmp_path / "sweep_details.jsonl") == untimed(two_jobs / "sweep_details.jsonl")


def test_one_spelling_per_fault():
    from demo.sweep.config import parse_fault_list

    specs = [c.spec for c in parse_fault_list("pad_delay,camera_drop@1.0-3.0,spurious_skeletons:03", 20.0)]
    assert specs == ["pad_delay:0.5", "camera_drop@1-3", "spurious_skeletons:3"]
    assert [c.spec for c in parse_fault_list("pad_delay:0.50,camera_drop@1-3", 20.0)] == specs[:2]
    with pytest.raises(Exception, match="more than once"):
        parse_fault_list("pad_delay,pad_delay:0.50", 20.0)


def test_ray_backend_gives_the_local_rows(two_jobs, tmp_path):
    pytest.importorskip("ray")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")])}
    result = subprocess.run([sys.executable, "-m", "demo.cli", *ARGS, "--faults", "camera_freeze", "--jobs", "2",
                             "--backend", "ray", "--out", str(tmp_path)], cwd=REPO, env=env, capture_output=True,
                            text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    assert body(tmp_path / "sweep.csv") == body(two_jobs / "sweep.csv", "camera_freeze")


@pytest.mark.parametrize("extra, option", [
    (["--faults", "none,camera_frieze"], "--faults"),
    (["--faults", "camera_delay:fast"], "--faults"),
    (["--faults", "camera_freeze@5-3"], "--faults"),
    (["--faults", "pad_delay:6"], "--faults"),  # as long as the 6 s episodes: nothing would arrive
    (["--faults", "camera_freeze@7-9"], "--seconds"),
    (["--faults", "pad_stuck_on:no_such_pad"], "--faults"),
    (["--faults", "none", "--episodes", "0"], "--episodes"),
    (["--faults", "none", "--jobs", "0"], "--jobs"),
    (["--faults", "none", "--seconds", "2"], "--seconds"),
    (["--faults", "none", "--address", "auto"], "--address"),
    (["--faults", "none", "--pipeline-hz", "3"], "--pipeline-hz"),
    (["--faults", "none", "--pipeline-hz", "nan"], "--pipeline-hz"),
])
def test_bad_input_is_one_line_naming_the_option_and_exit_2(extra, option, tmp_path, capsys):
    assert main(ARGS + extra + ["--out", str(tmp_path / "out")]) == 2  # a later --episodes wins
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and option in err, err
    assert not (tmp_path / "out" / "sweep.csv").exists()


def test_unwritable_out_is_refused_before_any_work(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    assert main(ARGS + ["--faults", "none", "--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--out" in err, err


def test_a_folder_with_other_settings_is_refused(two_jobs, capsys):
    assert main(["sweep", "--episodes", "2", "--seconds", "7", "--seed", "4", "--faults", "none",
                 "--no-progress", "--out", str(two_jobs)]) == 2
    assert "seconds" in capsys.readouterr().err


def test_another_pipeline_rate_is_run_recorded_and_not_mixed_with_the_default(two_jobs, tmp_path, capsys):
    out = tmp_path / "five"
    assert main(ARGS + ["--episodes", "1", "--faults", "none", "--pipeline-hz", "5", "--out", str(out)]) == 0
    assert json.loads((out / "sweep.json").read_text())["pipeline_hz"] == 5.0
    assert json.loads((two_jobs / "sweep.json").read_text())["pipeline_hz"] == 4.0  # the default
    details = [json.loads(line) for line in lines(out / "sweep_details.jsonl")]
    default = {d["case"]: d for d in map(json.loads, lines(two_jobs / "sweep_details.jsonl"))
               if d["episode"] == 0 and d["fault"] == "none"}
    for d in details:  # 6 s at 5 frames a second, against 4 (both ends counted)
        assert d["frames"] == 31 and default[d["case"]]["frames"] == 25, (d["frames"], default[d["case"]]["frames"])
    capsys.readouterr()
    assert main(ARGS + ["--faults", "none", "--pipeline-hz", "5", "--out", str(two_jobs)]) == 2
    assert "pipeline_hz" in capsys.readouterr().err


def test_a_pair_that_crashes_is_logged_not_written_and_fails_the_run(tmp_path, monkeypatch, capsys):
    import demo.sweep.worker as worker

    def broken(task):
        raise RuntimeError("simulated bug")

    monkeypatch.setattr(worker, "run_pair", broken)
    assert main(ARGS + ["--episodes", "1", "--faults", "none", "--jobs", "1", "--out", str(tmp_path)]) == 1
    assert lines(tmp_path / "sweep.csv") == [EXPECTED_HEADER]
    assert "simulated bug" in (tmp_path / "sweep_errors.log").read_text()
    assert "1 pairs crashed" in capsys.readouterr().out


def test_help_names_every_fault_and_the_rates():
    from demo.cli import build_parser
    from demo.sensors.faults import FAULTS
    from demo.sweep.config import PHYSICS_HZ, PIPELINE_HZ

    text = " ".join(build_parser()._subparsers._group_actions[0].choices["sweep"].format_help().split())
    listed = text.split("Names: ")[1].split(" --seed")[0].replace(",", " ").split()
    assert listed == list(FAULTS)
    assert f"physics {PHYSICS_HZ:g} Hz, pipeline {PIPELINE_HZ:g} Hz" in text


def test_ctrl_c_keeps_the_finished_pairs_and_the_same_command_goes_on(tmp_path, monkeypatch, capsys):
    import demo.sweep.worker as worker

    real, calls = worker.run_pair, []

    def interrupted_at_the_second(task):
        calls.append(task.episode)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(task)

    monkeypatch.setattr(worker, "run_pair", interrupted_at_the_second)
    argv = ARGS + ["--faults", "none", "--jobs", "1", "--out", str(tmp_path)]
    assert main(argv) == 130
    assert len(lines(tmp_path / "sweep.csv")) == 1 + 2          # the first pair, both cases
    assert "interrupted" in capsys.readouterr().out
    monkeypatch.setattr(worker, "run_pair", real)
    assert main(argv) == 0
    assert len(lines(tmp_path / "sweep.csv")) == 1 + 4


def test_a_folder_made_with_other_episode_draws_is_refused(tmp_path, capsys):
    """sweep.json fingerprints the episode draws: a folder from before a change to them (here,
    its fingerprint edited) would otherwise be resumed with other people in its rows."""
    from demo.sweep.config import SweepConfig

    settings = SweepConfig(episodes=2, faults=(), seed=4, seconds=6.0).settings  # as ARGS
    assert settings["episode_config"] == SweepConfig(episodes=9, faults=(), seed=4, seconds=6.0).settings["episode_config"]
    assert settings["episode_config"] != SweepConfig(episodes=2, faults=(), seed=4, seconds=12.0).settings["episode_config"]
    out = tmp_path / "old"
    out.mkdir()
    (out / "sweep.json").write_text(json.dumps({**settings, "episode_config": "0123456789abcdef"}))
    (out / "sweep.csv").write_text(",".join(HEADER) + "\n")
    assert main(ARGS + ["--faults", "none", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "episode_config '0123456789abcdef'" in err and "seed" not in err and "choose another --out" in err


def test_the_fingerprints_follow_the_planners_code_and_the_robots_data(tmp_path, monkeypatch, capsys):
    """Same numbers, other plans (a change to the planner's code), or another robot: other rows."""
    import dataclasses

    from demo.sweep import episodes
    from demo.sweep.config import SweepConfig

    config = SweepConfig(episodes=2, faults=(), seed=4, seconds=6.0)
    before = config.settings
    real_plan = episodes.plan_episode
    monkeypatch.setattr(episodes, "plan_episode",
                        lambda rng, c: dataclasses.replace(real_plan(rng, c), build="female_p05"))
    assert config.settings["episode_config"] != before["episode_config"]
    monkeypatch.setattr(episodes, "plan_episode", real_plan)
    assert config.settings == before
    # a folder made with another robot's training data is refused, and says so
    out = tmp_path / "other_robot"
    out.mkdir()
    (out / "sweep.json").write_text(json.dumps({**before, "robot_model": "fedcba9876543210"}))
    (out / "sweep.csv").write_text(",".join(HEADER) + "\n")
    assert main(ARGS + ["--faults", "none", "--out", str(out)]) == 2
    assert "robot_model 'fedcba9876543210'" in capsys.readouterr().err


def test_rows_of_an_older_spelling_are_named_when_they_are_not_reused(capsys):
    from demo.sweep.config import SweepConfig, parse_fault_list
    from demo.sweep.runner import _warn_of_older_spellings

    config = SweepConfig(episodes=1, faults=parse_fault_list("none,camera_drop@1-3", 6.0), seconds=6.0)
    _warn_of_older_spellings({(0, 1, "camera_drop@1.0-3.0", "case1"): {}, (0, 1, "none", "case1"): {}}, config)
    err = capsys.readouterr().err
    assert "'camera_drop@1.0-3.0'" in err and "'camera_drop@1-3' runs again" in err


def test_a_folder_holding_files_of_ones_own_is_refused(tmp_path, capsys):
    # its summary.json and report.png were replaced without a word
    (tmp_path / "summary.json").write_text('{"my": "thesis numbers"}')
    assert main(ARGS + ["--faults", "none", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "summary.json there were not written by a sweep" in err and "Traceback" not in err
    assert (tmp_path / "summary.json").read_text() == '{"my": "thesis numbers"}'
    assert not (tmp_path / "sweep.csv").exists()


def test_a_ray_address_that_does_not_answer_is_refused_before_any_work(tmp_path, capsys, monkeypatch):
    pytest.importorskip("ray")
    import socket

    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    assert main(ARGS + ["--faults", "none", "--backend", "ray", "--address", f"127.0.0.1:{port}",
                        "--out", str(tmp_path / "o")]) == 2
    assert "no Ray cluster answers there" in capsys.readouterr().err
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    monkeypatch.setenv("RAY_TMPDIR", str(tmp_path))  # no `ray start` here
    assert main(ARGS + ["--faults", "none", "--backend", "ray", "--address", "auto", "--out", str(tmp_path / "o")]) == 2
    assert "no Ray cluster is running" in capsys.readouterr().err
    assert not (tmp_path / "o" / "sweep.json").exists()


def test_the_throughput_counts_every_run_that_filled_the_folder(two_jobs, tmp_path, capsys):
    # a resume that re-ran one case in a second read as 48 pairs a minute
    import shutil

    folder = tmp_path / "resumed"
    shutil.copytree(two_jobs, folder)
    first = json.loads((folder / "summary.json").read_text())
    text = (folder / "sweep.csv").read_text().splitlines(keepends=True)
    (folder / "sweep.csv").write_text("".join(text[:-1]) + text[-1][:15])  # the last row cut
    assert main(ARGS + ["--faults", "none,camera_freeze", "--jobs", "1", "--out", str(folder)]) == 0
    run = json.loads((folder / "summary.json").read_text())["run"]
    assert run["cases_run"] == 1 and run["cases_run_total"] == first["run"]["cases_run_total"] + 1
    assert run["wall_s_total"] == pytest.approx(first["run"]["wall_s_total"] + run["wall_s"], abs=0.01)
    throughput = json.loads((folder / "summary.json").read_text())["throughput_pairs_per_min"]
    assert throughput == pytest.approx(run["cases_run_total"] / 2 / run["wall_s_total"] * 60, rel=1e-3)
    # a resume asking for fewer faults: the rows it leaves out are counted and said
    assert main(ARGS + ["--faults", "none", "--jobs", "1", "--out", str(folder)]) == 0
    assert json.loads((folder / "summary.json").read_text())["run"]["rows_not_in_summary"] == 4
    assert "also holds 4 rows" in capsys.readouterr().err
