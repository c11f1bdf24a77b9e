"""Drawing on video frames: the pipeline overlay, the status labels, frame layouts.

All images are RGB uint8 (H, W, 3); OpenCV draws on them with RGB colour tuples. The overlay
follows the paper's Fig. 7a: keypoints as green dots, the gaze as a red arrow from the head
centroid H through the gaze point G, the intention label top-left (green "1" / red "0").
"""
from __future__ import annotations

from typing import Sequence

import cv2
import numpy as np

from demo.safety import CASES

GREEN = (0, 200, 0)
RED = (230, 0, 0)
GREY = (128, 128, 128)
WHITE = (255, 255, 255)
BLACK = (0, 0, 0)
AMBER = (230, 150, 0)
FONT = cv2.FONT_HERSHEY_SIMPLEX
CASE_LABELS = tuple(case.label for case in CASES)


def check_rgb(image: np.ndarray, name: str) -> np.ndarray:
    image = np.asarray(image)
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ValueError(f"{name} must be an RGB uint8 image (H, W, 3), got {image.dtype} {image.shape}")
    return image


def _point(px: np.ndarray) -> tuple[int, int] | None:
    px = np.asarray(px, dtype=float).reshape(-1)
    if px.size != 2 or not np.all(np.isfinite(px)):
        return None
    return int(round(px[0])), int(round(px[1]))


def _label_box(image: np.ndarray, text: str, origin_px: tuple[int, int], scale: float,
               colour: tuple[int, int, int], text_colour=WHITE) -> int:
    """Text on a filled box whose top-left corner is ``origin_px``; returns the box's right edge."""
    thickness = max(1, int(round(2 * scale)))
    (w, h), baseline = cv2.getTextSize(text, FONT, scale, thickness)
    pad = max(2, int(round(5 * scale)))
    x, y = origin_px
    cv2.rectangle(image, (x, y), (x + w + 2 * pad, y + h + baseline + 2 * pad), colour, cv2.FILLED)
    cv2.putText(image, text, (x + pad, y + pad + h), FONT, scale, text_colour, thickness, cv2.LINE_AA)
    return x + w + 2 * pad


def intention_label(intentional: bool | None) -> tuple[str, tuple[int, int, int]]:
    """The paper's label: green "1" for intentional, red "0" for unintentional (grey: none yet)."""
    if intentional is None:
        return "- no decision", GREY
    return ("1 intentional", GREEN) if intentional else ("0 unintentional", RED)


def draw_status(image: np.ndarray, intentional: bool | None, t: float, event_letter: str = "") -> np.ndarray:
    """Intention label top-left, the event letter beside it, the time bottom-left (in place)."""
    h = image.shape[0]
    scale = max(0.6, h / 400.0)
    text, colour = intention_label(intentional)
    right = _label_box(image, text, (0, 0), 0.8 * scale, colour)
    if event_letter:
        _label_box(image, event_letter, (right + int(round(6 * scale)), 0), 0.8 * scale, BLACK)
    _label_box(image, f"t = {t:.2f} s", (0, h - int(round(32 * scale))), 0.6 * scale, BLACK)
    return image


def overlay_pipeline_view(
    rgb: np.ndarray,
    skeleton_pixels: np.ndarray | None,
    head_px: np.ndarray | None,
    gaze_px: np.ndarray | None,
    intentional: bool | None,
    t: float,
    event_letter: str = "",
    show_status: bool = True,
    min_arrow_px: float = 25.0,
) -> np.ndarray:
    """The overhead camera's image with what the pipeline perceived and decided drawn on it.

    ``skeleton_pixels``: (25, 2) BODY_25 pixels, NaN rows not drawn. The gaze arrow starts at H
    and passes through G; it is lengthened to ``min_arrow_px`` when G is closer than that.
    ``show_status=False`` leaves out the label, time and event (when `draw_status` puts them
    on the composed frame instead). Returns a new image; the input is not changed.
    """
    image = check_rgb(rgb, "overlay_pipeline_view rgb").copy()
    h = image.shape[0]
    scale = max(0.6, h / 400.0)
    if skeleton_pixels is not None:
        pixels = np.asarray(skeleton_pixels, dtype=float)
        if pixels.ndim != 2 or pixels.shape[1] != 2:
            raise ValueError(f"skeleton_pixels must have shape (25, 2), got {pixels.shape}")
        radius = max(3, int(round(h / 80)))
        for px in pixels:
            centre = _point(px)
            if centre is not None:
                cv2.circle(image, centre, radius, GREEN, cv2.FILLED, cv2.LINE_AA)
    head = _point(head_px) if head_px is not None else None
    gaze = _point(gaze_px) if gaze_px is not None else None
    if head is not None and gaze is not None:
        direction = np.subtract(gaze, head, dtype=float)
        length = float(np.hypot(*direction))
        if length > 0:
            tip = np.asarray(head) + direction * max(1.0, min_arrow_px / length)
            cv2.arrowedLine(image, head, (int(round(tip[0])), int(round(tip[1]))), RED,
                            max(2, int(round(2 * scale))), cv2.LINE_AA, tipLength=0.25)
    if show_status:
        draw_status(image, intentional, t, event_letter)
    return image


def pad_even(image: np.ndarray) -> np.ndarray:
    """Pad by one edge row/column where needed: yuv420p needs even width and height."""
    h, w = image.shape[:2]
    if h % 2 == 0 and w % 2 == 0:
        return image
    return np.pad(image, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")


def _resize_to_height(image: np.ndarray, height: int) -> np.ndarray:
    if image.shape[0] == height:
        return image
    width = max(1, int(round(image.shape[1] * height / image.shape[0])))
    return cv2.resize(image, (width, height), interpolation=cv2.INTER_AREA)


def resize_to_width(image: np.ndarray, max_width: int) -> np.ndarray:
    """Scaled down (never up) to at most ``max_width``, keeping the aspect ratio."""
    if image.shape[1] <= max_width:
        return image
    height = max(1, int(round(image.shape[0] * max_width / image.shape[1])))
    return cv2.resize(image, (max_width, height), interpolation=cv2.INTER_AREA)


def add_banner(image: np.ndarray, text: str, height_px: int | None = None) -> np.ndarray:
    """The image with a dark title strip above it."""
    image = check_rgb(image, "banner image")
    height_px = height_px or max(20, image.shape[0] // 14)
    banner = np.full((height_px, image.shape[1], 3), 30, dtype=np.uint8)
    scale = height_px / 40.0
    thickness = max(1, int(round(2 * scale)))
    (_, th), _ = cv2.getTextSize(text, FONT, scale, thickness)
    cv2.putText(banner, text, (int(8 * scale), (height_px + th) // 2), FONT, scale, WHITE, thickness, cv2.LINE_AA)
    return np.vstack([banner, image])


def compose_side_by_side(frame_a: np.ndarray, frame_b: np.ndarray, labels: Sequence[str] = CASE_LABELS) -> np.ndarray:
    """Two frames next to each other (b scaled to a's height), each under its label."""
    frame_a = check_rgb(frame_a, "compose_side_by_side frame_a")
    frame_b = _resize_to_height(check_rgb(frame_b, "compose_side_by_side frame_b"), frame_a.shape[0])
    if len(labels) != 2:
        raise ValueError(f"compose_side_by_side needs two labels, got {len(labels)}")
    banner_px = max(20, frame_a.shape[0] // 14)
    left = add_banner(frame_a, labels[0], banner_px)
    right = add_banner(frame_b, labels[1], banner_px)
    gap = np.full((left.shape[0], 4, 3), 255, dtype=np.uint8)
    return np.hstack([left, gap, right])


def compose_case_frame(
    third_person_rgb: np.ndarray,
    pipeline_rgb: np.ndarray,
    layout: str = "inset",
    inset_width_fraction: float = 0.42,
) -> np.ndarray:
    """One video frame of a case: the third-person view with the pipeline's camera view.

    ``layout="inset"``: the camera view in the top-right corner of the third-person view (the
    size stays the third-person view's); ``"side"``: the camera view to the right, same height.
    """
    scene = check_rgb(third_person_rgb, "compose_case_frame third_person_rgb")
    camera = check_rgb(pipeline_rgb, "compose_case_frame pipeline_rgb")
    if layout == "side":
        return np.hstack([scene, _resize_to_height(camera, scene.shape[0])])
    if layout != "inset":
        raise ValueError(f"compose_case_frame layout must be 'inset' or 'side', got {layout!r}")
    if not 0.0 < inset_width_fraction < 1.0:
        raise ValueError(f"inset_width_fraction must be in (0, 1), got {inset_width_fraction}")
    h, w = scene.shape[:2]
    inset_w = int(round(w * inset_width_fraction))
    inset_h = min(h, int(round(camera.shape[0] * inset_w / camera.shape[1])))
    inset = cv2.resize(camera, (inset_w, inset_h), interpolation=cv2.INTER_AREA)
    frame = scene.copy()
    border = 2
    frame[: inset_h + border, w - inset_w - border:] = WHITE
    frame[:inset_h, w - inset_w:] = inset
    return frame


def no_frame_view(t: float, note: str = "", size_px: tuple[int, int] = (320, 240)) -> np.ndarray:
    """What the inset shows when no camera frame reached perception."""
    w, h = size_px
    image = np.full((h, w, 3), 60, dtype=np.uint8)
    _label_box(image, "no camera frame", (8, h // 2 - 14), 0.6, BLACK)
    if note:
        draw_fault_note(image, note)
    return image


def draw_fault_note(image: np.ndarray, note: str) -> np.ndarray:
    """The active faults, bottom-left of the image (in place)."""
    h = image.shape[0]
    scale = max(0.4, h / 600.0)
    _label_box(image, f"fault: {note}", (0, h - int(round(34 * scale))), scale, AMBER, BLACK)
    return image
