"""No traceback for a user's mistake: every command answers bad input with exit code 2 and one
line naming the file, line or option, before any work."""
from __future__ import annotations

import json

import pytest

from demo import cli


@pytest.fixture
def files(tmp_path):
    f = {"dir": tmp_path, "out": tmp_path / "out"}
    (tmp_path / "good.csv").write_text("".join(f"{i % 2},0.{i % 9 + 1},0,0.2,0,{i % 2}\n" for i in range(30)))
    (tmp_path / "bad_label.csv").write_text("0,1,1,1,0,0\n0,1,1,1,0,5\n")
    (tmp_path / "short_row.csv").write_text("0,1,1,1,0,0\n0,1,1\n")
    (tmp_path / "nan.csv").write_text("0,1,1,1,0,0\n0,nan,1,1,0,0\n")
    (tmp_path / "one_class.csv").write_text("".join("1,0.1,0,0.1,0,0\n" for _ in range(20)))
    (tmp_path / "few.csv").write_text("1,0.1,0,0.1,0,1\n0,1,0,1,0,0\n1,0.2,0,0.1,0,1\n")
    (tmp_path / "binary.csv").write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe\x00\x01")
    (tmp_path / "empty.csv").write_text("")
    (tmp_path / "model.json").write_text(json.dumps({"format": "nothing"}))
    (tmp_path / "afile.txt").write_text("x")
    (tmp_path / "broken_scenario.py").write_text("raise RuntimeError('oops')\n")
    (tmp_path / "no_scenario.py").write_text("x = 1\n")
    (tmp_path / "scen_dir").mkdir()
    (tmp_path / "twelve.csv").write_text("".join(f"{i % 2},0.{i % 9 + 1},0,0.2,0,{i % 2}\n" for i in range(12)))
    (tmp_path / "scenario.json").write_text("{}")
    (tmp_path / "summary.json.py").write_text(ODD_SCENARIO.format(name="summary.json", script="", args="",
                                                                  build="male_p50"))
    (tmp_path / "no_length.py").write_text(ODD_SCENARIO.format(name="no_length", script="", args="", build="male_p50")
                                           .replace(".end_at(3.0)", ""))
    (tmp_path / "data_dir").mkdir()
    (tmp_path / "kept.csv").write_text((tmp_path / "good.csv").read_text())
    (tmp_path / "kept.scaling.json").write_text("{}")  # a dataset's companions are read with it
    (tmp_path / "kept.sidecar.csv").write_text("episode,t,ground_truth\n")
    for name, script in ODD_SCRIPTS.items():  # each a scenario whose script is wrong in one name or number
        (tmp_path / f"{name}.py").write_text(ODD_SCENARIO.format(name=name, script=script, args=ODD_ARGS.get(name, ""),
                                                                 build=ODD_BUILDS.get(name, "male_p50")))
    other = tmp_path / "other"
    other.mkdir()
    for folder in (tmp_path, other):  # two good scenarios of one name
        (folder / "twin.py").write_text(ODD_SCENARIO.format(name="twin", script="", args="", build="male_p50"))
    return f


ODD_SCENARIO = """import math
from demo.scenarios import Scenario
from demo.script import Script


def script(seed):
    return (Script(seed{args}).at(0.0).stand_at((1.2, -0.3), yaw=math.radians(-171)).look_at("workpiece")
            .at(0.3){script}.end_at(3.0))


SCENARIO = Scenario("{name}", "odd", script, build="{build}")
"""
# each a scenario wrong in one name or number: its script's actions, and what the one line says
ODD = {
    "odd_link": ('.reach("right", "right_wristt")', "'right_wristt' is neither a point of interest"),
    "odd_poi": ('.look_at("no_such_poi")', "'no_such_poi' is neither a point of interest"),
    "odd_toward": ('.reach("right", "right_wrist").at(1.4).grasp("right").guide("right", toward="nowhere")',
                   "'nowhere' is neither a point of interest"),
    "odd_part": ('.bump("nose_tip", "right_wrist")', "no body part 'nose_tip'"),
    "odd_build": ("", "unknown body build 'giant'"),
    "odd_nan_stand": ('.stand_at((float("nan"), 0.0))', "stand_at x must be a finite number"),
    "odd_inf_end": ('.end_at(float("inf"))', "Script.end_at: time (s) must be a finite"),
    "odd_speed": ('.reach("right", "right_wrist").at(1.4).grasp("right").guide("right", toward="workpiece", '
                  'speed=float("nan"))', "guide speed must be a finite number"),
    "odd_push": ('.bump("torso", "right_wrist", push_m=-1)', "bump push_m must be > 0, got -1.0"),
    "odd_task_pois": ("", "task_pois ['nothing'] are not points"),
    "odd_variability": ("", "variability must be a finite number"),
    # a value of the wrong kind or in the wrong unit: caught as the script is built, naming the action
    "odd_velocity_name": ('.reach("right", "right_wrist").at(1.4).grasp("right").guide("right", velocity="workpiece")',
                          "guide velocity (m/s) must be 3 finite numbers, got 'workpiece'"),
    "odd_toward_list": ('.reach("right", "right_wrist").at(1.4).grasp("right").guide("right", toward=["workpiece"])',
                        "guide toward must be a name or a 3D point"),
    "odd_toward_number": ('.reach("right", "right_wrist").at(1.4).grasp("right").guide("right", toward=123)',
                          "guide toward must be a name or a 3D point"),
    "odd_grasp_link": ('.reach("right", "right_wrist").at(1.4).grasp("right", 5)', "grasp link must be a name"),
    "odd_flat_path": ('.reach("right", "right_wrist").at(1.4).grasp("right").guide("right", path=(0.6, -0.4, 1.0))',
                      "guide path must be a non-empty list of 3D points"),
    "odd_ragged_path": ('.reach("right", "right_wrist").at(1.4).grasp("right")'
                        '.guide("right", path=[(0.6, -0.4, 1.0), (0.6, -0.4)])', "guide path point must be 3 finite"),
    "odd_degrees": ('.look_away(60)', "look_away angle is 60: angles are radians"),
    "odd_centimetres": ('.walk_to((120, -30))', "walk_to x is 120, beyond 10: metres"),
    "odd_milliseconds": ('.reach("right", "right_wrist", duration=1200)', "reach duration is 1200, beyond 30: seconds"),
    "odd_mark_twice": ('.mark("C").at(1.0).mark("C")', "mark 'C' is already at t=0.3 s"),
    "odd_after_end": ('.at(3.5).look_at("screen")', "look_at at t=3.5 s starts at or after end_at(3)"),
    "odd_mark_after_end": ('.at(3.0).mark("E")', "mark 'E' at t=3 s starts at or after end_at(3)"),
}
ODD_SCRIPTS = {name: script for name, (script, _) in ODD.items()}
ODD_BUILDS = {"odd_build": "giant"}
ODD_ARGS = {"odd_task_pois": ', task_pois=("nothing",)', "odd_variability": ', variability=float("nan")'}


CASES = [
    # (argv with {dir} placeholders, text the one-line error must contain)
    (["run", "nope", "--safety", "on", "--out", "{dir}/o"], "unknown scenario 'nope'"),
    (["run", "{dir}/missing.py", "--safety", "on", "--out", "{dir}/o"], "scenario file not found"),
    (["run", "{dir}/broken_scenario.py", "--safety", "on", "--out", "{dir}/o"], "broken_scenario.py: cannot load"),
    (["run", "{dir}/no_scenario.py", "--safety", "on", "--out", "{dir}/o"], "defines no SCENARIO"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/afile.txt"], "--out {dir}/afile.txt: is a file"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/afile.txt/sub"], "--out {dir}/afile.txt/sub"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--seed", "-1"], "--seed must be >= 0"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--train-data", "{dir}/bad_label.csv"],
     "bad_label.csv, line 2, column 6 (label)"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--train-data", "{dir}/missing.csv"],
     "--train-data {dir}/missing.csv: file not found"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--model", "{dir}/model.json"], "model.json"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--model", "{dir}/scen_dir"], "is a folder"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--fault", "camera_melt"], "unknown fault 'camera_melt'"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--fault", "camera_drop@9-3"], "0 <= T0 < T1"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--fault", "keypoint_jitter:x"], "'x' is not a number"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--fault", "pad_stuck_on:nose_3_sensor"],
     "no pad named 'nose_3_sensor'"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--fault", "arm_bus_dead:up"], "left or right"),
    (["compare", "--scenarios", ",", "--out", "{dir}/o"], "--scenarios: no scenario given"),
    (["compare", "--scenarios", "body_collision,nope", "--out", "{dir}/o"], "unknown scenario 'nope'"),
    (["compare", "--jobs", "0", "--out", "{dir}/o"], "--jobs must be > 0"),
    (["compare", "--out", "{dir}/o", "--train-data", "{dir}/short_row.csv"], "short_row.csv, line 2"),
    (["compare", "--out", "{dir}/o", "--train-data", "{dir}/model.json"], "is a model file"),
    (["train", "--data", "{dir}/nan.csv", "--out", "{dir}/m.json"], "nan.csv, line 2"),
    (["train", "--data", "{dir}/binary.csv", "--out", "{dir}/m.json"], "binary.csv, line 1: not a text CSV"),
    (["train", "--data", "{dir}/empty.csv", "--out", "{dir}/m.json"], "empty.csv: empty file"),
    (["train", "--data", "{dir}/scen_dir", "--out", "{dir}/m.json"], "--data {dir}/scen_dir: is a folder"),
    (["train", "--data", "{dir}/one_class.csv", "--out", "{dir}/m.json"], "needs both labels"),
    (["train", "--data", "{dir}/few.csv", "--out", "{dir}/m.json"], "needs at least 11 rows, has 3"),
    (["train", "--data", "{dir}/good.csv", "--out", "{dir}/scen_dir"], "--out {dir}/scen_dir: is a folder"),
    (["train", "--data", "{dir}/good.csv", "--out", "{dir}/nowhere/m.json"], "the folder {dir}/nowhere does not exist"),
    (["train", "--data", "{dir}/good.csv", "--scaling", "{dir}/nonexistent.json", "--out", "{dir}/m.json"],
     "--scaling {dir}/nonexistent.json: file not found"),
    (["train", "--data", "{dir}/good.csv", "--features", "TS+XX", "--out", "{dir}/m.json"], "XX"),
    (["eval", "--train", "{dir}/one_class.csv"], "one_class.csv: needs both labels"),
    (["eval", "--train", "{dir}/good.csv", "--test", "{dir}/bad_label.csv"], "bad_label.csv, line 2"),
    (["eval", "--train", "{dir}/good.csv", "--json", "{dir}/afile.txt/x.json"], "--json {dir}/afile.txt/x.json"),
    (["eval", "--train", "{dir}/good.csv", "--grouped"], "--grouped needs episode ids"),
    (["eval", "--model", "{dir}/model.json"], "a model file is already trained"),
    (["eval", "--model", "{dir}/missing.json", "--test", "{dir}/good.csv"], "--model {dir}/missing.json: file not found"),
    (["table", "--data", "{dir}/good.csv"], "--data {dir}/good.csv: is a file"),
    (["table", "--data", "{dir}/scen_dir"], "expected the paper's file"),
    (["dataset", "--episodes", "0", "--out", "{dir}/d.csv"], "--episodes must be > 0"),
    (["dataset", "--episodes", "2", "--seconds", "-1", "--out", "{dir}/d.csv"], "--seconds must be a number >= 1 (s), got -1"),
    (["dataset", "--episodes", "2", "--seconds", "0.5", "--out", "{dir}/d.csv"], "--seconds must be a number >= 1"),
    # the pipeline runs on the physics' steps: faster was the physics' rate, silently
    (["dataset", "--episodes", "2", "--pipeline-hz", "300", "--out", "{dir}/d.csv"],
     "--pipeline-hz (300 Hz) cannot exceed --physics-hz (250 Hz)"),
    (["dataset", "--episodes", "2", "--pipeline-hz", "1", "--out", "{dir}/d.csv"],
     "--pipeline-hz (1 Hz) is too slow for the 1 s smoothing window, which needs 3 frames: at least 3 Hz"),
    (["dataset", "--episodes", "2", "--physics-hz", "inf", "--out", "{dir}/d.csv"], "--physics-hz must be a finite number"),
    # run's --fault is no abbreviation of sweep's --faults (other semantics: one sweep per fault)
    (["sweep", "--episodes", "1", "--fault", "camera_freeze", "--out", "{dir}/sw"], "a sweep takes --faults LIST"),
    (["gui", "--pipeline-hz", "5000"], "--pipeline-hz (5000 Hz) cannot exceed the physics' rate (1000 Hz)"),
    (["dataset", "--episodes", "2", "--seed", "-4", "--out", "{dir}/d.csv"], "--seed must be >= 0"),
    (["dataset", "--episodes", "2", "--out", "{dir}/nowhere/d.csv"], "the folder {dir}/nowhere does not exist"),
    (["dataset", "--episodes", "2", "--out", "{dir}/scen_dir"], "--out {dir}/scen_dir: is a folder"),
    (["eval", "--train", "{dir}/twelve.csv"], "5-fold cross-validation of a 11-neighbour kNN needs 11 rows"),
    (["eval", "--train", "{dir}/good.csv", "--model", "knn51"], "needs at least 51 rows"),
    (["run", "{dir}/scenario.json", "--safety", "on", "--out", "{dir}/o"], "a scenario file is Python"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--train-data", "{dir}/few.csv"],
     "few.csv: knn11 needs at least 11 rows, has 3"),
    (["compare", "--scenarios", "{dir}/twin.py,{dir}/other/twin.py", "--out", "{dir}/o"],
     "more than one scenario named 'twin'"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--fault", "pad_delay:0.5@20-30"],
     "the window starts at or after the end of the scenario (10 s)"),
    (["compare", "--out", "{dir}/o", "--fault", "camera_drop@25-30"], "the end of the scenario (20 s)"),
    # a delay as long as the shorter scenario: nothing arrives there, and it was listed as not acting
    (["compare", "--out", "{dir}/o", "--fault", "camera_delay:15"],
     "a delay of 15 s is as long as body_collision (10 s) or longer"),
    # a fault's value in the wrong unit
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--fault", "gaze_bias:30"],
     "30 is beyond pi: radians"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--fault", "camera_delay:500"],
     "500 is beyond 60 (seconds)"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--fault", "pad_delay:12"],
     "a delay of 12 s is as long as the scenario (10 s) or longer"),
    (["run", "body_collision", "--safety", "on", "--out", "{dir}/o", "--fault", "keypoint_jitter:5"],
     "5 is beyond 1 (metres)"),
    (["gui", "--train-data", "{dir}/missing.csv"], "--train-data {dir}/missing.csv: file not found"),  # not "no display"
    (["gui", "--train-data", "{dir}/one_class.csv"], "needs both labels"),
    # an output that would lose a file: the command's own input, or a dataset (the paper's are not shipped)
    (["train", "--data", "{dir}/good.csv", "--out", "{dir}/good.csv"], "is also the command's input (--data)"),
    (["eval", "--train", "{dir}/good.csv", "--json", "{dir}/good.csv"], "is also the command's input (--train)"),
    (["eval", "--train", "{dir}/good.csv", "--json", "{dir}/twelve.csv"], "is a dataset CSV (rows of six numbers)"),
    (["table", "--data", "{dir}/data_dir", "--markdown", "{dir}/good.csv"], "this command does not write over one"),
    (["dataset", "--episodes", "1", "--out", "{dir}/good.csv"],
     "exists and was not written by phri-demo dataset (no good.recipe.json beside it)"),
    (["table", "--data", "{dir}/nothere"], "--data: not a directory"),
    (["train", "--data", "{dir}/kept.csv", "--out", "{dir}/kept.scaling.json"],
     "is also the command's input (--data's kept.scaling.json)"),
    (["eval", "--train", "{dir}/kept.csv", "--grouped", "--json", "{dir}/kept.sidecar.csv"],
     "is also the command's input (--train's kept.sidecar.csv)"),
    # a scenario that could not run or would collide with the run's own files
    (["run", "{dir}/summary.json.py", "--safety", "on", "--out", "{dir}/o"],
     "'summary.json' is the name of a file every run writes"),
    (["run", "{dir}/no_length.py", "--safety", "on", "--out", "{dir}/o"], "the scenario lasts 0 s"),
]
CASES += [(["run", f"{{dir}}/{name}.py", "--safety", "on", "--out", "{dir}/o"], message)
          for name, (_, message) in ODD.items()]


@pytest.mark.parametrize("argv, message", CASES, ids=[" ".join(a[:2]) + f" #{i}" for i, (a, _) in enumerate(CASES)])
def test_bad_input_is_one_line_and_exit_code_2(files, capsys, argv, message):
    d = str(files["dir"])
    assert cli.main([a.replace("{dir}", d) for a in argv]) == 2
    err = capsys.readouterr().err.strip()
    errors = [line for line in err.splitlines() if line.startswith("phri-demo")]
    assert len(errors) == 1 and message.replace("{dir}", d) in errors[0]
    assert "Traceback" not in err and errors[0] == err.splitlines()[-1]
    assert not (files["dir"] / "o").exists()  # nothing was run or written


def test_the_matrix_is_large():
    assert len(CASES) >= 30


@pytest.mark.parametrize("argv", [["run", "nope", "--safety", "on", "--out", "x"],
                                  ["sweep", "--episodes", "0", "--out", "x"]])
def test_a_fresh_process_says_one_line_and_nothing_else(tmp_path, argv):
    """In a new process PyBullet's import banner would come first; it is silenced."""
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "demo.cli", *argv], cwd=tmp_path, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2 and done.stdout == ""
    assert len(done.stderr.strip().splitlines()) == 1 and done.stderr.startswith("phri-demo ")


def test_options_are_never_abbreviated(capsys, tmp_path):
    # argparse took sweep's --fault for --faults (and a second --fault replaced the first)
    with pytest.raises(SystemExit) as stop:
        cli.main(["run", "body_collision", "--safety", "on", "--out", str(tmp_path / "x"), "--no-vid"])
    assert stop.value.code == 2 and "unrecognized arguments: --no-vid" in capsys.readouterr().err


def test_files_of_ones_own_in_a_scenarios_folder_are_not_replaced(tmp_path, capsys):
    # the check looked at the top of --out only: OUT/body_collision/frames.csv was overwritten
    own = tmp_path / "out" / "body_collision"
    own.mkdir(parents=True)
    (own / "frames.csv").write_text("important\n")
    assert cli.main(["run", "body_collision", "--safety", "on", "--no-video", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "frames.csv there were not written by a `phri-demo run`" in err and "Traceback" not in err
    assert (own / "frames.csv").read_text() == "important\n"
    assert not (tmp_path / "out" / "run.json").exists()


@pytest.mark.parametrize("folder", ["nothere", "empty"])
def test_the_table_checks_its_folder_before_it_announces_any_work(tmp_path, capsys, folder):
    (tmp_path / "empty").mkdir()
    assert cli.main(["table", "--data", str(tmp_path / folder), "--json", str(tmp_path / "t.json")]) == 2
    assert "Running" not in capsys.readouterr().err


def test_a_dataset_stopped_while_writing_its_files_may_be_resumed(tmp_path):
    # the CSV is written before its recipe: a stop between them leaves the episodes folder
    from demo.commands._checks import output_file
    from pipeline.errors import InputError

    (tmp_path / "d.csv").write_text("0,1,1,1,0,0\n")
    with pytest.raises(InputError, match="was not written by phri-demo dataset"):
        output_file(tmp_path / "d.csv", "--out", dataset_output=True)
    (tmp_path / "d.episodes").mkdir()
    assert output_file(tmp_path / "d.csv", "--out", dataset_output=True) == tmp_path / "d.csv"


def test_eval_tests_a_model_on_the_default_data_by_name(tmp_path, capsys):
    model = tmp_path / "m.json"
    assert cli.main(["train", "--data", "default", "--out", str(model)]) == 0
    assert cli.main(["eval", "--model", str(model), "--test", "default"]) == 0
    assert "tested on default_train.csv" in capsys.readouterr().out


def test_eval_says_when_train_and_test_were_scaled_differently(tmp_path, capsys):
    import shutil

    from demo.classifier import DEFAULT_TRAIN_CSV
    from pipeline.datasets import scaling_path

    shutil.copy(DEFAULT_TRAIN_CSV, tmp_path / "a.csv")
    shutil.copy(DEFAULT_TRAIN_CSV, tmp_path / "b.csv")
    scaling = json.loads(scaling_path(DEFAULT_TRAIN_CSV).read_text())
    (tmp_path / "a.scaling.json").write_text(json.dumps(scaling))
    scaling["d_max_m"] = 0.29
    (tmp_path / "b.scaling.json").write_text(json.dumps(scaling))
    assert cli.main(["eval", "--train", str(tmp_path / "a.csv"), "--test", str(tmp_path / "b.csv")]) == 0
    err = capsys.readouterr().err
    assert "were scaled with different constants (d_max_m" in err
    assert cli.main(["eval", "--train", str(tmp_path / "a.csv"), "--test", str(tmp_path / "a.csv")]) == 0
    assert "different constants" not in capsys.readouterr().err


def test_a_recipe_writes_its_numbers_in_full_and_kept_episodes_know_their_code(tmp_path, monkeypatch):
    from demo.dataset import generation

    assert generation.exact(20.0) == "20" and generation.exact(7.123456789) == "7.123456789"

    def stop(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(generation, "record_all", stop)
    with pytest.raises(KeyboardInterrupt):
        generation.generate_dataset(generation.GenerationConfig(episodes=1, seconds=1.0), tmp_path / "d.csv",
                                    jobs=1, progress=False)
    kept = json.loads((tmp_path / "d.episodes" / "recipe.json").read_text())
    assert kept["code"] == generation.code_fingerprint() and "EpisodeConfig(" in kept["episode_config"]
