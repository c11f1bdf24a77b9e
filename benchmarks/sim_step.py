"""Benchmark the simulated cell: physics + control + touch steps, and camera frame rates.

    python benchmarks/sim_step.py [--seconds 5] [--frames 30] [--json FILE]

Prints real-time factors (simulated seconds per wall-clock second) at 1 kHz with the whole cell
loaded (Baxter, workcell, skin, impedance control) and camera frames per second with
TinyRenderer at 320 x 240 and 640 x 480, and with the EGL plugin at 640 x 480 where it loads.
JSON keys: physics_rtf_1khz, fps_320_tiny, fps_640_tiny (with the static layer, the default:
see demo/cell/static_layer.py), fps_320_tiny_no_static_layer, fps_640_tiny_no_static_layer,
fps_640_egl (null where EGL does not load), plus breakdowns. The empty cell's camera rates
flatter both renderers: the avatar adds about 4 ms a frame.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

import pybullet as p

from demo.cell.world import World, WorldConfig


def physics_rtf(seconds: float, **config) -> float:
    with World(WorldConfig(**config)) as world:
        world.step(100)  # warm up caches
        steps = int(round(seconds / world.dt))
        start = time.perf_counter()
        world.step(steps)
        return steps * world.dt / (time.perf_counter() - start)


def step_breakdown_us(steps: int = 2000) -> dict[str, float]:
    """Mean microseconds per step spent in control (state, inverse dynamics, torques) and in
    stepSimulation, measured on the same world."""
    with World(WorldConfig()) as world:
        control = physics = 0.0
        for _ in range(steps):
            t0 = time.perf_counter()
            world.controller.apply()
            t1 = time.perf_counter()
            p.stepSimulation(physicsClientId=world.client)
            t2 = time.perf_counter()
            control += t1 - t0
            physics += t2 - t1
        return {"control_us": 1e6 * control / steps, "step_simulation_us": 1e6 * physics / steps}


def skin_refresh_ms(repeats: int = 20) -> float:
    with World(WorldConfig()) as world:
        start = time.perf_counter()
        for _ in range(repeats):
            world.skin.sense_now()
        return 1e3 * (time.perf_counter() - start) / repeats


def camera_fps(width: int, height: int, frames: int, use_egl: bool = False,
               static_layer: bool = True) -> float | None:
    try:
        world = World(WorldConfig(camera_width=width, camera_height=height, use_egl=use_egl,
                                  static_layer=static_layer))
    except RuntimeError as exc:
        if not use_egl:
            raise
        print(f"  EGL unavailable: {exc}")
        return None
    with world:
        world.camera.render()
        start = time.perf_counter()
        for _ in range(frames):
            world.camera.render(world.t)
        return frames / (time.perf_counter() - start)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0, help="simulated seconds per physics run")
    parser.add_argument("--frames", type=int, default=30, help="frames per camera measurement")
    parser.add_argument("--json", type=Path, help="also write the figures to this JSON file")
    args = parser.parse_args(argv)

    results: dict[str, object] = {
        "machine": {"cpus": os.cpu_count(), "python": platform.python_version(),
                    "pybullet_api": p.getAPIVersion()},
    }
    results["physics_rtf_1khz"] = physics_rtf(args.seconds)
    results["physics_rtf_1khz_touch_every_step"] = physics_rtf(args.seconds, touch_period_s=0.0)
    results["physics_rtf_1khz_no_self_collision"] = physics_rtf(args.seconds, self_collision=False)
    results.update(step_breakdown_us())
    results["skin_refresh_all_46_ms"] = skin_refresh_ms()
    results["fps_320_tiny"] = camera_fps(320, 240, args.frames)
    results["fps_640_tiny"] = camera_fps(640, 480, max(5, args.frames // 3))
    results["fps_320_tiny_no_static_layer"] = camera_fps(320, 240, args.frames, static_layer=False)
    results["fps_640_tiny_no_static_layer"] = camera_fps(640, 480, max(5, args.frames // 3), static_layer=False)
    results["fps_640_egl"] = camera_fps(640, 480, args.frames, use_egl=True)

    for key, value in results.items():
        if key != "machine":
            shown = "n/a" if value is None else f"{value:.2f}"
            print(f"{key:40s} {shown}")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
