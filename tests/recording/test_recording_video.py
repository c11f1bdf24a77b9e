"""Overlay drawing, frame layouts, MP4 and GIF writing (real ffmpeg, real files)."""
import numpy as np
import pytest
from PIL import Image

from demo.recording.overlays import compose_case_frame, compose_side_by_side, overlay_pipeline_view
from demo.recording.video import VideoWriter, read_video, write_gif, write_side_by_side_video, write_video


def moving_square(n, h=48, w=64, colour=(200, 40, 40)):
    frames = []
    for k in range(n):
        f = np.full((h, w, 3), 30, dtype=np.uint8)
        x = (4 * k) % (w - 10)
        f[10:20, x:x + 10] = colour
        frames.append(f)
    return frames


def is_green(px):
    return px[1] > 150 and px[0] < 80 and px[2] < 80


def is_red(px):
    return px[0] > 150 and px[1] < 80 and px[2] < 80


def test_overlay_draws_keypoints_gaze_and_label():
    rgb = np.full((240, 320, 3), 128, dtype=np.uint8)
    skeleton = np.full((25, 2), np.nan)
    skeleton[1] = (200, 150)
    out = overlay_pipeline_view(rgb, skeleton, np.array([100.0, 100.0]), np.array([160.0, 100.0]), True, 3.1, "C")
    assert is_green(out[150, 200])  # the keypoint
    assert is_red(out[100, 130])  # on the arrow from H (100, 100) towards G (160, 100)
    assert (out[150, 60] == 128).all()  # nothing drawn where there is no keypoint
    assert is_green(out[2, 2])  # label box top-left, green for intentional
    assert (rgb == 128).all()  # input untouched
    red = overlay_pipeline_view(rgb, None, None, None, False, 0.0)
    assert is_red(red[2, 2])
    grey = overlay_pipeline_view(rgb, None, None, None, None, 0.0, show_status=False)
    assert (grey == 128).all()


def test_short_gaze_is_lengthened_but_keeps_its_direction():
    rgb = np.zeros((240, 320, 3), dtype=np.uint8)
    out = overlay_pipeline_view(rgb, None, np.array([100.0, 100.0]), np.array([103.0, 100.0]), None, 0.0, show_status=False)
    assert is_red(out[100, 115])  # beyond G, along +x
    assert not out[100, 85].any()  # nothing behind H


def test_overlay_rejects_bad_shapes():
    with pytest.raises(ValueError, match="RGB uint8"):
        overlay_pipeline_view(np.zeros((10, 10)), None, None, None, True, 0.0)
    with pytest.raises(ValueError, match=r"\(25, 2\)"):
        overlay_pipeline_view(np.zeros((10, 10, 3), np.uint8), np.zeros((25, 3)), None, None, True, 0.0)


def test_mp4_round_trip_frame_count_size_and_colour(tmp_path):
    frames = moving_square(12)
    path = write_video(tmp_path / "v" / "case1.mp4", frames, fps=30)
    back, fps = read_video(path)
    back = list(back)
    assert fps == pytest.approx(30.0)
    assert len(back) == 12
    assert back[0].shape == (48, 64, 3)
    assert np.abs(back[5][12:18, 22:28].astype(int) - (200, 40, 40)).max() < 40  # the square at x = 20..30


def test_odd_sizes_are_padded_to_even_and_size_changes_rejected(tmp_path):
    with VideoWriter(tmp_path / "odd.mp4", fps=10) as writer:
        for f in moving_square(3, h=47, w=63):
            writer.write(f)
        with pytest.raises(ValueError, match="differs from the first"):
            writer.write(np.zeros((48, 64, 3), np.uint8))
    frames, _ = read_video(tmp_path / "odd.mp4")
    assert [f.shape for f in frames] == [(48, 64, 3)] * 3
    with pytest.raises(FileNotFoundError):
        read_video(tmp_path / "none.mp4")


def test_gif_is_subsampled_downscaled_and_small(tmp_path):
    frames = moving_square(60, h=100, w=200)
    path = write_gif(frames, tmp_path / "demo.gif", fps=10, max_width=100, source_fps=30)
    with Image.open(path) as gif:
        assert gif.size == (100, 50)
        assert gif.n_frames == 20
    assert path.stat().st_size < 3_000_000
    with Image.open(path) as gif:  # frames store only changes: decoded frames must still be whole
        for k in (0, 7, 19):
            gif.seek(k)
            decoded = np.asarray(gif.convert("RGB")).astype(int)
            expected = frames[3 * k][::2, ::2].astype(int)
            assert np.abs(decoded - expected).max() < 30, k
    # an impossible budget makes it shrink the width before giving up
    tiny = write_gif(frames, tmp_path / "tiny.gif", fps=10, max_width=100, source_fps=30, max_bytes=1)
    with Image.open(tiny) as gif:
        assert gif.size[0] < 100


def test_layouts(tmp_path):
    scene = np.full((480, 640, 3), 50, dtype=np.uint8)
    camera = np.full((240, 320, 3), 200, dtype=np.uint8)
    inset = compose_case_frame(scene, camera)
    assert inset.shape == scene.shape
    assert (inset[50, 600] == 200).all() and (inset[400, 100] == 50).all()
    side = compose_case_frame(scene, camera, layout="side")
    assert side.shape == (480, 1280, 3)
    with pytest.raises(ValueError, match="layout"):
        compose_case_frame(scene, camera, layout="pip")
    pair = compose_side_by_side(scene, camera, ("Case 1", "Case 2"))
    assert pair.shape[1] == 640 + 4 + 640 and pair.shape[0] > 480
    assert (pair[-1, 700] == 200).all()  # camera scaled to the scene's height on the right


def test_side_by_side_video_holds_the_shorter_case(tmp_path):
    write_video(tmp_path / "case1.mp4", moving_square(10), fps=10)
    write_video(tmp_path / "case2.mp4", moving_square(7, colour=(40, 200, 40)), fps=10)
    path = write_side_by_side_video(tmp_path / "case1.mp4", tmp_path / "case2.mp4", tmp_path / "side_by_side.mp4")
    frames, fps = read_video(path)
    frames = list(frames)
    assert len(frames) == 10 and fps == pytest.approx(10.0)
    assert frames[0].shape[1] == 64 + 4 + 64
