"""Synthetic training data: random episodes through the robot's full simulated perception path.

    config = GenerationConfig(episodes=60, seconds=20.0, seed=0)
    summary = generate_dataset(config, "data.csv", jobs=2)

Each episode (:mod:`demo.dataset.planner`) runs in its own world through
:class:`demo.env.CellEnv` with the safety stop off (the arm is compliant whenever a pad
reads a touch, like the paper's users guiding Baxter freely): rendered camera, keypoints read
from the depth image, simulated gaze, touch pads with their 0.4 s refresh. Every pipeline
frame's :class:`~pipeline.observation.Observation` is kept. Then, once all episodes are in:

1. the scaling constants are fitted on the raw values of all episodes
   (:meth:`FeatureScaling.fit_episodes`), as the paper fitted its maxima on its training data;
2. every episode's observations are replayed through a fresh
   :class:`~pipeline.features.FeatureExtractor` with those constants, so the file holds exactly
   what the robot's runtime extractor computes from the same senses.

A frame whose reduced vector is not finite (a perception failure: a hand or the gaze not
detected during a touch) is left out: the robot never classifies such a frame (it counts as
unintentional), so it is no training example. The summary counts them.

Label: 1 iff the script's intent is intentional *and* a pad reads a touch. The paper labelled
touches (all its no-touch frames are 0); a grasp that the pads have not reported yet (their
0.4 s refresh) is no touch to the robot. The script's intent itself is the sidecar's
``ground_truth``.

Files: ``NAME.csv`` (the paper's layout, values rounded to 9 decimals like its files),
``NAME.sidecar.csv`` (episode, t, ground_truth, build, activity), ``NAME.scaling.json``,
``NAME.full.npz`` (X: the full per-sensor vectors of the same frames, float32; y: labels) and
``NAME.recipe.json`` (how to make the same bytes again). Same config, same bytes, whatever the
number of parallel jobs: each episode's randomness comes from its own seed.
"""
from __future__ import annotations

import io
import json
import math
import os
import shlex
import sys
import time
import warnings
import zipfile
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from demo.case import check_rates
from demo.dataset.planner import EpisodeConfig, EpisodePlan, plan_episode
from demo.dataset.provenance import code_fingerprint, software_versions  # noqa: F401 -- also read from here
from demo.dataset.scaling_check import lone_distance_maximum
from pipeline.datasets import (CSV_COLUMNS, Dataset, Sidecar, companion_path, format_number, scaling_path,
                               write_dataset)
from pipeline.features import FeatureConfig, FeatureExtractor
from pipeline.observation import Observation
from pipeline.scaling import FeatureScaling
from pipeline.errors import InputError, MissingInputError

DECIMALS = 9  # as the paper's released files


@dataclass(frozen=True)
class GenerationConfig:
    """What to generate. ``physics_hz`` below the world's 1 kHz default makes generation
    faster; 250 Hz is the lowest rate at which the stiff arm stays stable (its lightest joint,
    w2, has its stiffness capped for that: demo/cell/controller.py), and the touch statistics stay
    those of 1 kHz (benchmarks/dataset_speed.py). The defaults are the committed default data's
    recipe: 60 episodes give about the paper's 3000 frames once the frames perception fails on
    are left out."""

    episodes: int = 60
    seconds: float = 20.0
    seed: int = 0
    physics_hz: float = 250.0
    pipeline_hz: float = 4.0
    episode: EpisodeConfig = field(default_factory=EpisodeConfig)

    def __post_init__(self) -> None:
        if isinstance(self.episodes, bool) or not isinstance(self.episodes, (int, np.integer)) or self.episodes < 1:
            raise InputError(f"episodes must be a whole number >= 1, got {self.episodes!r}")
        if not (isinstance(self.seconds, (int, float)) and math.isfinite(self.seconds) and self.seconds >= 1.0):
            raise InputError(f"seconds must be a number >= 1 (s), got {self.seconds!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) or self.seed < 0:
            raise InputError(f"seed must be a whole number >= 0, got {self.seed!r}")
        check_rates(self.physics_hz, self.pipeline_hz)
        object.__setattr__(self, "episode", replace(self.episode, duration_s=float(self.seconds)))

    def recipe(self) -> dict:
        """The generation's parameters, as the command line takes them."""
        return {"episodes": int(self.episodes), "seconds": float(self.seconds), "seed": int(self.seed),
                "physics_hz": float(self.physics_hz), "pipeline_hz": float(self.pipeline_hz)}

    @classmethod
    def from_recipe(cls, recipe: dict) -> GenerationConfig:
        keys = ("episodes", "seconds", "seed", "physics_hz", "pipeline_hz")
        missing = [k for k in keys if k not in recipe]
        if missing:
            raise InputError(f"recipe lacks {missing}; expected keys {list(keys)}")
        return cls(**{k: recipe[k] for k in keys})


@dataclass(frozen=True)
class EpisodeSpec:
    """One episode to run: its name in the sidecar, its own seed and its drawn plan."""

    index: int
    name: str
    seed: int
    plan: EpisodePlan


def episode_specs(config: GenerationConfig) -> list[EpisodeSpec]:
    """The episodes of a dataset; episode i depends only on (seed, i), not on the count."""
    specs = []
    for i in range(config.episodes):
        # one child stream per episode, independent of how many episodes follow
        child = np.random.SeedSequence(entropy=config.seed, spawn_key=(i,))
        seed = int(child.generate_state(1)[0])
        plan = plan_episode(np.random.default_rng(child), config.episode)
        specs.append(EpisodeSpec(i, f"s{config.seed}-e{i:03d}", seed, plan))
    return specs


@dataclass
class EpisodeRecording:
    """What the robot sensed in one episode, frame by frame, and what the script meant."""

    name: str
    build: str
    observations: list[Observation]
    ground_truth: np.ndarray  # (n,) bool, the script's intent
    activity: list[str]
    wall_s: float = 0.0
    warnings: list[str] = field(default_factory=list)


def record_episode(spec: EpisodeSpec, physics_hz: float, pipeline_hz: float) -> EpisodeRecording:
    """Run one episode through the full perception path and keep its observations."""
    from demo.case import CaseConfig
    from demo.env import CellEnv
    from demo.safety import Case

    observations, truth, activity = [], [], []
    start = time.perf_counter()
    # the scripted person warns of reaches it cannot complete; count them rather than let
    # parallel workers print over the progress bar
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)
        from demo.sensors.faults import parse_fault

        config = CaseConfig(case=Case.SAFETY_OFF, seed=spec.seed, physics_hz=physics_hz, pipeline_hz=pipeline_hz,
                            video=None, progress=False, faults=tuple(parse_fault(f) for f in spec.plan.faults))
        with CellEnv(spec.plan.scenario(spec.name), config) as env:
            env.reset()
            terminated = False
            while not terminated:
                _, _, terminated, _, info = env.step()
                observation = info["observation"]  # the frame this step decided on
                observations.append(observation)
                truth.append(bool(info["record"].ground_truth))
                activity.append(spec.plan.activity(observation.t))
    return EpisodeRecording(spec.name, spec.plan.build, observations, np.array(truth, dtype=bool), activity,
                            time.perf_counter() - start, [str(w.message) for w in caught])


def raw_values(recording: EpisodeRecording) -> tuple[np.ndarray, ...]:
    """(t, d_m, alpha_rad, d_dot_mps) per frame: the unscaled d', alpha' and d_dot' the scaling
    is fitted on."""
    extractor = FeatureExtractor(FeatureScaling(), FeatureConfig(compute_full=False))
    rows = [extractor.update(obs) for obs in recording.observations]
    return tuple(np.array([getattr(f, name) for f in rows]) for name in ("t", "d_m", "alpha_rad", "d_dot_mps"))


def fit_scaling(recordings: list[EpisodeRecording]) -> FeatureScaling:
    try:
        return FeatureScaling.fit_episodes(raw_values(r) for r in recordings)
    except ValueError as exc:
        raise InputError(f"cannot fit the feature scaling on these episodes ({exc}): no touch with both hands "
                         "seen, or no gaze; generate more or longer episodes") from None


@dataclass
class EpisodeRows:
    """One episode's frames as the robot's extractor sees them with the fitted scaling."""

    X: np.ndarray        # (n, 5) dataset column order, rounded to DECIMALS
    y: np.ndarray        # (n,) labels
    full: np.ndarray     # (n, n_full) full per-sensor vectors
    t: np.ndarray        # (n,) s
    ground_truth: np.ndarray
    activity: list[str]
    dropped_touch: int   # invalid frames left out, with / without a touch
    dropped_free: int


def episode_rows(recording: EpisodeRecording, scaling: FeatureScaling) -> EpisodeRows:
    extractor = FeatureExtractor(scaling, FeatureConfig(compute_full=True))
    X, y, full, t, truth, activity = [], [], [], [], [], []
    dropped_touch = dropped_free = 0
    for obs, gt, act in zip(recording.observations, recording.ground_truth, recording.activity):
        features = extractor.update(obs)
        if not (features.valid and np.isfinite(features.full).all()):
            touched = bool(np.nanmax(obs.touch, initial=0.0) >= 0.5)
            dropped_touch += touched
            dropped_free += not touched
            continue
        X.append(np.round(features.dataset_row, DECIMALS))
        y.append(int(bool(gt) and features.gamma == 1.0))
        full.append(features.full)
        t.append(features.t)
        truth.append(int(gt))
        activity.append(act)
    n_full = 0 if not full else full[0].size
    return EpisodeRows(np.array(X).reshape(-1, len(CSV_COLUMNS) - 1), np.array(y, dtype=int),
                       np.array(full, dtype=np.float32).reshape(-1, n_full), np.array(t, dtype=float),
                       np.array(truth, dtype=int), activity, dropped_touch, dropped_free)


def csv_lines(rows: EpisodeRows) -> list[str]:
    """The episode's lines of the dataset CSV, exactly as :func:`write_dataset` writes them."""
    return [",".join([format_number(v) for v in x] + [str(int(label))]) for x, label in zip(rows.X, rows.y)]


def full_npz_path(csv_path: str | Path) -> Path:
    return companion_path(csv_path, ".full.npz")


def recipe_path(csv_path: str | Path) -> Path:
    return companion_path(csv_path, ".recipe.json")


def save_npz_reproducibly(path: str | Path, **arrays: np.ndarray) -> None:
    """Like ``np.savez_compressed`` but with fixed zip time stamps, so equal arrays give equal bytes."""
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for name, array in arrays.items():
            buffer = io.BytesIO()
            np.lib.format.write_array(buffer, np.ascontiguousarray(array), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            archive.writestr(info, buffer.getvalue())


@dataclass
class GenerationSummary:
    frames: int
    positives: int
    touch_frames: int
    episodes: int
    dropped_touch: int
    dropped_free: int
    scaling: FeatureScaling
    simulated_frames: int
    wall_s: float
    episode_cpu_s: float
    script_warnings: int
    scaling_note: str | None = None  # demo.dataset.scaling_check: one frame set d_max

    def to_dict(self) -> dict:
        out = asdict(self)
        out["scaling"] = self.scaling.to_dict()
        return out


def check_jobs(jobs) -> int:
    if isinstance(jobs, bool) or not isinstance(jobs, (int, np.integer)) or jobs < 1:
        raise InputError(f"jobs must be a whole number >= 1, got {jobs!r}")
    return int(jobs)


def record_all(specs: list[EpisodeSpec], config: GenerationConfig, jobs: int = 1,
               progress: bool = True, checkpoints=None) -> list[EpisodeRecording]:
    """Run the episodes, ``jobs`` at a time (joblib processes); returned in index order.
    With ``checkpoints`` (:class:`demo.dataset.checkpoints.EpisodeCheckpoints`) each episode is
    kept as it ends, and those a stopped run finished are not run again."""
    from joblib import Parallel, delayed
    from tqdm import tqdm

    check_jobs(jobs)
    done = {s.index: checkpoints.load(s.index) for s in specs} if checkpoints is not None else {}
    done = {i: r for i, r in done.items() if r is not None}
    todo = [s for s in specs if s.index not in done]
    if jobs == 1 or len(todo) <= 1:
        results = (_indexed(spec, config.physics_hz, config.pipeline_hz) for spec in todo)
    else:
        from demo.runs.pool import call_watched

        main = os.getpid()
        tasks = (delayed(call_watched)(main, _indexed, spec, config.physics_hz, config.pipeline_hz) for spec in todo)
        results = Parallel(n_jobs=min(jobs, len(todo)), return_as="generator_unordered")(tasks)
    with tqdm(total=len(specs), initial=len(done), unit="episode", desc="episodes", disable=not progress,
              file=sys.stderr) as bar:
        for index, recording in results:
            done[index] = recording
            if checkpoints is not None:
                checkpoints.save(index, recording)
            bar.update(1)
    return [done[s.index] for s in specs]


def _indexed(spec: EpisodeSpec, physics_hz: float, pipeline_hz: float) -> tuple[int, EpisodeRecording]:
    return spec.index, record_episode(spec, physics_hz, pipeline_hz)



def generate_dataset(config: GenerationConfig, out_csv: str | Path, jobs: int = 1,
                     progress: bool = True, command: str | None = None) -> GenerationSummary:
    """Generate the episodes and write the dataset files beside ``out_csv``."""
    out_csv = Path(out_csv)
    if out_csv.suffix != ".csv":
        raise InputError(f"the output must be a .csv file, got {out_csv}")
    if not out_csv.parent.is_dir():
        raise MissingInputError(f"the output folder {out_csv.parent} does not exist")
    check_jobs(jobs)
    from demo.dataset.checkpoints import EpisodeCheckpoints

    start = time.perf_counter()
    specs = episode_specs(config)
    # episode i depends on the seed and i only: a run with more episodes may take these up
    # the code and the episode ranges too: episodes of other code would be mixed in silently
    checkpoints = EpisodeCheckpoints(out_csv, {**{k: v for k, v in config.recipe().items() if k != "episodes"},
                                               "code": code_fingerprint(),
                                               "episode_config": repr(config.episode)})
    recordings = record_all(specs, config, jobs, progress, checkpoints)
    scaling = fit_scaling(recordings)
    per_episode = [episode_rows(r, scaling) for r in recordings]
    write_files(out_csv, config, recordings, per_episode, scaling, command)
    checkpoints.remove()
    y = np.concatenate([rows.y for rows in per_episode])
    X = np.vstack([rows.X for rows in per_episode])
    return GenerationSummary(
        frames=int(y.size), positives=int(y.sum()), touch_frames=int((X[:, 0] == 1).sum()), episodes=len(specs),
        dropped_touch=sum(r.dropped_touch for r in per_episode), dropped_free=sum(r.dropped_free for r in per_episode),
        scaling=scaling, simulated_frames=sum(len(r.observations) for r in recordings),
        wall_s=time.perf_counter() - start, episode_cpu_s=sum(r.wall_s for r in recordings),
        script_warnings=sum(len(r.warnings) for r in recordings),
        scaling_note=lone_distance_maximum(X, [r.name for r, rows in zip(recordings, per_episode) for _ in rows.y],
                                           np.concatenate([rows.t for rows in per_episode])))


def write_files(out_csv: Path, config: GenerationConfig, recordings: list[EpisodeRecording],
                per_episode: list[EpisodeRows], scaling: FeatureScaling, command: str | None) -> None:
    if not any(rows.y.size for rows in per_episode):
        raise InputError("no valid frame was generated; nothing to write")
    names = [np.full(rows.y.size, r.name) for r, rows in zip(recordings, per_episode)]
    builds = [np.full(rows.y.size, r.build) for r, rows in zip(recordings, per_episode)]
    sidecar = Sidecar(episode=np.concatenate(names), t=np.concatenate([r.t for r in per_episode]),
                      ground_truth=np.concatenate([r.ground_truth for r in per_episode]),
                      extra={"build": np.concatenate(builds),
                             "activity": np.concatenate([np.array(r.activity, dtype=str) for r in per_episode])})
    y = np.concatenate([r.y for r in per_episode])
    write_dataset(out_csv, Dataset(np.vstack([r.X for r in per_episode]), y, sidecar))
    scaling.save(scaling_path(out_csv))
    save_npz_reproducibly(full_npz_path(out_csv), X=np.vstack([r.full for r in per_episode]).astype(np.float32),
                          y=y.astype(np.int8))
    recipe = {
        "command": command or dataset_command(config, out_csv.name),
        **config.recipe(),
        "versions": software_versions(),
    }
    default_episode = replace(EpisodeConfig(), duration_s=float(config.seconds))
    if config.episode != default_episode:  # made from Python: the command alone would not make it again
        recipe["command"] = None
        recipe["episode_config"] = json.loads(json.dumps(asdict(config.episode), default=str))
        recipe["note"] = ("made with a non-default EpisodeConfig (episode_config): GenerationConfig(..., "
                          "episode=EpisodeConfig(...)) from Python makes it again, not the command line")
    recipe_path(out_csv).write_text(json.dumps(recipe, indent=2) + "\n")


def dataset_command(config: GenerationConfig, out_name: str) -> str:
    """The ``phri-demo dataset`` command line that makes this data again."""
    r = config.recipe()
    return (f"phri-demo dataset --episodes {r['episodes']} --seconds {exact(r['seconds'])} --seed {r['seed']} "
            f"--physics-hz {exact(r['physics_hz'])} --pipeline-hz {exact(r['pipeline_hz'])} "
            f"--out {shlex.quote(out_name)}")


def exact(value: float) -> str:
    """A number as short as ``:g`` writes it when that is exact, else in full (7.123456789, not 7.12346)."""
    short = f"{float(value):g}"
    return short if float(short) == float(value) else repr(float(value))
