"""Render what never moves once per camera, and every frame only what moves.

TinyRenderer's cost grows with the pixels each shape covers. In the cell the floor, the table,
the workpiece and Baxter's pedestal and torso cover most of both cameras' images and never move
or change colour, yet a plain render shades them again in every frame (half of a 320 x 240
overhead frame's 20 ms). A :class:`StaticLayer` renders those shapes alone once per camera,
then each frame renders the rest with them hidden, and keeps per pixel whichever of the two is
nearer. With shadows off TinyRenderer shades a pixel from its own triangle alone, so the merge
is the image one render of everything gives, colour, depth and segmentation alike
(``tests/test_static_layer.py`` compares them pixel for pixel through a whole scenario).

Shapes are hidden by an alpha of 0, which TinyRenderer skips, and restored shape by shape from
the colours recorded here. Hence the rules: the static shapes must not move or change colour
(call :meth:`StaticLayer.invalidate` if they do), and the layer is only for TinyRenderer in a
DIRECT client (a GUI window or the EGL plugin would show the shapes blinking or blend them).
"""
from __future__ import annotations

import contextlib
from collections import defaultdict
from typing import Callable, Iterable, Iterator

import numpy as np
import pybullet as p

# (rgba (H, W, 4) uint8, zbuf (H, W) float in [0, 1], seg (H, W) int or None)
RawImage = tuple[np.ndarray, np.ndarray, "np.ndarray | None"]
_Shape = tuple[int, int, int]  # body, link, shape index within the link


class StaticLayer:
    """The shapes of ``static_links`` ((body, link) pairs) rendered once per camera."""

    def __init__(self, client: int, static_links: Iterable[tuple[int, int]]):
        self.client = client
        wanted = {(int(b), int(link)) for b, link in static_links}
        if not wanted:
            raise ValueError("StaticLayer needs at least one (body, link) to hold")
        self._colours: dict[_Shape, tuple[float, ...]] = {}
        for body in {b for b, _ in wanted}:
            self._record_colours(body)
        self.static_shapes = [s for s in self._colours if (s[0], s[1]) in wanted]
        missing = wanted - {(b, link) for b, link, _ in self.static_shapes}
        if missing:
            raise ValueError(f"StaticLayer: no visual shape on (body, link) {sorted(missing)}")
        self.generation = 0  # bumped by invalidate(): cameras re-render their cached image

    def invalidate(self) -> None:
        """A static shape moved or changed colour: re-record colours, re-render on next use."""
        for body in {b for b, _, _ in self.static_shapes}:
            self._record_colours(body, overwrite=True)
        self.generation += 1

    @contextlib.contextmanager
    def static_hidden(self) -> Iterator[None]:
        """The static shapes hidden for the duration (the per-frame render of what moves)."""
        self._set_alpha_zero(self.static_shapes)
        try:
            yield
        finally:
            self._restore(self.static_shapes)

    def render_alone(self, render: Callable[[], RawImage]) -> RawImage:
        """``render()`` with every other shape of the client hidden: the cached image."""
        others = [s for s in self._all_shapes() if s not in set(self.static_shapes)]
        self._set_alpha_zero(others)
        try:
            return render()
        finally:
            self._restore(others)

    @staticmethod
    def merge(moving: RawImage, static: RawImage, need_depth: bool = True) -> RawImage:
        """Per pixel, whichever image is nearer (the static one on a tie). ``need_depth=False``
        leaves the depth (None) and segmentation out, for colour-only frames."""
        rgba_m, z_m, seg_m = moving
        rgba_s, z_s, seg_s = static
        nearer = z_m < z_s
        # one 32-bit word per RGBA pixel: a single select instead of four byte-wise ones
        rgba = np.where(nearer, _as_words(rgba_m), _as_words(rgba_s)).view(np.uint8).reshape(rgba_s.shape)
        if not need_depth:
            return rgba, None, None
        zbuf = np.where(nearer, z_m, z_s)
        seg = None if seg_m is None or seg_s is None else np.where(nearer, seg_m, seg_s)
        return rgba, zbuf, seg

    # --- colours ----------------------------------------------------------------------------
    def _all_shapes(self) -> list[_Shape]:
        shapes = []
        for body in range(p.getNumBodies(physicsClientId=self.client)):
            body = p.getBodyUniqueId(body, physicsClientId=self.client)
            shapes.extend(self._record_colours(body))
        return shapes

    def _record_colours(self, body: int, overwrite: bool = False) -> list[_Shape]:
        """The body's shapes, recording the colour of each not seen before.

        Links with one shape are re-read every time (the skin recolours its pads). A link with
        several shapes keeps the colours first read: PyBullet reports the last colour set on
        any of them for all of them, so a second reading after a restore would be wrong.
        """
        by_link = defaultdict(list)
        for data in p.getVisualShapeData(body, physicsClientId=self.client):
            by_link[data[1]].append(tuple(data[7]))
        shapes = []
        for link, colours in by_link.items():
            for index, rgba in enumerate(colours):
                key = (body, link, index)
                if overwrite or len(colours) == 1 or key not in self._colours:
                    self._colours[key] = rgba
                shapes.append(key)
        return shapes

    def _set_alpha_zero(self, shapes: list[_Shape]) -> None:
        for body, link, index in shapes:
            r, g, b, _ = self._colours[(body, link, index)]
            p.changeVisualShape(body, link, shapeIndex=index, rgbaColor=[r, g, b, 0.0],
                                physicsClientId=self.client)

    def _restore(self, shapes: list[_Shape]) -> None:
        for body, link, index in shapes:
            p.changeVisualShape(body, link, shapeIndex=index, rgbaColor=list(self._colours[(body, link, index)]),
                                physicsClientId=self.client)


def _as_words(rgba: np.ndarray) -> np.ndarray:
    """(H, W, 4) uint8 viewed as (H, W) uint32, without a copy where it is contiguous."""
    return np.ascontiguousarray(rgba).view(np.uint32)[..., 0]
