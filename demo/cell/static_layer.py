"""Render what never moves once per camera, and every frame only what moves.

TinyRenderer's cost grows with the pixels each shape covers. In the cell the floor, the table,
the workpiece and Baxter's pedestal and torso cover most of both cameras' images and never move
or change colour, yet a plain render shades them again in every frame (half of a 320 x 240
overhead frame's 20 ms). A :class:`StaticLayer` renders those shapes alone once per camera,
then each frame renders the rest with them hidden, and keeps per pixel whichever of the two is
nearer. With shadows off TinyRenderer shades a pixel from its own triangle alone, so the merge
is the image one render of everything gives, colour, depth and segmentation alike, except
where two shapes lie at exactly the same depth: there the winner may differ, as it may between
two plain renders of one scene (a pixel in a few hundred frames; ``tests/test_static_layer.py``
compares layered frames with those of an identical world drawn without the layer).

Shapes are hidden by an alpha of 0, which TinyRenderer skips, and restored shape by shape from
the colours recorded here. Hence the rules: the static shapes must not move or change colour
(call :meth:`StaticLayer.invalidate` after moving one); a link with several shapes gets back
the colours first recorded, so recolour such a link (the screen, the drill, the avatar's head)
and it reverts; and the layer is only for TinyRenderer in a DIRECT client (a GUI window or the
EGL plugin would show the shapes blinking or blend them).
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
        """A static shape moved (or a one-shape static link was recoloured): every camera
        renders its static image again on next use."""
        for body in {b for b, _, _ in self.static_shapes}:
            self._record_colours(body)  # one-shape links are re-read; see _record_colours
        self.generation += 1

    @contextlib.contextmanager
    def static_hidden(self) -> Iterator[None]:
        """The static shapes hidden for the duration (the per-frame render of what moves)."""
        try:  # restore even after a partial hide: restoring a shown shape changes nothing
            self._set_alpha_zero(self.static_shapes)
            yield
        finally:
            self._restore(self.static_shapes)

    def render_alone(self, render: Callable[[], RawImage]) -> RawImage:
        """``render()`` with every other shape of the client hidden: the cached image."""
        held = set(self.static_shapes)
        others = [s for s in self._all_shapes() if s not in held]
        try:
            self._set_alpha_zero(others)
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
        bodies = [p.getBodyUniqueId(i, physicsClientId=self.client)
                  for i in range(p.getNumBodies(physicsClientId=self.client))]
        present = set(bodies)
        for key in [k for k in self._colours if k[0] not in present]:  # removed bodies: ids get reused
            del self._colours[key]
        shapes = []
        for body in bodies:
            shapes.extend(self._record_colours(body))
        return shapes

    def _record_colours(self, body: int) -> list[_Shape]:
        """The body's shapes, recording the colour of each not seen before.

        Links with one shape are re-read every time (the skin recolours its pads). A link with
        several shapes keeps the colours first read: PyBullet reports the last colour set on
        any of them for all of them, so a second reading after a restore would be wrong. (A
        link whose number of shapes changed is a new body on a reused id: read afresh.)
        """
        by_link = defaultdict(list)
        for data in p.getVisualShapeData(body, physicsClientId=self.client):
            by_link[data[1]].append(tuple(data[7]))
        shapes = []
        for link, colours in by_link.items():
            shrunk = (body, link, len(colours)) in self._colours
            known = all((body, link, i) in self._colours for i in range(len(colours)))
            fresh = len(colours) == 1 or shrunk or not known
            for index, rgba in enumerate(colours):
                key = (body, link, index)
                if fresh:
                    self._colours[key] = rgba
                shapes.append(key)
            if shrunk:
                for stale in [k for k in self._colours if k[:2] == (body, link) and k[2] >= len(colours)]:
                    del self._colours[stale]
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
