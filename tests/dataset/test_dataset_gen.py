"""Synthetic training data (issue 5): the committed default regenerates byte for byte from its
recipe, the bytes do not depend on the number of jobs, the files keep their contract, and bad
arguments are named. Real PyBullet, rendering and perception throughout."""
from __future__ import annotations

import json
from importlib.metadata import version
from pathlib import Path

import numpy as np
import pytest

from demo.cli import main as cli_main
from demo.dataset.generation import (GenerationConfig, csv_lines, episode_rows, episode_specs, full_npz_path,
                              generate_dataset, recipe_path, record_episode)
from pipeline.datasets import read_dataset, read_sidecar, scaling_path, sidecar_path
from pipeline.scaling import FeatureScaling
from pipeline.errors import InputError

DEFAULT = Path(__file__).resolve().parents[2] / "demo" / "data" / "default_train.csv"
REGENERATED_EPISODES = 2


@pytest.fixture(scope="module")
def small_dataset(tmp_path_factory):
    """Two short episodes, generated twice: in this process and with two worker processes."""
    folder = tmp_path_factory.mktemp("dataset")
    config = GenerationConfig(episodes=2, seconds=8.0, seed=3)
    one = generate_dataset(config, folder / "one.csv", jobs=1, progress=False)
    two = generate_dataset(config, folder / "two.csv", jobs=2, progress=False)
    return folder, one, two


def test_committed_default_regenerates_byte_for_byte():
    recipe = json.loads(recipe_path(DEFAULT).read_text())
    if recipe["versions"]["pybullet"] != version("pybullet"):
        pytest.skip(f"the default data was made with pybullet {recipe['versions']['pybullet']}, "
                    f"this is {version('pybullet')}: regenerate it with the recipe in demo/data/README.md")
    config = GenerationConfig.from_recipe(recipe)
    scaling = FeatureScaling.load(scaling_path(DEFAULT))
    lines = DEFAULT.read_text().splitlines()
    sidecar = read_sidecar(sidecar_path(DEFAULT), n_rows=len(lines))
    for spec in episode_specs(config)[:REGENERATED_EPISODES]:
        rows = episode_rows(record_episode(spec, config.physics_hz, config.pipeline_hz), scaling)
        mine = sidecar.episode == spec.name
        assert mine.any(), f"{spec.name} is not in the committed sidecar"
        assert csv_lines(rows) == [line for line, keep in zip(lines, mine) if keep], spec.name
        assert np.array_equal(rows.t, sidecar.t[mine]) and np.array_equal(rows.ground_truth, sidecar.ground_truth[mine])


def test_committed_files_agree_with_each_other():
    data = read_dataset(DEFAULT, sidecar=True)
    with np.load(full_npz_path(DEFAULT)) as full:
        X_full, y_full = full["X"], full["y"]
    assert X_full.shape[0] == len(data) and X_full.dtype == np.float32 and np.isfinite(X_full).all()
    assert np.array_equal(y_full, data.y)
    assert np.all(data.X[data.y == 1, 0] == 1)            # only touches are intentional
    assert np.all(data.sidecar.ground_truth[data.y == 1] == 1)
    scaling = FeatureScaling.load(scaling_path(DEFAULT))
    assert np.all((data.X >= 0) & (data.X <= 1)) and scaling.d_max_m > 0


def test_same_config_same_bytes_whatever_the_number_of_jobs(small_dataset):
    folder, one, two = small_dataset
    for suffix in (".csv", ".sidecar.csv", ".scaling.json", ".full.npz"):
        assert (folder / f"one{suffix}").read_bytes() == (folder / f"two{suffix}").read_bytes(), suffix
    assert one.frames == two.frames > 0


def test_generated_files_keep_the_dataset_contract(small_dataset):
    folder, summary, _ = small_dataset
    data = read_dataset(folder / "one.csv", sidecar=True)
    assert len(data) == summary.frames == summary.simulated_frames - summary.dropped_touch - summary.dropped_free
    assert set(data.episodes) == {"s3-e000", "s3-e001"}
    assert np.all(np.diff(data.sidecar.t[data.episodes == "s3-e000"]) > 0)
    assert np.all(data.X[data.y == 1, 0] == 1) and np.all(data.sidecar.ground_truth[data.y == 1] == 1)
    assert set(data.sidecar.extra) == {"build", "activity"}
    recipe = json.loads((folder / "one.recipe.json").read_text())
    assert GenerationConfig.from_recipe(recipe) == GenerationConfig(episodes=2, seconds=8.0, seed=3)
    assert FeatureScaling.load(folder / "one.scaling.json") == summary.scaling


@pytest.mark.parametrize("kwargs, message", [
    ({"episodes": 0}, "episodes"), ({"episodes": 2.5}, "episodes"), ({"seconds": 0.5}, "seconds"),
    ({"seed": -1}, "seed"), ({"physics_hz": 0.0}, "physics_hz"),
    ({"physics_hz": 300.0, "pipeline_hz": 400.0}, "cannot exceed"),
])
def test_bad_generation_settings_are_named(kwargs, message):
    with pytest.raises(ValueError, match=message):
        GenerationConfig(**kwargs)


def test_bad_outputs_and_jobs_are_named_before_any_simulation(tmp_path):
    config = GenerationConfig(episodes=1, seconds=2.0)
    with pytest.raises(ValueError, match=r"\.csv"):
        generate_dataset(config, tmp_path / "data.txt", progress=False)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        generate_dataset(config, tmp_path / "missing" / "data.csv", progress=False)
    with pytest.raises(ValueError, match="jobs"):
        generate_dataset(config, tmp_path / "data.csv", jobs=0, progress=False)
    assert not any(tmp_path.iterdir())


def test_the_command_reports_bad_arguments_in_one_line(tmp_path, capsys):
    assert cli_main(["dataset", "--episodes", "0", "--out", str(tmp_path / "d.csv")]) == 2
    assert "--episodes must be > 0" in capsys.readouterr().err
    assert cli_main(["dataset", "--episodes", "1", "--jobs", "0", "--out", str(tmp_path / "d.csv")]) == 2
    assert "jobs" in capsys.readouterr().err


def test_a_stopped_generation_resumes_and_gives_the_same_bytes(tmp_path, monkeypatch):
    from demo.dataset import generation

    config = GenerationConfig(episodes=2, seconds=8.0, seed=0, physics_hz=250.0, pipeline_hz=4.0)
    generate_dataset(config, tmp_path / "whole.csv", jobs=1, progress=False)
    real = generation.record_episode
    calls = []

    def stop_at_second(spec, *args):
        calls.append(spec.index)
        if spec.index == 1:
            raise KeyboardInterrupt  # Ctrl-C in the middle of the second episode
        return real(spec, *args)

    monkeypatch.setattr(generation, "record_episode", stop_at_second)
    with pytest.raises(KeyboardInterrupt):
        generate_dataset(config, tmp_path / "part.csv", jobs=1, progress=False)
    assert (tmp_path / "part.episodes" / "episode_00000.pkl").is_file() and not (tmp_path / "part.csv").exists()
    monkeypatch.setattr(generation, "record_episode", lambda spec, *a: calls.append(spec.index) or real(spec, *a))
    calls.clear()
    generate_dataset(config, tmp_path / "part.csv", jobs=1, progress=False)
    assert calls == [1]  # the finished episode was not run again
    assert (tmp_path / "part.csv").read_bytes() == (tmp_path / "whole.csv").read_bytes()
    assert not (tmp_path / "part.episodes").exists()


def test_damaged_checkpoints_are_one_line_or_run_again(tmp_path):
    from demo.dataset.checkpoints import EpisodeCheckpoints

    recipe = {"seconds": 8.0, "seed": 0}
    kept = EpisodeCheckpoints(tmp_path / "d.csv", recipe)
    kept.save(0, {"episode": 0})
    kept._path(1).write_bytes(b"\x80\x04not a whole pickle")  # damaged from outside
    assert kept.load(0) == {"episode": 0} and kept.load(1) is None and not kept._path(1).exists()
    (tmp_path / "d.episodes" / "recipe.json").write_text("{cut")
    with pytest.raises(InputError, match=r"recipe.json: cannot read it .* delete .*d.episodes"):
        EpisodeCheckpoints(tmp_path / "d.csv", recipe)
    (tmp_path / "e.episodes").write_text("a file")
    with pytest.raises(InputError, match="e.episodes: exists and is not a folder"):
        EpisodeCheckpoints(tmp_path / "e.csv", recipe)
