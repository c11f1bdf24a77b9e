"""`phri-demo compare` (not implemented yet)."""
from __future__ import annotations


def add_arguments(parser) -> None:
    pass


def run(args) -> int:
    raise NotImplementedError("phri-demo compare is not implemented yet")
