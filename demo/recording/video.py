"""Video output: the pipeline overlay, frame layouts, MP4 and GIF writers.

All images are RGB uint8 (H, W, 3); OpenCV draws on them with RGB colour tuples. The overlay
follows the paper's Fig. 7a: keypoints as green dots, the gaze as a red arrow from the head
centroid H through the gaze point G, the intention label top-left (green "1" / red "0").
"""
from __future__ import annotations

from pathlib import Path
from typing import Iterable, Iterator, Sequence

import cv2
import imageio.v2 as imageio
import numpy as np

GREEN = (0, 200, 0)
RED = (230, 0, 0)
GREY = (128, 128, 128)
WHITE = (255, 255, 255)
BLACK = (0, 0, 0)
FONT = cv2.FONT_HERSHEY_SIMPLEX
CASE_LABELS = ("Case 1: safety stop on", "Case 2: safety stop off")


def _check_rgb(image: np.ndarray, name: str) -> np.ndarray:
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
    image = _check_rgb(rgb, "overlay_pipeline_view rgb").copy()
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


def _pad_even(image: np.ndarray) -> np.ndarray:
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


def _resize_to_width(image: np.ndarray, max_width: int) -> np.ndarray:
    """Scaled down (never up) to at most ``max_width``, keeping the aspect ratio."""
    if image.shape[1] <= max_width:
        return image
    height = max(1, int(round(image.shape[0] * max_width / image.shape[1])))
    return cv2.resize(image, (max_width, height), interpolation=cv2.INTER_AREA)


def add_banner(image: np.ndarray, text: str, height_px: int | None = None) -> np.ndarray:
    """The image with a dark title strip above it."""
    image = _check_rgb(image, "banner image")
    height_px = height_px or max(20, image.shape[0] // 14)
    banner = np.full((height_px, image.shape[1], 3), 30, dtype=np.uint8)
    scale = height_px / 40.0
    thickness = max(1, int(round(2 * scale)))
    (_, th), _ = cv2.getTextSize(text, FONT, scale, thickness)
    cv2.putText(banner, text, (int(8 * scale), (height_px + th) // 2), FONT, scale, WHITE, thickness, cv2.LINE_AA)
    return np.vstack([banner, image])


def compose_side_by_side(frame_a: np.ndarray, frame_b: np.ndarray, labels: Sequence[str] = CASE_LABELS) -> np.ndarray:
    """Two frames next to each other (b scaled to a's height), each under its label."""
    frame_a = _check_rgb(frame_a, "compose_side_by_side frame_a")
    frame_b = _resize_to_height(_check_rgb(frame_b, "compose_side_by_side frame_b"), frame_a.shape[0])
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
    scene = _check_rgb(third_person_rgb, "compose_case_frame third_person_rgb")
    camera = _check_rgb(pipeline_rgb, "compose_case_frame pipeline_rgb")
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


class VideoWriter:
    """MP4 (H.264, yuv420p) written frame by frame through imageio's ffmpeg plugin.

    The first frame fixes the size; odd sizes are padded by one pixel to even. Use as a
    context manager, or call `close()` (a video is only playable once closed).
    """

    def __init__(self, path: str | Path, fps: float = 30.0, crf: int = 23, preset: str = "veryfast") -> None:
        if fps <= 0:
            raise ValueError(f"{path}: fps must be positive, got {fps}")
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.fps = float(fps)
        self.frames_written = 0
        self._size: tuple[int, int] | None = None  # (height, width) of the frames as given
        self._writer = imageio.get_writer(
            self.path, format="FFMPEG", mode="I", fps=self.fps, codec="libx264", pixelformat="yuv420p",
            quality=None, macro_block_size=2, ffmpeg_log_level="error",
            output_params=["-crf", str(crf), "-preset", preset, "-movflags", "+faststart"],
        )

    def write(self, frame: np.ndarray) -> None:
        if self._writer is None:
            raise ValueError(f"{self.path}: video writer is closed")
        frame = _check_rgb(frame, f"{self.path} frame {self.frames_written}")
        if self._size is None:
            self._size = frame.shape[:2]
        elif frame.shape[:2] != self._size:
            raise ValueError(
                f"{self.path} frame {self.frames_written}: size {frame.shape[:2]} differs from the first frame's {self._size}"
            )
        self._writer.append_data(np.ascontiguousarray(_pad_even(frame)))
        self.frames_written += 1

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None

    def __enter__(self) -> VideoWriter:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def write_video(path: str | Path, frames: Iterable[np.ndarray], fps: float = 30.0) -> Path:
    with VideoWriter(path, fps) as writer:
        for frame in frames:
            writer.write(frame)
    return Path(path)


def read_video(path: str | Path) -> tuple[Iterator[np.ndarray], float]:
    """(frames, fps) of a video file; frames are read lazily."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"video not found: {path}")
    reader = imageio.get_reader(path, format="FFMPEG")
    fps = float(reader.get_meta_data().get("fps", 30.0))

    def frames() -> Iterator[np.ndarray]:
        try:
            for frame in reader:
                yield np.asarray(frame)[..., :3]
        finally:
            reader.close()

    return frames(), fps


def side_by_side_frames(case1_path: str | Path, case2_path: str | Path,
                        labels: Sequence[str] = CASE_LABELS) -> tuple[Iterator[np.ndarray], float]:
    """(frames, fps): the two cases' videos composed frame by frame, at Case 1's frame rate.

    If one video is shorter its last frame is held, so both stories play to the end.
    """
    frames_a, fps = read_video(case1_path)
    frames_b, _ = read_video(case2_path)

    def frames() -> Iterator[np.ndarray]:
        last_a = last_b = None
        while True:
            a, b = next(frames_a, None), next(frames_b, None)
            if a is None and b is None:
                return
            last_a = a if a is not None else last_a
            last_b = b if b is not None else last_b
            yield compose_side_by_side(last_a, last_b, labels)

    return frames(), fps


def write_side_by_side_video(
    case1_path: str | Path,
    case2_path: str | Path,
    out_path: str | Path,
    labels: Sequence[str] = CASE_LABELS,
    gif_path: str | Path | None = None,
    gif_fps: float = 8.0,
    gif_max_width: int = 640,
) -> Path:
    """`side_by_side.mp4` from the two cases' videos (and, with ``gif_path``, the GIF of it in
    the same pass, so the videos are decoded once)."""
    frames, fps = side_by_side_frames(case1_path, case2_path, labels)
    with VideoWriter(out_path, fps) as writer:
        def written() -> Iterator[np.ndarray]:
            for frame in frames:
                writer.write(frame)
                yield frame

        if gif_path is None:
            for _ in written():
                pass
        else:
            write_gif(written(), gif_path, fps=gif_fps, max_width=gif_max_width, source_fps=fps)
    if writer.frames_written == 0:
        raise ValueError(f"no frames in {case1_path} or {case2_path}")
    return Path(out_path)


_GIF_TRANSPARENT = 255  # palette index reserved for "unchanged since the previous frame"


def _gif_frames(images: list[np.ndarray]):
    """Pillow palette images on one shared palette, each frame storing only what changed.

    One palette for all frames keeps colours from flickering; no dithering keeps static regions
    identical between frames, and those pixels are written transparent, which GIF's LZW
    compresses to almost nothing (about 5x smaller files than full frames).
    """
    from PIL import Image

    step = max(1, len(images) // 8)
    montage = Image.fromarray(np.vstack(images[::step]))
    palette_image = montage.quantize(colors=_GIF_TRANSPARENT, method=Image.Quantize.MEDIANCUT)
    palette = palette_image.getpalette()
    frames, previous = [], None
    for image in images:
        indices = np.asarray(Image.fromarray(image).quantize(palette=palette_image, dither=Image.Dither.NONE))
        stored = indices.copy()
        if previous is not None:
            stored[indices == previous] = _GIF_TRANSPARENT
        previous = indices
        frame = Image.fromarray(stored, mode="P")
        frame.putpalette(palette)
        frames.append(frame)
    return frames


def _subsample(frames: Iterable[np.ndarray], stride: float) -> Iterator[tuple[int, np.ndarray]]:
    """(index, frame) for every ``stride``-th frame (stride may be fractional), read lazily."""
    next_pick = 0.0
    for i, frame in enumerate(frames):
        if i + 1e-9 >= next_pick:
            next_pick += stride
            yield i, frame


def write_gif(
    frames: Iterable[np.ndarray],
    path: str | Path,
    fps: float = 10.0,
    max_width: int = 640,
    source_fps: float | None = None,
    max_bytes: int = 3_000_000,
) -> Path:
    """A small looping GIF for a README.

    Frames are subsampled from ``source_fps`` (default: keep every frame) to ``fps`` and scaled
    down to at most ``max_width`` as they are read, so a long video never sits in memory at full
    size. If the file exceeds ``max_bytes`` it is rewritten at 80 % of the width, a few times at
    most, then left as it is.
    """
    if fps <= 0 or max_width < 16:
        raise ValueError(f"{path}: need fps > 0 and max_width >= 16, got fps={fps}, max_width={max_width}")
    stride = max(1.0, (source_fps or fps) / fps)
    picked, first_shape = [], None
    for i, frame in _subsample(frames, stride):
        frame = _check_rgb(frame, f"{path} frame {i}")
        first_shape = first_shape or frame.shape
        if frame.shape != first_shape:
            raise ValueError(f"{path} frame {i}: size {frame.shape[:2]} differs from the first frame's {first_shape[:2]}")
        picked.append(_resize_to_width(frame, max_width))
    if not picked:
        raise ValueError(f"{path}: no frames to write")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    width = picked[0].shape[1]
    for _ in range(5):
        images = _gif_frames([_resize_to_width(f, width) for f in picked])
        # disposal=1: each frame is drawn over the previous one, so transparent = unchanged
        images[0].save(path, save_all=True, append_images=images[1:], duration=int(round(1000 / fps)),
                       loop=0, optimize=False, disposal=1, transparency=_GIF_TRANSPARENT)
        if path.stat().st_size <= max_bytes or width < 64:
            break
        width = int(width * 0.8)
    return path
