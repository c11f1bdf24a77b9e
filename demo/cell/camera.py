"""The overhead RGB-D camera: a RealSense D435 model rendered by PyBullet.

Field of view: the D435 colour stream is 69 x 42 degrees at 16:9 (1920 x 1080). Its 4:3 modes
(640 x 480, 320 x 240 after scaling) keep the full sensor height and crop the sides, so this
model keeps the vertical field of view (42 degrees) for every size and derives the horizontal
one from the aspect ratio: 69 degrees at 16:9 (1280 x 720), 54 degrees at 4:3.

Pixels follow OpenCV: (u, v) = (column, row) with (0, 0) the centre of the top-left pixel;
the camera frame is x right, y down, z forward (optical axis). Depth is metric along z.
"""
from __future__ import annotations

import math
import contextlib
import importlib.util
import os
import sys
from dataclasses import dataclass

import cv2
import numpy as np
import pybullet as p

MAX_WIDTH_PX, MAX_HEIGHT_PX = 1280, 720


@dataclass(frozen=True)
class CameraConfig:
    # The D435's 424 x 240 colour mode: its 69 x 42 degree field of view (a 4:3 image would
    # cut it to 54 degrees across and lose the hands of a person beside the robot's arms).
    width_px: int = 424
    height_px: int = 240
    fov_y_deg: float = 42.0  # D435 colour, vertical
    near_m: float = 0.1
    far_m: float = 6.0
    # 0.85 m above Baxter's head (head pan joint at 1.61 m), looking down at the user's side,
    # aimed between the two arms' work zones (both arms are guided in the random episodes).
    position_m: tuple[float, float, float] = (0.06, 0.0, 2.46)
    target_m: tuple[float, float, float] = (1.2, -0.2, 1.1)
    use_egl: bool = False

    def __post_init__(self) -> None:
        if not (0 < self.width_px <= MAX_WIDTH_PX and 0 < self.height_px <= MAX_HEIGHT_PX):
            raise ValueError(f"camera size must be at most {MAX_WIDTH_PX} x {MAX_HEIGHT_PX} px, "
                             f"got {self.width_px} x {self.height_px}")
        if not 0 < self.near_m < self.far_m:
            raise ValueError(f"camera needs 0 < near_m < far_m, got {self.near_m}, {self.far_m}")
        if not 0 < self.fov_y_deg < 180:
            raise ValueError(f"camera fov_y_deg must be in (0, 180), got {self.fov_y_deg}")


@dataclass(frozen=True)
class CameraFrame:
    rgb: np.ndarray  # (H, W, 3) uint8
    depth_m: np.ndarray  # (H, W) float32, along the optical axis; far_m where nothing is seen
    seg_body: np.ndarray  # (H, W) int32 body unique id, -1 for background
    seg_link: np.ndarray  # (H, W) int32 link index (-1 = base or background)
    t: float


def look_at(position, target, up=(0.0, 0.0, 1.0)) -> np.ndarray:
    """4x4 pose of an OpenCV camera at `position` looking at `target` (world to camera axes)."""
    eye = np.asarray(position, float)
    forward = np.asarray(target, float) - eye
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, np.asarray(up, float))
    if np.linalg.norm(right) < 1e-9:
        raise ValueError("camera looks along its up vector; choose another target or up")
    right /= np.linalg.norm(right)
    down = np.cross(forward, right)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = right, down, forward, eye
    return T


@contextlib.contextmanager
def quiet_native_stdout():
    """Silence what PyBullet's C code prints to stdout (the EGL plugin's driver banner)."""
    sys.stdout.flush()
    try:
        saved = os.dup(1)
    except OSError:  # no real stdout (some test runners): nothing to silence
        yield
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


def load_egl_plugin(client: int) -> int:
    """Load PyBullet's EGL renderer into `client`; raise if it cannot (never render blank frames).

    Must run before any body exists in the client: bodies created earlier are invisible to it.
    """
    spec = importlib.util.find_spec("eglRenderer")
    if spec is None or not spec.origin:
        raise RuntimeError("EGL renderer requested but PyBullet's eglRenderer module is not installed")
    if p.getNumBodies(physicsClientId=client) > 0:
        raise RuntimeError("the EGL plugin must be loaded before any body is created")
    with quiet_native_stdout():
        plugin = p.loadPlugin(spec.origin, "_eglRendererPlugin", physicsClientId=client)
    if plugin < 0:
        raise RuntimeError("EGL renderer requested but the plugin failed to load (no EGL device?)")
    return plugin


def _principal_point_px(width_px: int, height_px: int, use_egl: bool) -> tuple[float, float]:
    """Where the optical axis pierces the image, in OpenCV pixel coordinates.

    An ideal OpenGL raster puts it at ((W - 1) / 2, (H - 1) / 2). TinyRenderer's raster sits half
    a pixel right and half a pixel up of that: with (W / 2, H / 2 - 1) every pixel of a known
    box, wall and floor deprojects onto its surface exactly (at 320 x 240 and 640 x 480), while
    the ideal centre leaves ~4 mm of error at 3 m. The EGL path keeps the ideal centre; it is
    good to ~5 mm (see tests/test_cell_camera.py).
    """
    if use_egl:
        return width_px / 2 - 0.5, height_px / 2 - 0.5
    return width_px / 2, height_px / 2 - 1.0


class OverheadCamera:
    """Renders RGB, metric depth and segmentation; converts between pixels and world points."""

    def __init__(self, client: int, config: CameraConfig | None = None, egl_loaded: bool = False):
        self.client = client
        self.config = config or CameraConfig()
        if self.config.use_egl and not egl_loaded:
            raise RuntimeError("CameraConfig.use_egl is set but the EGL plugin was not loaded "
                               "(call load_egl_plugin before creating bodies)")
        c = self.config
        self.width_px, self.height_px = c.width_px, c.height_px
        f_px = (c.height_px / 2) / math.tan(math.radians(c.fov_y_deg) / 2)
        cx_px, cy_px = _principal_point_px(c.width_px, c.height_px, c.use_egl)
        self.K = np.array([[f_px, 0.0, cx_px], [0.0, f_px, cy_px], [0.0, 0.0, 1.0]])
        self.fov_x_deg = math.degrees(2 * math.atan(c.width_px / 2 / f_px))
        self._renderer = p.ER_BULLET_HARDWARE_OPENGL if c.use_egl else p.ER_TINY_RENDERER
        self._projection = p.computeProjectionMatrixFOV(c.fov_y_deg, c.width_px / c.height_px,
                                                        c.near_m, c.far_m, physicsClientId=client)
        self.static_layer = None
        self._static_image = None  # (generation, RawImage) of the static layer from this pose
        self.set_pose(look_at(c.position_m, c.target_m))

    def use_static_layer(self, layer) -> None:
        """Render the shapes of ``layer`` (a :class:`demo.cell.static_layer.StaticLayer`) once and
        only the rest per frame; the images are the same, in about half the time. None: off."""
        if layer is not None and self.config.use_egl:
            raise ValueError("the static layer works with TinyRenderer only (this camera uses EGL)")
        self.static_layer = layer
        self._static_image = None

    def set_pose(self, T_world_camera: np.ndarray) -> None:
        """Place the camera: 4x4 pose of the OpenCV camera frame in the world."""
        T = np.asarray(T_world_camera, float)
        if T.shape != (4, 4):
            raise ValueError(f"T_world_camera must be 4x4, got {T.shape}")
        self.T_world_camera = T.copy()
        self._T_camera_world = np.linalg.inv(T)
        gl_from_cv = np.diag([1.0, -1.0, -1.0, 1.0])  # OpenGL camera: y up, looking along -z
        view = gl_from_cv @ self._T_camera_world
        self._view = view.T.reshape(-1).tolist()  # column-major, as OpenGL wants it
        self._static_image = None  # the static layer looks different from here

    def render(self, t: float = float("nan")) -> CameraFrame:
        c = self.config
        rgba, zbuf, seg = self._render_raw(with_seg=True)
        depth = c.far_m * c.near_m / (c.far_m - (c.far_m - c.near_m) * zbuf.astype(np.float64))
        background = seg < 0
        seg_body = np.where(background, np.int32(-1), seg & ((1 << 24) - 1))
        seg_link = np.where(background, np.int32(-1), (seg >> 24) - 1)
        return CameraFrame(cv2.cvtColor(rgba, cv2.COLOR_RGBA2RGB), depth.astype(np.float32),
                           seg_body, seg_link, t)

    def render_rgb(self) -> np.ndarray:
        """Colour only (H, W, 3) uint8: no segmentation pass, about half the cost of render()."""
        rgba, _, _ = self._render_raw(with_seg=False)
        return cv2.cvtColor(rgba, cv2.COLOR_RGBA2RGB)  # a contiguous copy, 50x faster than slicing

    def _render_raw(self, with_seg: bool):
        """(rgba, zbuf, seg or None) of the whole scene, through the static layer if one is set."""
        layer = self.static_layer
        if layer is None:
            return self._get_camera_image(with_seg)
        if self._static_image is None or self._static_image[0] != layer.generation:
            self._static_image = (layer.generation, layer.render_alone(lambda: self._get_camera_image(True)))
        with layer.static_hidden():
            moving = self._get_camera_image(with_seg)
        return layer.merge(moving, self._static_image[1], need_depth=with_seg)

    def _get_camera_image(self, with_seg: bool):
        c = self.config
        flags = p.ER_SEGMENTATION_MASK_OBJECT_AND_LINKINDEX if with_seg else p.ER_NO_SEGMENTATION_MASK
        _, _, rgba, zbuf, seg = p.getCameraImage(
            c.width_px, c.height_px, self._view, self._projection, renderer=self._renderer,
            flags=flags, shadow=0, physicsClientId=self.client)
        rgba = np.asarray(rgba, dtype=np.uint8).reshape(c.height_px, c.width_px, 4)
        zbuf = np.asarray(zbuf, dtype=np.float32).reshape(c.height_px, c.width_px)  # as PyBullet gives them
        seg = np.asarray(seg, dtype=np.int32).reshape(c.height_px, c.width_px) if with_seg else None
        return rgba, zbuf, seg

    # --- geometry ---------------------------------------------------------------------------
    def project(self, points_world) -> tuple[np.ndarray, np.ndarray]:
        """World points (N, 3) -> pixels (N, 2) [u, v] and depths (N,) along the optical axis."""
        pts = np.atleast_2d(np.asarray(points_world, float))
        if pts.shape[1] != 3:
            raise ValueError(f"points_world must have shape (N, 3), got {pts.shape}")
        cam = pts @ self._T_camera_world[:3, :3].T + self._T_camera_world[:3, 3]
        z = cam[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            uv = (cam[:, :2] / z[:, None]) * np.diag(self.K)[:2] + self.K[:2, 2]
        uv[z <= 0] = np.nan  # behind the camera: no pixel
        return uv, z

    def deproject(self, pixels, depth_m) -> np.ndarray:
        """Pixels (N, 2) [u, v] with depths (N,) along the optical axis -> world points (N, 3)."""
        uv = np.atleast_2d(np.asarray(pixels, float))
        z = np.atleast_1d(np.asarray(depth_m, float))
        if uv.shape[1] != 2 or z.shape != (uv.shape[0],):
            raise ValueError(f"need pixels (N, 2) and depth_m (N,), got {uv.shape} and {z.shape}")
        xy = (uv - self.K[:2, 2]) / np.diag(self.K)[:2] * z[:, None]
        cam = np.column_stack([xy, z])
        return cam @ self.T_world_camera[:3, :3].T + self.T_world_camera[:3, 3]
