"""The PyBullet demonstrator: the simulated cell, the avatars, simulated perception and the CLI."""
from __future__ import annotations


def _import_pybullet_quietly() -> None:
    """Import PyBullet once with its C banner ("pybullet build time: ...") sent nowhere: printed
    on stderr by every process that imports it, it came before each one-line error of the CLI
    and over the progress bars of worker processes. Nothing else is silenced."""
    import importlib
    import os
    import sys

    if "pybullet" in sys.modules:
        return
    sys.stderr.flush()
    try:
        saved = os.dup(2)
    except OSError:  # no real stderr (some runners): nothing to silence
        importlib.import_module("pybullet")
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        importlib.import_module("pybullet")
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


_import_pybullet_quietly()
