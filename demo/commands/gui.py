"""`phri-demo gui`: the interactive demo in PyBullet's window (needs a display).

    phri-demo gui [--safety on|off] [--seed N] [--train-data CSV] [--pipeline-hz HZ] [--no-real-time]

Keys t (safety stop), h (look away / look back), b (bump), q or Esc (quit); see
:mod:`demo.gui.controls`. Without a display it says why on stderr and exits with status 2.
Ctrl-C ends the session like the quit key (0); SIGTERM exits with 143. Closing the window with the
window manager's button ends PyBullet's connection to it (status 1: PyBullet's window takes no
polite close request); use q or Esc.
"""
from __future__ import annotations

import sys


def add_arguments(parser) -> None:
    parser.add_argument("--safety", choices=("on", "off"), default="on",
                        help="safety stop at the start: on = Case 1, off = Case 2 (key t toggles it)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the person's script and the sensors' noise (default 0)")
    parser.add_argument("--train-data", default=None, metavar="CSV",
                        help="train the robot's kNN-11 on this CSV (default: the synthetic training data)")
    parser.add_argument("--pipeline-hz", type=float, default=10.0,
                        help="camera pipeline rate (Hz; the paper's about 4-10; default 10, at most the physics' 1000)")
    parser.add_argument("--no-real-time", action="store_true",
                        help="run as fast as the simulation goes instead of at the wall clock's pace")


def run(args) -> int:
    from demo.gui import GuiConfig, GuiUnavailable, check_display, run_gui

    from demo.case import CaseConfig, check_rates

    check_rates(CaseConfig.physics_hz, args.pipeline_hz, ("the physics' rate", "--pipeline-hz"))
    from demo.commands._checks import non_negative_int, training_data

    non_negative_int(args.seed, "--seed")
    training_data(args.train_data, "--train-data")  # the options first, then the display
    try:
        check_display()  # before training: fail in a blink, not after the model is built
        from demo.classifier import train_robot_model

        model = train_robot_model(args.train_data)
        run_gui(model, GuiConfig(safety=args.safety == "on", seed=args.seed, pipeline_hz=args.pipeline_hz,
                                 real_time=not args.no_real_time))
    except GuiUnavailable as exc:
        print(f"phri-demo gui: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # Ctrl-C in the terminal ends the session like the quit key
        return 0
    return 0
