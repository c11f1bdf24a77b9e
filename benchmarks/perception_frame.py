"""How much simulated perception adds to a camera frame, and what the scripted human costs per step.

    python benchmarks/perception_frame.py [--frames 40] [--width 320 --height 240] [--json FILE]

Measures, with the user standing at the table holding the robot's wrist:
- ``render_ms``: one TinyRenderer frame (RGB, depth, segmentation) alone;
- ``perception_frame_ms``: one pipeline frame = render + keypoints + gaze + POIs + Observation;
- ``overhead``: their ratio minus 1 (the target is at most 0.20);
- ``physics_step_us`` / ``physics_step_with_human_us``: one world step without / with the human.
Render and perception frames are interleaved so load changes on the machine hit both alike.
"""
from __future__ import annotations

import argparse
import json
import math
import statistics
import time

import numpy as np


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=40)
    parser.add_argument("--width", type=int, default=320)
    parser.add_argument("--height", type=int, default=240)
    parser.add_argument("--json", metavar="FILE", help="also write the figures to this JSON file")
    args = parser.parse_args(argv)

    from demo.human.person import ScriptedHuman
    from demo.perception.simulated import Perception
    from demo.script import Script
    from demo.cell.world import World, WorldConfig

    world = World(WorldConfig(camera_width=args.width, camera_height=args.height, initial_mode="compliant",
                              recolour_pads=False))
    start = time.perf_counter()
    world.step(1000)
    bare_step_us = (time.perf_counter() - start) * 1e3
    world.reset()
    script = (Script(0).at(0.0).stand_at((1.15, -0.45), yaw=math.pi).look_at("workpiece")
              .at(0.1).reach("right", "right_wrist", duration=1.0).at(1.2).grasp("right").end_at(10.0))
    human = ScriptedHuman(world, script)
    start = time.perf_counter()
    world.step(2000)
    human_step_us = (time.perf_counter() - start) / 2000 * 1e6
    perception = Perception(world, human.avatar, rng=np.random.default_rng(0))

    render_s, frame_s = [], []
    for _ in range(args.frames):
        world.step(50)
        start = time.perf_counter()
        world.camera.render(world.t)
        render_s.append(time.perf_counter() - start)
        start = time.perf_counter()
        perception.observe()
        frame_s.append(time.perf_counter() - start)
    world.close()

    render_ms = statistics.median(render_s) * 1e3
    frame_ms = statistics.median(frame_s) * 1e3
    figures = {
        "image_px": [args.width, args.height],
        "frames": args.frames,
        "render_ms": round(render_ms, 2),
        "perception_frame_ms": round(frame_ms, 2),
        "overhead": round(frame_ms / render_ms - 1.0, 3),
        "physics_step_us": round(bare_step_us, 1),
        "physics_step_with_human_us": round(human_step_us, 1),
    }
    for key, value in figures.items():
        print(f"{key:28s} {value}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(figures, f, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
