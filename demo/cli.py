"""`phri-demo`: the project's command-line tool.

Each subcommand lives in its own module ``demo.commands.<name>`` exposing
``add_arguments(parser)`` and ``run(args) -> int``; their heavy imports wait until their
command runs (importing ``demo`` imports PyBullet, quietly: see ``demo/__init__.py``).
"""
from __future__ import annotations

import argparse
import importlib
import signal
import sys

from demo.runs.pool import Interrupted, plain_warnings
from pipeline.errors import USER_ERRORS

SUBCOMMANDS = {
    "compare": "Run both scenarios with the safety stop on and off (the default command).",
    "run": "Run one scenario in one case.",
    "gui": "Interactive PyBullet GUI (needs a display). Keys: t safety stop on/off, h look away / look back, "
           "b bump the arm with the body, q or Esc quit.",
    "table": "Reproduce the paper's Tables I and II and McNemar's tests from the real data.",
    "train": "Train a classifier on a dataset CSV and save the model file.",
    "eval": "Train on one dataset and evaluate on another.",
    "dataset": "Generate synthetic training data from randomized simulated episodes.",
    "sweep": "Safety stop on and off over many random episodes and sensor faults: CSV, summary, report.",
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="phri-demo",
        description="Intention and attention recognition for safe pHRI (Wong et al.): "
        "demonstrations, training and evaluation. With no subcommand: "
        "`phri-demo compare --out recordings/ --overwrite` (it replaces the previous run's outputs there).",
        allow_abbrev=False,
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, help_text in SUBCOMMANDS.items():
        module = importlib.import_module(f"demo.commands.{name}")
        # no abbreviations: sweep's --faults taken for run's --fault, with other semantics, ran silently
        sp = sub.add_parser(name, help=help_text, description=help_text, allow_abbrev=False)
        module.add_arguments(sp)
    return parser


_terminated = False  # SIGTERM came: the command exits 143, not Ctrl-C's 130


def _stop_like_ctrl_c(signum, frame):
    # SIGTERM takes the path Ctrl-C takes: joblib then ends its worker processes (on SIGTERM's
    # default action they outlived the parent and went on simulating) and the sweep writes its
    # summary of what finished. `run` and `compare` install their own handler while they run.
    global _terminated
    _terminated = True
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv:
        argv = ["compare", "--out", "recordings/", "--overwrite"]  # the README's first command, again and again
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    module = importlib.import_module(f"demo.commands.{args.command}")
    global _terminated
    _terminated = False
    previous = signal.signal(signal.SIGTERM, _stop_like_ctrl_c)
    try:
        code = int(module.run(args) or 0)
        # stopped by SIGTERM: 143, whatever the command made of it (a sweep writes its summary and
        # says 130, as for Ctrl-C; the GUI ends its session as for the quit key and says 0)
        return 143 if _terminated and code in (0, 130) else code
    except USER_ERRORS as exc:  # the user's mistakes: one clear line; anything else is a bug and keeps its traceback
        print(f"phri-demo {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except Interrupted as stop:
        print(f"phri-demo {args.command}: stopped by {stop.signal_name}; what finished is written", file=sys.stderr)
        return stop.exit_code
    except KeyboardInterrupt:
        print(f"phri-demo {args.command}: stopped; what finished is kept (run it again to go on)", file=sys.stderr)
        return 143 if _terminated else 130
    finally:
        signal.signal(signal.SIGTERM, previous)


def console_main() -> int:
    """The ``phri-demo`` command: :func:`main`, with warnings as one line above the progress bar
    (:func:`demo.runs.pool.plain_warnings`). ``main`` itself, called from Python, leaves the
    warnings as Python shows them (``pytest.warns``, ``catch_warnings`` and notebooks see them)."""
    plain_warnings()
    return main()


if __name__ == "__main__":
    sys.exit(console_main())
