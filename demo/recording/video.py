"""Video files: MP4 written frame by frame, read back, Case 1 beside Case 2, and the GIF.

Frames are RGB uint8 (H, W, 3); what is drawn on them lives in :mod:`demo.recording.overlays`.
"""
from __future__ import annotations

from pathlib import Path
from typing import Iterable, Iterator, Sequence

import imageio.v2 as imageio
import numpy as np

from demo.recording.overlays import CASE_LABELS, check_rgb, compose_side_by_side, pad_even, resize_to_width
from pipeline.errors import MissingInputError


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
        frame = check_rgb(frame, f"{self.path} frame {self.frames_written}")
        if self._size is None:
            self._size = frame.shape[:2]
        elif frame.shape[:2] != self._size:
            raise ValueError(
                f"{self.path} frame {self.frames_written}: size {frame.shape[:2]} differs from the first frame's {self._size}"
            )
        self._writer.append_data(np.ascontiguousarray(pad_even(frame)))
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
        raise MissingInputError(f"video not found: {path}")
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
        frame = check_rgb(frame, f"{path} frame {i}")
        first_shape = first_shape or frame.shape
        if frame.shape != first_shape:
            raise ValueError(f"{path} frame {i}: size {frame.shape[:2]} differs from the first frame's {first_shape[:2]}")
        picked.append(resize_to_width(frame, max_width))
    if not picked:
        raise ValueError(f"{path}: no frames to write")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    width = picked[0].shape[1]
    for _ in range(5):
        images = _gif_frames([resize_to_width(f, width) for f in picked])
        # disposal=1: each frame is drawn over the previous one, so transparent = unchanged
        images[0].save(path, save_all=True, append_images=images[1:], duration=int(round(1000 / fps)),
                       loop=0, optimize=False, disposal=1, transparency=_GIF_TRANSPARENT)
        if path.stat().st_size <= max_bytes or width < 64:
            break
        width = int(width * 0.8)
    return path
