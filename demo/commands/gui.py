"""`phri-demo gui` (not implemented yet)."""
from __future__ import annotations


def add_arguments(parser) -> None:
    pass


def run(args) -> int:
    raise NotImplementedError("phri-demo gui is not implemented yet")
