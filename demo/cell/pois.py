"""Named points of interest (POIs): world positions that perception and plots look up by name."""
from __future__ import annotations

from typing import Callable

import numpy as np

PoiFunction = Callable[[], "np.ndarray"]


class PoiRegistry:
    """Name -> function returning the point's current world position (3,).

    Positions are evaluated when asked, from the simulator's current state, so they are always
    those of the latest physics step without costing anything on steps nobody looks.
    """

    def __init__(self) -> None:
        self._functions: dict[str, PoiFunction] = {}

    def register(self, name: str, fn: PoiFunction) -> None:
        if not name:
            raise ValueError("POI name must be a non-empty string")
        self._functions[name] = fn

    def unregister(self, name: str) -> None:
        self._functions.pop(name, None)

    def names(self) -> list[str]:
        return list(self._functions)

    def position(self, name: str) -> np.ndarray:
        try:
            fn = self._functions[name]
        except KeyError:
            raise KeyError(f"unknown point of interest '{name}'; known: {self.names()}") from None
        pos = np.asarray(fn(), dtype=float)
        if pos.shape != (3,):
            raise ValueError(f"POI '{name}' returned shape {pos.shape}, expected (3,)")
        return pos

    def positions(self) -> dict[str, np.ndarray]:
        return {name: self.position(name) for name in self._functions}

    def __contains__(self, name: str) -> bool:
        return name in self._functions
