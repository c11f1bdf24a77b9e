"""Write ``urdf/baxter.urdf``: Baxter with primitive shapes, 46 touch pads and a drill.

The numbers (joint origins, axes, limits, efforts, masses, inertias, shape sizes) come from the
reference file ``baxter_kinematics.json`` (extracted from Rethink Robotics' ``baxter_common``,
BSD-3-Clause). Run it again whenever that file or the choices below change::

    python urdf/generate_baxter.py --kinematics PATH/baxter_kinematics.json --out urdf/baxter.urdf

Choices made here (the reference leaves them open):

- Shapes: the JSON's ``collision_hint_inferred`` primitives (sized from the real meshes) are
  used for both collision and visual; the hand keeps the source's r = 0.04 cylinder. The
  source's ``*_visual`` helper links only carry r = 0.06 tubes coaxial with the roll axes; the
  roll links' own (larger) tubes cover them, so the helpers are left out.
- The head is its pan drum and screen bezel; the source's two r = 0.22 head spheres would
  swallow the screen and the neck and are left out.
- The arm mount has no shape in the source. The real recording puts two pads on it, 6 cm to
  either side of the arm axis, so each mount gets a shoulder block and the torso body is narrowed
  to y = +-0.16 m to leave those faces free (the reference's torso boxes are mesh bounds).
- Sensor / UI frames (itb buttons, hand cameras, range finder, accelerometer, sonar ring) are
  left out: every extra link costs simulation time.
- The gripper fingers are fixed (the issue models the electric gripper as fixed links), opened
  to clasp the drill's 5 cm handle. The source's finger inertias (0.01 kg m^2 for 20 g) are
  placeholders; box inertias are used instead.
- All joint damping is 0 in the file (the controller owns damping), unlike the source's 0.7.
- Touch pads: thin links (1e-4 kg, i.e. negligible) on fixed joints, their frame on the link
  surface with z along the outward normal, named ``<side>_<link>_<k>_sensor`` with the index k
  of the real recording (right arm 0-20, left arm 21-41, right mount 42-43, left mount 44-45).
  3 x 3 cm x 2 mm, except 2 x 2 cm on the hand and the lower shoulder where a bigger one would
  sink into a neighbouring shape. Placement follows the paper (4 pads a quarter turn apart on
  the big roll links, 2 on opposite sides of the others); which pad is which follows the
  recording. At the arm pose that best fits the recording, the shoulder, lower elbow, lower
  forearm and hand pads land within 2-5 cm of the recorded positions, the upper elbow,
  upper forearm and wrist ones within 5-14 cm (the recording's rings are not exactly 90 degrees).
- Drill (right gripper only): handle between the fingers, motor body, chuck and bit along the
  gripper's z; ``right_tool_tip`` is the bit's end.
"""
from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from xml.dom import minidom
import xml.etree.ElementTree as ET

HALF_PI = math.pi / 2
SIDES = ("right", "left")
# Link chain after the mount, with the joint that leads to each link.
ARM_CHAIN = (
    ("s0", "upper_shoulder"), ("s1", "lower_shoulder"), ("e0", "upper_elbow"),
    ("e1", "lower_elbow"), ("w0", "upper_forearm"), ("w1", "lower_forearm"), ("w2", "wrist"),
)
PAD_SIZE_M = (0.03, 0.03, 0.002)  # square pad, 2 mm thick
SMALL_PAD_SIDE_M = 0.02  # where a 3 cm pad does not fit (hand, lower shoulder)
# Pad angles about the roll links' z (0 = link +x). The recording shows opposite pairs: on the
# upper shoulder along the s1 axis (first on -y), on the upper elbow and forearm (k, k + 1) and
# (k + 2, k + 3), on the wrist (k, k + 3) and (k + 1, k + 2); here the two pairs of a 4-pad link
# are a quarter turn apart (the paper's layout). Signs were chosen by fitting the recording's
# positions (best-fit arm pose) where both arms agreed. Both arms use the same link-frame
# layout, as Baxter's two arms have identical link frames.
ROLL_PAD_ANGLES_DEG = {
    "upper_shoulder": (-90.0, 90.0),
    "upper_elbow": (0.0, 180.0, 90.0, -90.0),
    "upper_forearm": (0.0, 180.0, 90.0, -90.0),
    "wrist": (0.0, -90.0, 90.0, 180.0),
}
PAD_MASS_KG = 1e-4
FRAME_MASS_KG = 1e-4
FINGER_OPENING_M = 0.016  # finger travel (source range 0 .. 0.020833) that clasps a 5 cm handle
TORSO_HALF_WIDTH_M = 0.16
MOUNT_BLOCK_SIZE_M = (0.16, 0.12, 0.12)  # shoulder block in the mount frame (x along the arm)
MOUNT_BLOCK_CENTER_Z_M = -0.05

MATERIALS = {
    "red": (0.70, 0.08, 0.08, 1.0),
    "dark": (0.18, 0.18, 0.20, 1.0),
    "black": (0.05, 0.05, 0.05, 1.0),
    "silver": (0.70, 0.70, 0.72, 1.0),
    "screen": (0.85, 0.55, 0.25, 1.0),
    "pad": (0.10, 0.30, 0.85, 1.0),
    "tool_body": (0.95, 0.75, 0.10, 1.0),
}
ROLL_LINK_COLOUR = "red"
PITCH_LINK_COLOUR = "dark"


@dataclass
class Shape:
    kind: str  # "box" | "cylinder" | "sphere"
    dims: tuple[float, ...]  # box: size xyz; cylinder: (radius, length); sphere: (radius,)
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    material: str = "dark"
    collide: bool = True


@dataclass
class Link:
    name: str
    mass: float = FRAME_MASS_KG
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: tuple[float, ...] = (1e-8, 0.0, 0.0, 1e-8, 0.0, 1e-8)  # ixx ixy ixz iyy iyz izz
    shapes: list[Shape] = field(default_factory=list)


@dataclass
class Joint:
    name: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    kind: str = "fixed"
    limit: dict | None = None  # lower, upper, effort, velocity


# ----------------------------------------------------------------------------- reading the JSON


def load_kinematics(path: Path) -> dict:
    if not path.is_file():
        raise FileNotFoundError(f"Baxter kinematics file not found: {path}")
    data = json.loads(path.read_text())
    for key in ("links", "joints", "placement"):
        if key not in data:
            raise ValueError(f"{path}: missing top-level field '{key}'")
    return data


def _joint(data: dict, name: str) -> dict:
    for joint in data["joints"]:
        if joint["name"] == name:
            return joint
    raise ValueError(f"baxter_kinematics.json: no joint named '{name}'")


def _link(data: dict, name: str) -> dict:
    try:
        return data["links"][name]
    except KeyError:
        raise ValueError(f"baxter_kinematics.json: no link named '{name}'") from None


def _inertial(src: dict) -> dict:
    # Only the gripper base has a rotated inertial frame, and its tensor is ~1e-8 kg m^2: the
    # rotation is irrelevant there, so every tensor is written in the link axes.
    i = src["inertia"]
    return {
        "mass": float(src["mass"]),
        "com": tuple(src["inertial_origin_xyz"]),
        "inertia": (i["ixx"], i["ixy"], i["ixz"], i["iyy"], i["iyz"], i["izz"]),
    }


_AXIS_RPY = {"z": (0.0, 0.0, 0.0), "y": (HALF_PI, 0.0, 0.0), "x": (0.0, HALF_PI, 0.0)}


def _hint_shapes(src: dict, material: str) -> list[Shape]:
    shapes = []
    for hint in src.get("collision_hint_inferred", []):
        center = tuple(float(c) for c in hint["center"])
        if hint["shape"] == "cylinder":
            shapes.append(Shape("cylinder", (hint["radius"], hint["length"]), center,
                                _AXIS_RPY[hint["axis_in_link_frame"]], material))
        elif hint["shape"] == "box":
            shapes.append(Shape("box", tuple(hint["size"]), center, material=material))
        else:
            raise ValueError(f"unsupported hint shape '{hint['shape']}' on {src['name']}")
    return shapes


def _box_inertia(mass: float, size: tuple[float, float, float]) -> tuple[float, ...]:
    x, y, z = size
    return (mass * (y * y + z * z) / 12, 0.0, 0.0, mass * (x * x + z * z) / 12, 0.0,
            mass * (x * x + y * y) / 12)


# ----------------------------------------------------------------------------- touch pads


@dataclass(frozen=True)
class PadSite:
    """Where a pad sits on its link: on a tube around the link z axis, or on an end face."""

    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]  # pad frame: z = outward normal
    size: tuple[float, float, float] = PAD_SIZE_M


def _radial(radius: float, z: float, angle: float) -> PadSite:
    # Rz(angle) * Ry(pi/2) turns the pad's z into the radial direction at `angle`.
    return PadSite((radius * math.cos(angle), radius * math.sin(angle), z), (0.0, HALF_PI, angle))


def _end_cap(half_length: float, sign: float) -> PadSite:
    return PadSite((0.0, 0.0, sign * half_length), (0.0, 0.0, 0.0) if sign > 0 else (math.pi, 0.0, 0.0))


def pad_sites(data: dict, side: str) -> dict[str, list[PadSite]]:
    """Pad sites per link, in the order of the real recording's indices."""

    def hint(link: str, i: int = 0) -> dict:
        return _link(data, f"{side}_{link}")["collision_hint_inferred"][i]

    def around(link: str, z: float | None = None) -> list[PadSite]:
        h = hint(link)
        zc = h["center"][2] if z is None else z
        return [_radial(h["radius"], zc, math.radians(a)) for a in ROLL_PAD_ANGLES_DEG[link]]

    def caps(link: str) -> list[PadSite]:
        # First pad on the -z face: fitting the recording puts it there on both arms.
        half = hint(link)["length"] / 2
        return [_end_cap(half, -1.0), _end_cap(half, +1.0)]

    # The s1 housing sits inside the upper shoulder's fork (a cylinder as long as the housing
    # and wider). The recording has these two pads ~7 cm out along the stub toward e0, facing
    # along the s1 axis; here they go on the stub's faces just clear of the fork, 2 cm pads
    # to fit between the fork and the upper-elbow tube.
    fork, stub = hint("upper_shoulder", 1), hint("lower_shoulder", 1)
    if fork["axis_in_link_frame"] != "y" or stub["axis_in_link_frame"] != "x":
        raise ValueError("expected the upper-shoulder fork along y and the lower-shoulder stub along x")
    side_m = SMALL_PAD_SIDE_M
    stub_x = fork["radius"] + side_m / 2
    small = (side_m, side_m, PAD_SIZE_M[2])
    lower_shoulder = [PadSite((stub_x, 0.0, -stub["radius"]), (math.pi, 0.0, 0.0), small),
                      PadSite((stub_x, 0.0, +stub["radius"]), (0.0, 0.0, 0.0), small)]

    sites = {
        # 13 cm above the s0 origin, on the sides facing along the s1 axis (recording).
        "upper_shoulder": around("upper_shoulder", z=0.13),
        "lower_shoulder": lower_shoulder,
        "upper_elbow": around("upper_elbow"),
        "lower_elbow": caps("lower_elbow"),
        "upper_forearm": around("upper_forearm"),
        "lower_forearm": caps("lower_forearm"),
        "wrist": around("wrist"),
    }
    # Hand pad: on the gripper body's face along hand +x, in the strip beyond the wrist's
    # cylinder (which reaches 2.5 cm past the hand frame); that strip fits a 2 cm pad.
    gb = _link(data, f"{side}_gripper_base")["collision_hint_inferred"][0]
    gb_offset = _joint(data, f"{side}_gripper_base")["origin_xyz"][2]
    x_face = gb["center"][0] + gb["size"][0] / 2
    top_z = gb_offset + gb["center"][2] + gb["size"][2] / 2
    sites["hand"] = [PadSite((x_face, 0.0, top_z - side_m / 2), (0.0, HALF_PI, 0.0), small)]
    # Mount pads: on the shoulder block's faces 6 cm either side of the arm axis, 1 cm below
    # the mount frame (recording), first on -y like the other links' first pads.
    half_y = MOUNT_BLOCK_SIZE_M[1] / 2
    sites["arm_mount"] = [_radial(half_y, -0.01, a) for a in (-HALF_PI, HALF_PI)]
    return sites


PAD_ORDER = ("upper_shoulder", "lower_shoulder", "upper_elbow", "lower_elbow", "upper_forearm",
             "lower_forearm", "wrist", "hand")
PAD_INDEX_START = {"right": 0, "left": 21}
MOUNT_INDEX_START = {"right": 42, "left": 44}


def pad_links(data: dict, side: str) -> tuple[list[Link], list[Joint]]:
    links, joints = [], []
    sites = pad_sites(data, side)
    named: list[tuple[str, int, PadSite]] = []
    k = PAD_INDEX_START[side]
    for link in PAD_ORDER:
        for site in sites[link]:
            named.append((link, k, site))
            k += 1
    for k, site in enumerate(sites["arm_mount"], start=MOUNT_INDEX_START[side]):
        named.append(("arm_mount", k, site))
    for link, k, site in named:
        name = f"{side}_{link}_{k}_sensor"
        pad = Shape("box", site.size, (0.0, 0.0, site.size[2] / 2), material="pad")
        links.append(Link(name, PAD_MASS_KG, shapes=[pad]))
        joints.append(Joint(f"{name}_fixed", f"{side}_{link}", name, site.xyz, site.rpy))
    return links, joints


# ----------------------------------------------------------------------------- robot parts


def body_links(data: dict) -> tuple[list[Link], list[Joint]]:
    torso_src = _link(data, "torso")
    body, shoulders, neck = torso_src["collision_hint_inferred"]
    narrowed = (body["size"][0], 2 * TORSO_HALF_WIDTH_M, body["size"][2])
    torso = Link("torso", **_inertial(torso_src), shapes=[
        Shape("box", narrowed, tuple(body["center"]), material="dark"),
        Shape("box", tuple(neck["size"]), tuple(neck["center"]), material="dark"),
    ])
    ped_src = _link(data, "pedestal")
    ped_shapes = _hint_shapes(ped_src, "black")
    # Keep the pedestal's foot exactly at the floor (z = -0.924 in base) so it never touches it.
    foot = ped_shapes[1]
    top = foot.xyz[2] + foot.dims[2] / 2
    floor_z = -round(data["placement"]["base_origin_height_above_floor_from_pedestal_mesh"], 3)
    ped_shapes[1] = Shape("box", (foot.dims[0], foot.dims[1], top - floor_z),
                          (foot.xyz[0], foot.xyz[1], (top + floor_z) / 2), material="black")
    pedestal = Link("pedestal", **_inertial(ped_src), shapes=ped_shapes)
    head = Link("head", **_inertial(_link(data, "head")),
                shapes=_hint_shapes(_link(data, "head"), "dark"))
    screen_src = _link(data, "screen")
    bezel = screen_src["collision_hint_inferred"][0]
    disp = data["placement"]["head"]["display_visual_box_size"]
    display_offset = _joint(data, "display_joint")["origin_xyz"]
    front_z = bezel["center"][2] + bezel["size"][2] / 2
    screen = Link("screen", **_inertial(screen_src), shapes=[
        Shape("box", tuple(bezel["size"]), tuple(bezel["center"]), material="black"),
        # The LCD is drawn flat on the bezel's front face (visual only).
        Shape("box", tuple(disp), (display_offset[0], display_offset[1], front_z + 0.0005),
              material="screen", collide=False),
    ])
    links = [Link("base"), torso, pedestal, head, screen]
    joints = [_structural(data, "torso_t0"), _structural(data, "pedestal_fixed"),
              _actuated(data, "head_pan"), _structural(data, "head_nod")]
    return links, joints


def _structural(data: dict, name: str) -> Joint:
    j = _joint(data, name)
    return Joint(name, j["parent"], j["child"], tuple(j["origin_xyz"]), tuple(j["origin_rpy"]))


def _actuated(data: dict, name: str) -> Joint:
    j = _joint(data, name)
    if j["type"] != "revolute" or tuple(j["axis"]) != (0.0, 0.0, 1.0):
        raise ValueError(f"baxter_kinematics.json: joint '{name}' expected revolute about z")
    return Joint(name, j["parent"], j["child"], tuple(j["origin_xyz"]), tuple(j["origin_rpy"]),
                 "revolute", dict(j["limit"]))


def arm_links(data: dict, side: str) -> tuple[list[Link], list[Joint]]:
    mount_block = Shape("box", MOUNT_BLOCK_SIZE_M, (0.0, 0.0, MOUNT_BLOCK_CENTER_Z_M), material="dark")
    links = [Link(f"{side}_arm_mount", shapes=[mount_block])]
    joints = [_structural(data, f"{side}_torso_arm_mount")]
    for joint_suffix, link_suffix in ARM_CHAIN:
        name = f"{side}_{link_suffix}"
        src = _link(data, name)
        colour = PITCH_LINK_COLOUR if link_suffix.startswith("lower") else ROLL_LINK_COLOUR
        links.append(Link(name, **_inertial(src), shapes=_hint_shapes(src, colour)))
        joints.append(_actuated(data, f"{side}_{joint_suffix}"))
    hand_src = _link(data, f"{side}_hand")
    hand_shapes = [Shape("cylinder", (c["radius"], c["length"]), tuple(c["origin_xyz"]),
                         tuple(c["origin_rpy"]), "black") for c in hand_src["collision"]]
    links.append(Link(f"{side}_hand", **_inertial(hand_src), shapes=hand_shapes))
    joints.append(_structural(data, f"{side}_hand"))
    gb_src = _link(data, f"{side}_gripper_base")
    links.append(Link(f"{side}_gripper_base", **_inertial(gb_src),
                      shapes=_hint_shapes(gb_src, "black")))
    joints.append(_structural(data, f"{side}_gripper_base"))
    links.append(Link(f"{side}_gripper"))  # the endpoint frame, between the finger tips
    joints.append(_structural(data, f"{side}_endpoint"))
    finger_links, finger_joints = _fingers(data, side)
    return links + finger_links, joints + finger_joints


def _fingers(data: dict, side: str) -> tuple[list[Link], list[Joint]]:
    prefix = side[0]
    links, joints = [], []
    for finger, opening in (("l", +FINGER_OPENING_M), ("r", -FINGER_OPENING_M)):
        fname = f"{prefix}_gripper_{finger}_finger"
        src = _link(data, fname)
        j = _joint(data, f"{fname}_joint")
        shapes = [Shape("box", tuple(c["size"]), tuple(c["origin_xyz"]), tuple(c["origin_rpy"]),
                        "silver") for c in src["collision"]]
        main = src["collision"][0]["size"]
        links.append(Link(fname, src["mass"], inertia=_box_inertia(src["mass"], tuple(main)),
                          shapes=shapes))
        # Prismatic along y, frozen at the holding opening.
        x, y, z = j["origin_xyz"]
        joints.append(Joint(f"{fname}_joint", j["parent"], fname, (x, y + opening, z),
                            tuple(j["origin_rpy"])))
        tname = f"{fname}_tip"
        tsrc = _link(data, tname)
        tj = _joint(data, f"{tname}_joint")
        tshapes = []
        for c in tsrc["collision"]:
            dims = tuple(c["size"]) if c["type"] == "box" else (c["radius"], c["length"])
            tshapes.append(Shape(c["type"], dims, tuple(c["origin_xyz"]), tuple(c["origin_rpy"]), "silver"))
        links.append(Link(tname, tsrc["mass"], inertia=_box_inertia(tsrc["mass"], (0.016, 0.016, 0.037)),
                          shapes=tshapes))
        joints.append(Joint(f"{tname}_joint", fname, tname, tuple(tj["origin_xyz"]), tuple(tj["origin_rpy"])))
    return links, joints


# ----------------------------------------------------------------------------- the drill


@dataclass(frozen=True)
class DrillPart:
    name: str
    shape: Shape
    mass: float


DRILL_TIP_Z_M = 0.18  # bit end, along the gripper z beyond the endpoint frame


def drill_parts() -> list[DrillPart]:
    """Handle between the fingers, motor body, chuck and bit; ~1.3 kg like a cordless drill."""
    return [
        DrillPart("handle", Shape("box", (0.035, 0.05, 0.09), (0.0, 0.0, -0.045), material="black"), 0.25),
        DrillPart("body", Shape("box", (0.07, 0.065, 0.09), (0.0, 0.0, 0.045), material="tool_body"), 0.90),
        DrillPart("chuck", Shape("cylinder", (0.016, 0.04), (0.0, 0.0, 0.11), material="black"), 0.15),
        DrillPart("bit", Shape("cylinder", (0.004, 0.05), (0.0, 0.0, 0.155), material="silver"), 0.02),
    ]


def _part_inertia(part: DrillPart) -> tuple[float, float, float]:
    s, m = part.shape, part.mass
    if s.kind == "box":
        ixx, _, _, iyy, _, izz = _box_inertia(m, s.dims)
        return (ixx, iyy, izz)
    r, length = s.dims
    side = m * (3 * r * r + length * length) / 12
    return (side, side, m * r * r / 2)


def drill_links(side: str = "right") -> tuple[list[Link], list[Joint]]:
    parts = drill_parts()
    mass = sum(p.mass for p in parts)
    com_z = sum(p.mass * p.shape.xyz[2] for p in parts) / mass
    ixx = iyy = izz = 0.0
    for p in parts:  # parallel-axis sum about the combined centre of mass (parts are on the z axis)
        px, py, pz = _part_inertia(p)
        d = p.shape.xyz[2] - com_z
        ixx += px + p.mass * d * d
        iyy += py + p.mass * d * d
        izz += pz
    tool = Link(f"{side}_tool", mass, (0.0, 0.0, com_z), (ixx, 0.0, 0.0, iyy, 0.0, izz),
                [p.shape for p in parts])
    tip = Link(f"{side}_tool_tip")
    joints = [Joint(f"{side}_tool_fixed", f"{side}_gripper", tool.name, (0, 0, 0), (0, 0, 0)),
              Joint(f"{side}_tool_tip_fixed", tool.name, tip.name, (0, 0, DRILL_TIP_Z_M), (0, 0, 0))]
    return [tool, tip], joints


# ----------------------------------------------------------------------------- XML


def _fmt(values) -> str:
    return " ".join(f"{v:.6g}" for v in values)


def _geometry(parent: ET.Element, shape: Shape) -> None:
    geom = ET.SubElement(parent, "geometry")
    if shape.kind == "box":
        ET.SubElement(geom, "box", size=_fmt(shape.dims))
    elif shape.kind == "cylinder":
        ET.SubElement(geom, "cylinder", radius=f"{shape.dims[0]:.6g}", length=f"{shape.dims[1]:.6g}")
    elif shape.kind == "sphere":
        ET.SubElement(geom, "sphere", radius=f"{shape.dims[0]:.6g}")
    else:
        raise ValueError(f"unknown shape kind '{shape.kind}'")


def build_xml(links: list[Link], joints: list[Joint]) -> ET.Element:
    robot = ET.Element("robot", name="baxter")
    for name, rgba in MATERIALS.items():
        mat = ET.SubElement(robot, "material", name=name)
        ET.SubElement(mat, "color", rgba=_fmt(rgba))
    for link in links:
        el = ET.SubElement(robot, "link", name=link.name)
        inertial = ET.SubElement(el, "inertial")
        ET.SubElement(inertial, "origin", xyz=_fmt(link.com), rpy="0 0 0")
        ET.SubElement(inertial, "mass", value=f"{link.mass:.6g}")
        ixx, ixy, ixz, iyy, iyz, izz = link.inertia
        ET.SubElement(inertial, "inertia", ixx=f"{ixx:.6g}", ixy=f"{ixy:.6g}", ixz=f"{ixz:.6g}",
                      iyy=f"{iyy:.6g}", iyz=f"{iyz:.6g}", izz=f"{izz:.6g}")
        for shape in link.shapes:
            vis = ET.SubElement(el, "visual")
            ET.SubElement(vis, "origin", xyz=_fmt(shape.xyz), rpy=_fmt(shape.rpy))
            _geometry(vis, shape)
            ET.SubElement(vis, "material", name=shape.material)
            if shape.collide:
                col = ET.SubElement(el, "collision")
                ET.SubElement(col, "origin", xyz=_fmt(shape.xyz), rpy=_fmt(shape.rpy))
                _geometry(col, shape)
    for joint in joints:
        el = ET.SubElement(robot, "joint", name=joint.name, type=joint.kind)
        ET.SubElement(el, "parent", link=joint.parent)
        ET.SubElement(el, "child", link=joint.child)
        ET.SubElement(el, "origin", xyz=_fmt(joint.xyz), rpy=_fmt(joint.rpy))
        if joint.kind == "revolute":
            ET.SubElement(el, "axis", xyz="0 0 1")
            lim = joint.limit
            ET.SubElement(el, "limit", lower=f"{lim['lower']:.6g}", upper=f"{lim['upper']:.6g}",
                          effort=f"{lim['effort']:.6g}", velocity=f"{lim['velocity']:.6g}")
            ET.SubElement(el, "dynamics", damping="0", friction="0")
    return robot


def build_robot(data: dict, with_drill: bool = True) -> tuple[list[Link], list[Joint]]:
    links, joints = body_links(data)
    for side in SIDES:
        arm_l, arm_j = arm_links(data, side)
        pad_l, pad_j = pad_links(data, side)
        links += arm_l + pad_l
        joints += arm_j + pad_j
    if with_drill:
        tool_l, tool_j = drill_links("right")
        links += tool_l
        joints += tool_j
    names = {link.name for link in links}
    for joint in joints:
        if joint.parent not in names or joint.child not in names:
            raise ValueError(f"joint '{joint.name}' refers to a missing link")
    return links, joints


def write_urdf(data: dict, out: Path, with_drill: bool = True) -> None:
    links, joints = build_robot(data, with_drill)
    root = build_xml(links, joints)
    header = ("Generated by urdf/generate_baxter.py from baxter_kinematics.json (Rethink Robotics "
              "baxter_common, BSD-3-Clause). Do not edit by hand.")
    text = minidom.parseString(ET.tostring(root)).toprettyxml(indent="  ")
    text = text.replace('<?xml version="1.0" ?>', f'<?xml version="1.0" ?>\n<!-- {header} -->', 1)
    out.write_text(text)


def default_kinematics_path() -> Path:
    # Repository checked out next to the project's shared reference folder.
    return Path(__file__).resolve().parents[2] / "shared" / "reference" / "baxter_kinematics.json"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--kinematics", type=Path, default=default_kinematics_path())
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "baxter.urdf")
    parser.add_argument("--no-drill", action="store_true", help="leave the right gripper empty")
    args = parser.parse_args(argv)
    write_urdf(load_kinematics(args.kinematics), args.out, with_drill=not args.no_drill)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
