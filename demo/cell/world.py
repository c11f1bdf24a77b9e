"""The simulated cell: one PyBullet client with Baxter, its skin, the workcell and the camera.

    world = World(WorldConfig())
    world.add_pre_step_hook(avatar.drive)     # called before every physics step
    world.step(250)                           # 0.25 s at 1 kHz
    frame = world.camera.render(world.t)
    touch = world.skin.values()

Every physics step: pre-step hooks (the avatar drives its joints and applies hand forces),
impedance torques, ``stepSimulation``, t += dt, touch-skin schedule, tool/workpiece contacts.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Callable

import numpy as np
import pybullet as p

from .camera import CameraConfig, OverheadCamera, load_egl_plugin, quiet_native_stdout
from .controller import ControllerConfig, ImpedanceController
from .pois import PoiRegistry
from .robot import DEFAULT_URDF, Robot
from .skin import TouchSkin, TouchSkinConfig
from .workcell import WorkcellLayout, build_workcell, ready_q

TOOL_LINK = "right_tool"
TOOL_TIP_LINK = "right_tool_tip"
SCREEN_LINK = "screen"


@dataclass
class WorldConfig:
    physics_hz: float = 1000.0
    touch_period_s: float = 0.4  # per arm, the real MPR121 boards' rate
    sensing_distance_m: float = 0.005
    body_sensing_distance_m: float = 0.03  # a person's body parts other than the hands (see demo.cell.skin)
    camera_width: int = 424
    camera_height: int = 240
    use_egl: bool = False  # the pipeline camera renders with EGL (else TinyRenderer)
    load_egl: bool = False  # load the EGL plugin for the video (it then renders every camera: see
    # demo.recording.case_video.VideoConfig); World.egl_loaded says whether it is loaded
    connection_mode: str = "direct"  # "direct" (headless) or "gui" (PyBullet's window, one per process)
    # Render what never moves once per camera (same images, about half the cost: see
    # demo/cell/static_layer.py). Only used headless with TinyRenderer; False renders everything.
    static_layer: bool = True
    gravity_m_s2: float = 9.81
    self_collision: bool = True
    initial_mode: str = "stiff"
    recolour_pads: bool = True
    camera: CameraConfig = field(default_factory=CameraConfig)  # width/height/use_egl above win
    controller: ControllerConfig | None = None  # None: defaults with `initial_mode`
    layout: WorkcellLayout = field(default_factory=WorkcellLayout)
    urdf_path: str = str(DEFAULT_URDF)

    def __post_init__(self) -> None:
        if not self.physics_hz > 0:
            raise ValueError(f"WorldConfig.physics_hz must be > 0, got {self.physics_hz}")
        if self.connection_mode not in ("direct", "gui"):
            raise ValueError(f"WorldConfig.connection_mode must be 'direct' or 'gui', got {self.connection_mode!r}")


@dataclass(frozen=True)
class ToolContact:
    """The drill touching the workpiece during one physics step (deepest point)."""

    t: float
    depth_m: float  # penetration, >= 0
    position: np.ndarray  # (3,) world, on the workpiece surface
    normal_force_n: float


class World:
    """Baxter, touch skin, workcell, overhead camera and impedance control in one PyBullet client."""

    def __init__(self, config: WorldConfig | None = None):
        self.config = config or WorldConfig()
        cfg = self.config
        self.client = p.connect(p.GUI if cfg.connection_mode == "gui" else p.DIRECT)
        if self.client < 0:
            raise ConnectionError(f"p.connect failed (connection_mode={cfg.connection_mode!r}; one GUI per process)")
        try:
            self._build(cfg)
        except Exception:
            p.disconnect(self.client)
            raise
        self.reset()

    def _build(self, cfg: WorldConfig) -> None:
        cam_cfg = replace(cfg.camera, width_px=cfg.camera_width, height_px=cfg.camera_height, use_egl=cfg.use_egl)
        self.egl_loaded = bool(cfg.use_egl or cfg.load_egl)
        if self.egl_loaded:
            load_egl_plugin(self.client)  # before any body, or they would render blank
        self.dt = 1.0 / cfg.physics_hz
        p.setTimeStep(self.dt, physicsClientId=self.client)
        p.setGravity(0.0, 0.0, -cfg.gravity_m_s2, physicsClientId=self.client)
        self.robot = Robot(self.client, cfg.urdf_path, self_collision=cfg.self_collision)
        self._ready_q = ready_q(self.robot.actuated_joint_names)
        self.robot.reset_q(self._ready_q)
        self.bodies = build_workcell(self.client, cfg.layout)
        self.skin = TouchSkin(self.robot, TouchSkinConfig(cfg.touch_period_s, cfg.sensing_distance_m,
                                                          cfg.body_sensing_distance_m,
                                                          recolour_pads=cfg.recolour_pads))
        self.camera = OverheadCamera(self.client, cam_cfg, egl_loaded=cfg.use_egl)
        self.static_layer = self._make_static_layer() if self._static_layer_applies() else None
        self.camera.use_static_layer(self.static_layer)
        ctrl_cfg = cfg.controller or ControllerConfig(initial_mode=cfg.initial_mode)
        self.controller = ImpedanceController(self.robot, self.dt, ctrl_cfg)
        self._tool_link = self.robot.link_index(TOOL_LINK)
        self.pois = PoiRegistry()
        self.pois.register("tool_tip", lambda: self.robot.link_position(TOOL_TIP_LINK))
        self.pois.register("screen", lambda: self.robot.link_position(SCREEN_LINK))
        wp = cfg.layout.workpiece
        workpiece_top = np.array([wp.center[0], wp.center[1], wp.top_z])
        self.pois.register("workpiece", lambda: workpiece_top.copy())
        self._hooks: list[Callable[[World], None]] = []
        if self.egl_loaded:
            self._check_not_blank()

    # --- Gymnasium-like surface ---------------------------------------------------------------
    def reset(self) -> None:
        """Robot back to the ready pose at rest, clocks and records cleared. Bodies added by
        others (the avatar) and the pre-step hooks stay. The world itself draws nothing random:
        the noise lives in the sensors and perception, each with its own generator."""
        self.t = 0.0
        self.step_count = 0
        self.tool_contacts: list[ToolContact] = []
        self.robot.reset_q(self._ready_q)
        self.controller.mode = self.controller.config.initial_mode
        self.controller.reset(self._ready_q)
        self.skin.reset()
        self.skin.update(self.t)  # the right arm's first reading is at t = 0

    def add_pre_step_hook(self, fn: Callable[["World"], None]) -> None:
        """fn(world) runs before every physics step (drive joints, apply forces there)."""
        self._hooks.append(fn)

    def remove_pre_step_hook(self, fn: Callable[["World"], None]) -> None:
        self._hooks.remove(fn)

    def step(self, n: int = 1) -> None:
        """Advance n physics steps."""
        for _ in range(int(n)):
            for hook in self._hooks:
                hook(self)
            self.controller.apply()
            p.stepSimulation(physicsClientId=self.client)
            self.step_count += 1
            self.t = self.step_count * self.dt  # no drift from summing dt
            self.skin.update(self.t)
            self._record_tool_contact()

    def close(self) -> None:
        if self.client is not None and p.isConnected(self.client):
            with quiet_native_stdout():  # the EGL plugin says goodbye on stdout
                p.disconnect(self.client)
        self.client = None

    def __enter__(self) -> "World":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # --- helpers for scenarios and the avatar -------------------------------------------------
    def apply_external_force(self, link: int | str, force_world, point_world) -> None:
        """Push a robot link for the coming step (call it from a pre-step hook every step)."""
        self.robot.apply_external_force(link, force_world, point_world)

    @property
    def ready_q(self) -> np.ndarray:
        return self._ready_q.copy()

    # --- internals --------------------------------------------------------------------------
    def _record_tool_contact(self) -> None:
        contacts = p.getContactPoints(self.robot.body_id, self.bodies.workpiece, self._tool_link,
                                      physicsClientId=self.client)
        if not contacts:
            return
        deepest = min(contacts, key=lambda c: c[8])
        self.tool_contacts.append(ToolContact(
            t=self.t, depth_m=max(0.0, -deepest[8]), position=np.array(deepest[6]),
            normal_force_n=float(sum(c[9] for c in contacts))))

    def _static_layer_applies(self) -> bool:
        # a GUI window would show the hidden shapes blink; the EGL plugin renders every camera
        return self.config.static_layer and self.config.connection_mode == "direct" and not self.egl_loaded

    def _make_static_layer(self):
        from .static_layer import StaticLayer

        robot = self.robot
        pads = {int(link) for link in self.skin.link_indices}  # recoloured when touched
        held = [(b, -1) for b in (self.bodies.floor, self.bodies.table, self.bodies.workpiece)]
        shaped = {d[1] for d in p.getVisualShapeData(robot.body_id, physicsClientId=self.client)}
        held += [(robot.body_id, link) for link in robot.links_fixed_to_base()
                 if link in shaped and link not in pads]
        return StaticLayer(self.client, held)

    def _check_not_blank(self) -> None:
        if self.camera.config.use_egl:
            frame = self.camera.render(0.0)
        else:  # the pipeline camera stays on TinyRenderer: check EGL with a throwaway camera
            with quiet_native_stdout():
                frame = OverheadCamera(self.client, replace(self.camera.config, use_egl=True),
                                       egl_loaded=True).render(0.0)
        if not np.any(frame.seg_body == self.robot.body_id):
            raise RuntimeError("EGL renderer loaded but renders a blank scene (robot not in view)")
