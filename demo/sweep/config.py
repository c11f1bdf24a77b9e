"""What a sweep runs, checked before any work: every mistake is one :class:`InputError` naming
its option.

``--faults`` takes fault specs as ``phri-demo run --fault`` does (:mod:`demo.sensors.faults`),
comma-separated, plus ``none`` (no fault). A fault without a window gets a random one per
episode (:mod:`demo.sweep.episodes`); one with ``@T0-T1`` keeps that window in every episode.
A fault named without its parameters takes the sweep's defaults (:data:`DEFAULT_PARAMS`, the
faults' own defaults); the pad faults need the pad's name.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

from pipeline.errors import InputError

NO_FAULT = "none"
BACKENDS = ("loky", "ray")
PHYSICS_HZ = 250.0   # as the dataset generator: the lowest rate at which the stiff arm stays stable
PIPELINE_HZ = 4.0    # the rate the robot's training data is recorded at; 5 Hz measured in docs/safety_notes.md
PIPELINE_HZ_RANGE = (4.0, 10.0)  # the paper's pipeline rates (the features' speed baseline keeps them comparable)
# A fault named without parameters in --faults gets these (the fault classes' own defaults).
DEFAULT_PARAMS: dict[str, tuple[str, ...]] = {
    "camera_delay": ("0.5",), "gaze_bias": ("0.5",), "keypoint_jump": ("right_wrist", "0.64"),
    "keypoint_jitter": ("0.05",), "spurious_skeletons": ("3",), "arm_bus_dead": ("right",), "pad_delay": ("0.5",),
}


@dataclass(frozen=True)
class FaultChoice:
    """One entry of --faults: ``spec`` names it in the CSV (with its parameters), ``window``
    is the fixed (t0, t1) it was given, None to draw one per episode."""

    spec: str
    window: tuple[float, float] | None = None

    @property
    def is_none(self) -> bool:
        return self.spec == NO_FAULT

    def spec_with(self, window: tuple[float, float] | None) -> str | None:
        """The text :func:`demo.sensors.faults.parse_fault` reads (None: no fault)."""
        if self.is_none:
            return None
        body = self.spec.split("@")[0]
        return body if window is None else f"{body}@{window[0]!r}-{window[1]!r}"


def parse_fault_choice(text: str, seconds: float) -> FaultChoice:
    from demo.sensors.faults import FAULTS, parse_fault

    text = text.strip()
    if text == NO_FAULT:
        return FaultChoice(NO_FAULT)
    body, at, window_text = text.partition("@")
    name, *params = body.split(":")
    if name in FAULTS and not params and name in DEFAULT_PARAMS:
        body = ":".join((name, *DEFAULT_PARAMS[name]))
    spec = body + (at + window_text if at else "")
    try:
        fault = parse_fault(spec)
    except InputError as exc:
        raise InputError(f"--faults: {exc}") from None
    window = None
    if at:
        if fault.t0 >= seconds:
            raise InputError(f"--faults: {text!r}: the window starts at or after the episode's end ({seconds:g} s, "
                             "--seconds)")
        window = (float(fault.t0), float(fault.t1))
    if not fault.acts_within(seconds):  # the window is checked above: the delay outlasts an episode
        raise InputError(f"--faults: {text!r}: a delay of {fault.delay_s:g} s is as long as an episode "
                         f"({seconds:g} s, --seconds) or longer: nothing would arrive")
    _check_pad(fault, text)
    return FaultChoice(canonical_spec(name, params or DEFAULT_PARAMS.get(name, ()), window), window)


NUMBER_PARAMS = frozenset(("S", "RAD", "M", "N"))


def canonical_spec(name: str, params, window: tuple[float, float] | None) -> str:
    """One spelling per fault, the key of its rows and the seed of its random windows:
    ``pad_delay:0.50`` is ``pad_delay:0.5``, ``camera_drop@1.0-3.0`` is ``camera_drop@1-3``."""
    from demo.sensors.faults import FAULTS

    kinds = FAULTS[name].params
    texts = [number_text(float(p)) if kind in NUMBER_PARAMS else p.strip() for kind, p in zip(kinds, params)]
    body = ":".join((name, *texts))
    return body if window is None else f"{body}@{number_text(window[0])}-{number_text(window[1])}"


def number_text(value: float) -> str:
    """The shortest text that reads back as ``value``, without a trailing ``.0``."""
    text = repr(float(value) + 0.0)
    return text[:-2] if text.endswith(".0") else text


def _check_pad(fault, text: str) -> None:
    if getattr(fault, "pad", None) is None:
        return
    from demo.sensors.faults import check_targets

    try:
        check_targets([fault])
    except InputError as exc:
        raise InputError(f"--faults: {exc}") from None


def parse_fault_list(text: str, seconds: float) -> tuple[FaultChoice, ...]:
    items = [t.strip() for t in str(text).split(",")]
    if not any(items):
        raise InputError("--faults: give at least one fault name, e.g. none,camera_freeze")
    if "" in items:
        raise InputError(f"--faults: empty entry in {text!r}")
    choices = tuple(parse_fault_choice(t, seconds) for t in items)
    specs = [c.spec for c in choices]
    repeated = sorted({s for s in specs if specs.count(s) > 1})
    if repeated:
        raise InputError(f"--faults: {', '.join(repeated)} given more than once")
    return choices


def whole(option: str, value, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise InputError(f"{option} must be a whole number >= {minimum}, got {value!r}")
    return value


FINGERPRINT_EPISODES = 3  # plans drawn into sweep.json's episode_config fingerprint


@dataclass(frozen=True)
class SweepConfig:
    episodes: int
    faults: tuple[FaultChoice, ...]
    seed: int = 0
    seconds: float = 20.0
    jobs: int = 1
    backend: str = "loky"
    address: str | None = None
    physics_hz: float = PHYSICS_HZ
    pipeline_hz: float = PIPELINE_HZ

    @property
    def settings(self) -> dict:
        """What rows of one sweep folder must share (written to DIR/sweep.json). ``episode_config``
        fingerprints every number the episodes are drawn with and the first episodes' plans (so
        a change to the planner's code counts too); ``robot_model`` the training data the robot
        learns from; ``case2_camera`` that Case 2 runs on its pads alone (no invalid_fraction).
        A folder made before any changed is refused rather than resumed with other people, or
        another robot, in its rows."""
        import hashlib

        from demo.classifier import DEFAULT_TRAIN_CSV
        from demo.sweep.episodes import TOWARD_WORKPIECE_SHARE, draw_episode, episode_config
        from pipeline.datasets import scaling_path

        plans = [draw_episode(self.seed, i, self.seconds).plan for i in range(FINGERPRINT_EPISODES)]
        draws = hashlib.sha256(repr((episode_config(self.seconds), plans)).encode("utf-8")).hexdigest()[:16]
        robot = hashlib.sha256()
        for path in (DEFAULT_TRAIN_CSV, scaling_path(DEFAULT_TRAIN_CSV)):
            robot.update(path.read_bytes() if path.is_file() else b"missing")
        return {"seed": self.seed, "seconds": self.seconds, "physics_hz": self.physics_hz,
                "pipeline_hz": self.pipeline_hz, "video": False, "toward_workpiece_share": TOWARD_WORKPIECE_SHARE,
                "episode_config": draws, "robot_model": robot.hexdigest()[:16], "case2_camera": False,
                # Case 1 stiffens at once on a camera input that failed (was: only in the window);
                # rows made before differ under the camera faults, so such a folder is not resumed
                "failed_input_stiffens": True}


def min_seconds() -> float:
    """The shortest episode that always holds an interaction (the planner's lead-in + last start)."""
    from demo.dataset.episode_config import EpisodeConfig

    c = EpisodeConfig()
    return c.lead_in_s[1] + c.last_start_s + 0.5


def build_config(episodes, faults: str, seed, seconds, jobs, backend: str = "loky",
                 address: str | None = None, pipeline_hz=PIPELINE_HZ) -> SweepConfig:
    whole("--episodes", episodes, 1)
    whole("--seed", seed, 0)
    whole("--jobs", jobs, 1)
    if not isinstance(seconds, (int, float)) or not math.isfinite(seconds) or seconds < min_seconds():
        raise InputError(f"--seconds must be a number >= {min_seconds():g} (an episode long enough for one "
                         f"interaction), got {seconds!r}")
    low, high = PIPELINE_HZ_RANGE
    if (isinstance(pipeline_hz, bool) or not isinstance(pipeline_hz, (int, float)) or not math.isfinite(pipeline_hz)
            or not low <= pipeline_hz <= high):
        raise InputError(f"--pipeline-hz must be a number from {low:g} to {high:g} (the paper's pipeline rates), "
                         f"got {pipeline_hz!r}")
    if backend not in BACKENDS:
        raise InputError(f"--backend must be one of {', '.join(BACKENDS)}, got {backend!r}")
    if address is not None and backend != "ray":
        raise InputError("--address needs --backend ray")
    if backend == "ray":
        try:
            import ray  # noqa: F401
        except ImportError:
            raise InputError("--backend ray: ray is not installed; pip install -e '.[cluster]'") from None
        if address is not None:
            check_ray_address(address)
    return SweepConfig(int(episodes), parse_fault_list(faults, float(seconds)), int(seed), float(seconds),
                       int(jobs), backend, address, pipeline_hz=float(pipeline_hz))


def check_ray_address(address: str, timeout_s: float = 3.0) -> None:
    """A cluster answers at ``--address`` (before any file is written): ``auto`` needs a Ray
    started on this machine (``ray start --head``), ``HOST:PORT`` (or ``ray://HOST:PORT``) a port
    that takes connections. Without it ``ray.init`` raised a long ConnectionError, or retried
    for minutes, after the folder had been tied to the sweep's settings."""
    import socket

    text = str(address).strip()
    if text == "auto":  # as Ray finds it: RAY_ADDRESS, else the file `ray start` writes
        import tempfile

        current = Path(os.environ.get("RAY_TMPDIR", tempfile.gettempdir())) / "ray" / "ray_current_cluster"
        found = os.environ.get("RAY_ADDRESS", "").strip()
        if not found or found == "auto":
            try:
                found = current.read_text().strip().splitlines()[0] if current.is_file() else ""
            except (OSError, IndexError):
                found = ""
        if not found:
            raise InputError("--address auto: no Ray cluster is running on this machine (start one with "
                             "`ray start --head`, or leave out --address for a local Ray started for the sweep)")
        text = found
    hostport = text.split("://", 1)[-1]
    host, _, port = hostport.rpartition(":")
    if not host or not port.isdigit():
        raise InputError(f"--address {address!r}: expected auto or HOST:PORT (e.g. 10.0.0.5:6379)")
    try:
        with socket.create_connection((host.strip("[]"), int(port)), timeout=timeout_s):
            pass
    except OSError as exc:
        raise InputError(f"--address {address}: no Ray cluster answers there ({exc.strerror or exc})") from None


def check_out_dir(out: Path) -> Path:
    """The output folder exists (made if need be) and takes files; else one clear error."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {out}: exists and is not a folder")
    if out.is_dir():
        from demo.runs.outputs import previous_outputs
        from demo.sweep.files import CSV_NAME, DETAILS_NAME, REPORT_NAME, SETTINGS_NAME, SUMMARY_NAME

        # a run's or compare's folder: its summary.json would be overwritten by the sweep's
        theirs = [p.name for p in previous_outputs(out) if p.name != SUMMARY_NAME]
        if theirs:
            raise InputError(f"--out {out}: holds a run's outputs ({', '.join(theirs[:4])}); "
                             "choose another folder for the sweep")
        for name in (CSV_NAME, DETAILS_NAME, SETTINGS_NAME, SUMMARY_NAME, REPORT_NAME):
            if (out / name).exists() and not (out / name).is_file():
                raise InputError(f"--out {out}: {name} there is not a file; choose another folder")
        # files a sweep writes, in a folder no sweep made (its sweep.json is written before any row)
        own = [n for n in (CSV_NAME, DETAILS_NAME, SUMMARY_NAME, REPORT_NAME) if (out / n).is_file()]
        if own and not (out / SETTINGS_NAME).is_file():
            raise InputError(f"--out {out}: {', '.join(own)} there were not written by a sweep (no "
                             f"{SETTINGS_NAME}), and the sweep would replace them; choose another folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / f".sweep-write-test-{os.getpid()}"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise InputError(f"--out {out}: cannot write there ({exc.strerror or exc})") from None
    return out
