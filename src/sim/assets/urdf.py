"""URDF parsing and conversion to the project's own MJCF hand (primitive geometry only).

A hand URDF (six wrist joints x, y, z, roll, pitch, yaw already added, or added here for a new hand) becomes
one MJCF model: every URDF link a body (names kept), joints with their URDF names, axes and limits, inertials
from the URDF with minimums, one position actuator per independent joint, mimic joints as equality
couplings, a site per keypoint/tip link, `wrist_site` at the hand base, `<link>_centre` per collision link,
and collision geometry as fitted primitives (src/sim/assets/fit.py). The result compiles without any mesh file.

Conventions: URDF joint origins are the child link frames; a URDF joint axis is expressed in that frame,
which is also the MJCF body frame, so axes copy over unchanged. `rpy` is roll about x, then pitch about y,
then yaw about z, all about fixed axes (R = Rz Ry Rx).
"""

from __future__ import annotations

import hashlib
import logging
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import trimesh

from src.errors import StageError
from src.sim.assets.fit import Primitive, fit_mesh, mat_to_quat, quat_to_mat
from src.sim.handmodel import Gain

log = logging.getLogger("hands")

IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])
CONVERTER_VERSION = 1  # bump when the generated MJCF changes for the same inputs


# ---------------------------------------------------------------------------------------------------- parsing


@dataclass(frozen=True)
class Pose:
    pos: np.ndarray  # (3,) m
    quat: np.ndarray  # (4,) wxyz

    @staticmethod
    def identity() -> Pose:
        return Pose(np.zeros(3), IDENTITY.copy())

    def matrix(self) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3] = quat_to_mat(self.quat)
        T[:3, 3] = self.pos
        return T


@dataclass
class UrdfGeom:
    kind: str  # box | sphere | cylinder | mesh
    pose: Pose  # in the link frame
    size: tuple[float, ...] = ()  # box full extents (URDF), sphere (r,), cylinder (r, length)
    mesh: Path | None = None
    scale: np.ndarray = field(default_factory=lambda: np.ones(3))


@dataclass
class UrdfLink:
    name: str
    mass: float | None = None
    com: Pose = field(default_factory=Pose.identity)
    inertia: np.ndarray | None = None  # (3, 3) about the COM, in the `com` frame
    collisions: list[UrdfGeom] = field(default_factory=list)
    visuals: list[UrdfGeom] = field(default_factory=list)


@dataclass
class UrdfJoint:
    name: str
    type: str  # revolute | continuous | prismatic | fixed
    parent: str
    child: str
    origin: Pose
    axis: np.ndarray  # (3,) unit, child frame
    lower: float | None = None
    upper: float | None = None
    effort: float | None = None
    mimic: tuple[str, float, float] | None = None  # (parent joint, multiplier, offset)

    @property
    def movable(self) -> bool:
        return self.type != "fixed"


@dataclass
class UrdfRobot:
    name: str
    path: Path
    links: dict[str, UrdfLink]
    joints: list[UrdfJoint]  # document order

    @property
    def root(self) -> str:
        children = {j.child for j in self.joints}
        roots = [n for n in self.links if n not in children]
        if len(roots) != 1:
            raise StageError(f"{self.path}: expected one root link, found {roots}")
        return roots[0]

    def children(self, link: str) -> list[UrdfJoint]:
        return [j for j in self.joints if j.parent == link]

    def parent_joint(self, link: str) -> UrdfJoint | None:
        return next((j for j in self.joints if j.child == link), None)

    def joint(self, name: str) -> UrdfJoint:
        for j in self.joints:
            if j.name == name:
                return j
        raise StageError(f"{self.path}: no joint '{name}'")

    def movable_joints(self) -> list[UrdfJoint]:
        """Movable joints in depth-first tree order (the MJCF qpos order)."""
        out: list[UrdfJoint] = []

        def visit(link: str) -> None:
            for j in self.children(link):
                if j.movable:
                    out.append(j)
                visit(j.child)

        visit(self.root)
        return out

    def sha256(self) -> str:
        return hashlib.sha256(self.path.read_bytes()).hexdigest()


def compose(a: Pose, b: Pose) -> Pose:
    """Pose b expressed in a's parent frame (b is given in frame a)."""
    return Pose(a.pos + quat_to_mat(a.quat) @ b.pos, quat_mul(a.quat, b.quat))


def rpy_to_quat(rpy: np.ndarray) -> np.ndarray:
    """wxyz quaternion of URDF roll-pitch-yaw (fixed axes x, y, z)."""
    r, p, y = (float(a) / 2 for a in rpy)
    qx = np.array([np.cos(r), np.sin(r), 0, 0])
    qy = np.array([np.cos(p), 0, np.sin(p), 0])
    qz = np.array([np.cos(y), 0, 0, np.sin(y)])
    return quat_mul(quat_mul(qz, qy), qx)


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )


def _floats(text: str | None, default: tuple[float, ...]) -> np.ndarray:
    return np.array([float(v) for v in text.split()], float) if text else np.array(default, float)


def _pose(el: ET.Element | None) -> Pose:
    if el is None:
        return Pose.identity()
    return Pose(_floats(el.get("xyz"), (0, 0, 0)), rpy_to_quat(_floats(el.get("rpy"), (0, 0, 0))))


def _resolve_mesh(filename: str, urdf_dir: Path) -> Path:
    """`package://pkg/x.stl` and relative names both resolve under the URDF's folder."""
    if filename.startswith("package://"):
        filename = filename[len("package://") :]
    elif filename.startswith("file://"):
        filename = filename[len("file://") :]
    return (urdf_dir / filename).resolve()


def _geom(el: ET.Element, urdf_dir: Path, where: str) -> UrdfGeom | None:
    g = el.find("geometry")
    if g is None or len(g) == 0:
        return None
    shape = g[0]
    pose = _pose(el.find("origin"))
    if shape.tag == "box":
        return UrdfGeom("box", pose, tuple(_floats(shape.get("size"), (0, 0, 0))))
    if shape.tag == "sphere":
        return UrdfGeom("sphere", pose, (float(shape.get("radius")),))
    if shape.tag == "cylinder":
        return UrdfGeom("cylinder", pose, (float(shape.get("radius")), float(shape.get("length"))))
    if shape.tag == "mesh":
        mesh = _resolve_mesh(shape.get("filename", ""), urdf_dir)
        return UrdfGeom("mesh", pose, mesh=mesh, scale=_floats(shape.get("scale"), (1, 1, 1)))
    raise StageError(f"{where}: unsupported geometry <{shape.tag}>")


def _inertia(el: ET.Element | None) -> np.ndarray | None:
    if el is None:
        return None
    v = {k: float(el.get(k, 0.0)) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")}
    return np.array([[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]], [v["ixz"], v["iyz"], v["izz"]]])


def _link(el: ET.Element, urdf_dir: Path, where: str) -> UrdfLink:
    link = UrdfLink(el.get("name"))
    inertials = el.findall("inertial")
    if len(inertials) > 1:  # not URDF; the Schunk files do it, and their first one is the plausible one
        log.warning("%s: link '%s' has %d <inertial>; the first is used", where, link.name, len(inertials))
    inertial = inertials[0] if inertials else None
    # Some vendor files put <mass> straight under <link>; that is not URDF and is ignored (as URDF readers do).
    if inertial is not None and inertial.find("mass") is not None:
        link.mass = float(inertial.find("mass").get("value"))
        link.com = _pose(inertial.find("origin"))
        link.inertia = _inertia(inertial.find("inertia"))
    for tag, out in (("collision", link.collisions), ("visual", link.visuals)):
        for g in el.findall(tag):
            geom = _geom(g, urdf_dir, f"{where} link '{link.name}'")
            if geom is not None:
                out.append(geom)
    return link


def _joint(el: ET.Element, where: str) -> UrdfJoint:
    name, kind = el.get("name"), el.get("type")
    if kind not in ("revolute", "continuous", "prismatic", "fixed"):
        raise StageError(f"{where}: joint '{name}' has type '{kind}'; hands need revolute/prismatic/fixed joints")
    axis = _floats(el.find("axis").get("xyz") if el.find("axis") is not None else None, (1, 0, 0))
    if kind != "fixed":
        if np.linalg.norm(axis) == 0:
            raise StageError(f"{where}: joint '{name}' has a zero axis")
        axis = axis / np.linalg.norm(axis)
    j = UrdfJoint(
        name, kind, el.find("parent").get("link"), el.find("child").get("link"), _pose(el.find("origin")), axis
    )
    lim = el.find("limit")
    if lim is not None and kind in ("revolute", "prismatic"):
        j.lower, j.upper = float(lim.get("lower", 0.0)), float(lim.get("upper", 0.0))
        j.effort = float(lim.get("effort")) if lim.get("effort") else None
    mim = el.find("mimic")
    if mim is not None:
        j.mimic = (mim.get("joint"), float(mim.get("multiplier", 1.0)), float(mim.get("offset", 0.0)))
    return j


def parse_urdf(path: str | Path) -> UrdfRobot:
    """Read a URDF file into plain dataclasses (mesh paths resolved, nothing loaded yet)."""
    path = Path(path)
    if not path.is_file():
        raise StageError(f"{path}: no such URDF file")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise StageError(f"{path}: not readable XML ({e})") from None
    links = {el.get("name"): _link(el, path.parent, str(path)) for el in root.findall("link")}
    joints = [_joint(el, str(path)) for el in root.findall("joint")]
    for j in joints:
        for end in (j.parent, j.child):
            if end not in links:
                raise StageError(f"{path}: joint '{j.name}' names a missing link '{end}'")
    return UrdfRobot(root.get("name", path.stem), path, links, joints)


# ------------------------------------------------------------------------------------------- collision geometry


def _mesh_in_link(g: UrdfGeom) -> trimesh.Trimesh:
    if g.mesh is None or not g.mesh.is_file():
        raise StageError(f"collision mesh {g.mesh} is missing; building needs the vendor meshes")
    mesh = trimesh.load(g.mesh, force="mesh")
    mesh.apply_scale(g.scale)
    mesh.apply_transform(g.pose.matrix())
    return mesh


def _urdf_primitive(g: UrdfGeom) -> Primitive:
    """A URDF primitive as a MuJoCo one: kept as it is (MuJoCo sizes are half-extents)."""
    if g.kind == "box":
        return Primitive("box", tuple(float(s) / 2 for s in g.size), g.pose.pos, g.pose.quat)
    if g.kind == "sphere":
        return Primitive("sphere", (float(g.size[0]),), g.pose.pos, g.pose.quat)
    return Primitive("cylinder", (float(g.size[0]), float(g.size[1]) / 2), g.pose.pos, g.pose.quat)


def link_primitives(link: UrdfLink) -> tuple[list[Primitive], np.ndarray]:
    """Collision primitives of a link and the centre of its collision geometry's box (3,), link frame.

    URDF primitives are kept; meshes are replaced by fitted primitives. The centre is that of the
    axis-aligned bounding box of the original collision geometry (meshes included), as the reference's
    contact mapping uses.
    """
    prims: list[Primitive] = []
    corners: list[np.ndarray] = []
    for g in link.collisions:
        if g.kind == "mesh":
            mesh = _mesh_in_link(g)
            prims.extend(fit_mesh(mesh))
            corners.append(trimesh.bounds.corners(mesh.bounds))
        else:
            p = _urdf_primitive(g)
            prims.append(p)
            corners.append(p.corners())
    if not corners:
        return [], np.zeros(3)
    pts = np.concatenate(corners)
    return prims, (pts.min(0) + pts.max(0)) / 2


# ------------------------------------------------------------------------------------------------ conversion


@dataclass(frozen=True)
class BuildSettings:
    """How a URDF becomes a simulation-ready MJCF; defaults are the project's, a hand yaml may override.

    Armature 0.01 kg m^2 on finger and wrist-rotation joints: finger links weigh grams (inertia ~1e-6), so a
    position servo of kp 20-80 would need a step far below 1/120 s without it (explicit stiffness is stable
    for kp dt^2 / I < ~4, i.e. I > 1.4e-3 for kp 80), and HANDS.md reports that light objects were launched
    by fingertip touches without it. 0.01 keeps a 7x margin for the stiffest finger gain.
    """

    armature_finger: float = 0.01
    armature_wrist_rot: float = 0.01
    armature_wrist_trans: float = 0.0
    damping_finger: float = 0.01  # N m s/rad, small: the servo's kv does the damping
    damping_wrist_rot: float = 0.1
    damping_wrist_trans: float = 0.5  # N s/m
    min_mass: float = 0.01  # kg, bodies that move (have a joint)
    min_inertia: float = 1e-6  # kg m^2, each principal moment of a moving body
    virtual_mass: float = 0.01  # kg, each virtual wrist link (the same for every hand)
    virtual_inertia: float = 1e-5  # kg m^2
    gravcomp: float = 1.0  # body gravity compensation; 1 = floating hands hold their pose
    friction: float = 1.0
    mimic_solref: tuple[float, float] = (0.01, 1.0)  # stiff; MuJoCo clamps the time constant at 2 timesteps
    mimic_solimp: tuple[float, float, float] = (0.95, 0.99, 0.001)


@dataclass(frozen=True)
class SideSpec:
    """Joint roles and links of one side, as listed in conf/hand/<name>.yaml."""

    side: str
    model_name: str
    wrist_link: str
    wrist_trans: tuple[str, ...]
    wrist_rot: tuple[str, ...]
    mimic: dict[str, tuple[str, float, float]]  # child -> (parent, multiplier, offset)
    keypoint_links: tuple[str, ...]
    tip_links: tuple[str, ...]
    collision_links: tuple[str, ...]
    gains: dict[str, Gain]  # finger | wrist_rot | wrist_trans


def _fmt(values) -> str:
    # Round-off below 1e-9 (a nanometre, or a quaternion component that is zero) is written as 0 so that the
    # committed MJCF does not depend on the machine's BLAS.
    return " ".join(f"{float(v) if abs(float(v)) >= 1e-9 else 0.0:.8g}" for v in np.atleast_1d(values))


def _diag_inertia(I: np.ndarray, min_moment: float) -> tuple[np.ndarray, np.ndarray]:
    """Principal moments (3,) with a floor and the triangle inequality enforced, and their frame (wxyz)."""
    I = (I + I.T) / 2
    moments, axes = np.linalg.eigh(I)
    moments = np.maximum(moments, min_moment)
    # A physical body needs each moment <= the sum of the other two; raise the two smaller ones if not.
    order = np.argsort(moments)
    a, b, c = moments[order]
    if a + b < c * (1 + 1e-6):  # the margin survives the 8 digits the MJCF is written with
        lift = (c * (1 + 1e-6) - a - b) / 2
        moments[order[0]] += lift
        moments[order[1]] += lift
    return moments, mat_to_quat(axes)


class _Writer:
    """Builds the MJCF element tree of one side; small methods, one per kind of element."""

    def __init__(self, robot: UrdfRobot, spec: SideSpec, settings: BuildSettings):
        self.robot, self.spec, self.s = robot, spec, settings
        self.groups = self._joint_groups()
        self.virtual = self._virtual_links()
        self.centres: dict[str, np.ndarray] = {}
        self.geom_count = 0
        self.fingers = 0

    def _joint_groups(self) -> dict[str, str]:
        groups = {}
        for j in self.robot.movable_joints():
            if j.name in self.spec.wrist_trans:
                groups[j.name] = "wrist_trans"
            elif j.name in self.spec.wrist_rot:
                groups[j.name] = "wrist_rot"
            else:
                groups[j.name] = "finger"
        return groups

    def _virtual_links(self) -> set[str]:
        """Links of the added wrist chain: between the root and the hand base, plus the hand base itself
        when it is a bare frame (Allegro's and DexRobot's `base_dummy*`: no geometry)."""
        wrist = set(self.spec.wrist_trans) | set(self.spec.wrist_rot)
        out = set()
        for j in self.robot.joints:
            if j.name in wrist:
                out.update((j.parent, j.child))
        if self.robot.links[self.spec.wrist_link].collisions:
            out.discard(self.spec.wrist_link)
        return out

    def range_of(self, j: UrdfJoint) -> tuple[float, float] | None:
        """Joint range; a mimic child's range is the image of its parent's (the coupling defines it)."""
        if j.name in self.spec.mimic:
            parent, mult, off = self.spec.mimic[j.name]
            pj = self.robot.joint(parent)
            ends = sorted((mult * pj.lower + off, mult * pj.upper + off))
            if j.lower is not None and (abs(ends[0] - j.lower) > 1e-3 or abs(ends[1] - j.upper) > 1e-3):
                log.info(
                    "%s: mimic joint %s range [%.4g, %.4g] replaced by its coupled range [%.4g, %.4g]",
                    self.spec.model_name,
                    j.name,
                    j.lower,
                    j.upper,
                    *ends,
                )
            return ends[0], ends[1]
        if j.type == "continuous" or j.lower is None:
            return None
        return j.lower, j.upper

    # -- bodies

    def inertial(self, body: ET.Element, link: UrdfLink, moving: bool) -> None:
        if link.name in self.virtual:
            mass, com, I = self.s.virtual_mass, Pose.identity(), np.eye(3) * self.s.virtual_inertia
        elif link.mass is None:
            if not moving:
                return  # a frame welded to its parent: massless is fine
            mass, com, I = self.s.min_mass, Pose.identity(), np.eye(3) * self.s.min_inertia
        else:
            mass, com = link.mass, link.com
            I = link.inertia if link.inertia is not None else np.zeros((3, 3))
        if moving:
            mass = max(mass, self.s.min_mass)
        if mass <= 0:
            return
        R = quat_to_mat(com.quat)
        moments, quat = _diag_inertia(R @ I @ R.T, self.s.min_inertia if moving else 1e-9)
        attrs = {"pos": _fmt(com.pos)}
        if not np.allclose(quat, IDENTITY, atol=1e-12):
            attrs["quat"] = _fmt(quat)
        ET.SubElement(body, "inertial", **attrs, mass=_fmt(mass), diaginertia=_fmt(moments))

    def joint(self, body: ET.Element, j: UrdfJoint) -> None:
        group = self.groups[j.name]
        attrs = {
            "name": j.name,
            "type": "slide" if j.type == "prismatic" else "hinge",
            "axis": _fmt(j.axis),
            "armature": _fmt(getattr(self.s, f"armature_{group}")),
            "damping": _fmt(getattr(self.s, f"damping_{group}")),
        }
        rng = self.range_of(j)
        if rng is not None:
            attrs["range"] = _fmt(rng)
        ET.SubElement(body, "joint", **attrs)

    def geoms(self, body: ET.Element, link: UrdfLink, colour: str) -> None:
        if link.name not in self.spec.collision_links:
            return
        prims, centre = link_primitives(link)
        if not prims:
            raise StageError(f"{self.robot.path}: collision link '{link.name}' has no collision geometry")
        self.centres[link.name] = centre
        for cls in ("col", "vis"):
            for i, p in enumerate(prims):
                attrs = {"class": cls, "type": p.kind, "size": _fmt(p.size), "pos": _fmt(p.pos)}
                if not np.allclose(p.quat, IDENTITY, atol=1e-9):
                    attrs["quat"] = _fmt(p.quat)
                if cls == "col":
                    attrs["name"] = f"{link.name}_col{i}"
                    self.geom_count += 1
                else:
                    attrs["rgba"] = colour
                ET.SubElement(body, "geom", **attrs)

    def sites(self, body: ET.Element, link: str) -> None:
        if link == self.spec.wrist_link:
            ET.SubElement(body, "site", name="wrist_site", **{"class": "frame"})
        if link in self.spec.keypoint_links or link in self.spec.tip_links:
            ET.SubElement(body, "site", name=f"{link}_site", **{"class": "keypoint"})
        if link in self.centres:
            ET.SubElement(body, "site", name=f"{link}_centre", pos=_fmt(self.centres[link]), **{"class": "centre"})

    def body(self, parent: ET.Element, j: UrdfJoint, colour: str) -> None:
        link = self.robot.links[j.child]
        if colour == PALETTE_PALM and j.movable and self.groups[j.name] == "finger":
            # The first finger joint on a chain starts a finger: one colour per finger in the pictures.
            colour = PALETTE[self.fingers % len(PALETTE)]
            self.fingers += 1
        attrs = {"name": link.name}
        if np.any(j.origin.pos != 0):
            attrs["pos"] = _fmt(j.origin.pos)
        if not np.allclose(j.origin.quat, IDENTITY, atol=1e-12):
            attrs["quat"] = _fmt(j.origin.quat)
        attrs["gravcomp"] = _fmt(self.s.gravcomp)
        body = ET.SubElement(parent, "body", **attrs)
        self.inertial(body, link, moving=j.movable)
        if j.movable:
            self.joint(body, j)
        self.geoms(body, link, colour)
        self.sites(body, link.name)
        for child in self.robot.children(link.name):
            self.body(body, child, colour)

    def needs_body(self, link: str) -> bool:
        return bool(self.robot.links[link].collisions) or link in (
            self.spec.wrist_link,
            *self.spec.keypoint_links,
            *self.spec.tip_links,
        )

    def worldbody(self, world: ET.Element) -> None:
        """The root link is the world; links welded to it that carry nothing are folded into their children."""
        frontier = [(self.robot.root, Pose.identity())]
        while frontier:
            link, pose = frontier.pop(0)
            for j in self.robot.children(link):
                placed = replace(j, origin=compose(pose, j.origin))
                if not j.movable and not self.needs_body(j.child):
                    frontier.append((j.child, placed.origin))
                else:
                    self.body(world, placed, PALETTE_PALM)

    # -- model-level elements

    def defaults(self, root: ET.Element) -> None:
        d = ET.SubElement(root, "default")
        ET.SubElement(d, "geom", condim="3", friction=f"{self.s.friction:g} 0.005 0.0001")
        col = ET.SubElement(d, "default", **{"class": "col"})
        ET.SubElement(col, "geom", contype="2", conaffinity="1", group="3", rgba="0.8 0.3 0.3 0.4")
        vis = ET.SubElement(d, "default", **{"class": "vis"})
        ET.SubElement(vis, "geom", contype="0", conaffinity="0", group="2", density="0")
        for cls, size, rgba in (
            ("frame", "0.006", "0 0 1 1"),
            ("keypoint", "0.004", "1 0.5 0 1"),
            ("centre", "0.003", "0 1 0 1"),
        ):
            sd = ET.SubElement(d, "default", **{"class": cls})
            ET.SubElement(sd, "site", size=size, rgba=rgba, group="4")

    def equality(self, root: ET.Element) -> None:
        if not self.spec.mimic:
            return
        eq = ET.SubElement(root, "equality")
        for child, (parent, mult, off) in self.spec.mimic.items():
            ET.SubElement(
                eq,
                "joint",
                name=f"{child}_mimic",
                joint1=child,
                joint2=parent,
                polycoef=_fmt((off, mult, 0, 0, 0)),
                solref=_fmt(self.s.mimic_solref),
                solimp=_fmt(self.s.mimic_solimp),
            )

    def actuators(self, root: ET.Element) -> None:
        act = ET.SubElement(root, "actuator")
        for j in self.robot.movable_joints():
            if j.name in self.spec.mimic:
                continue
            g = self.spec.gains[self.groups[j.name]]
            rng = self.range_of(j)
            attrs = {"name": f"{j.name}_act", "joint": j.name, "kp": _fmt(g.kp), "kv": _fmt(g.kv)}
            if rng is not None:
                attrs["ctrlrange"] = _fmt(rng)
            attrs["forcerange"] = _fmt((-g.force, g.force))
            ET.SubElement(act, "position", **attrs)


PALETTE_PALM = "0.55 0.57 0.6 1"
PALETTE = ("0.85 0.45 0.3 1", "0.3 0.6 0.85 1", "0.4 0.75 0.4 1", "0.85 0.75 0.3 1", "0.65 0.45 0.8 1", "0.5 0.8 0.8 1")


def check_spec(robot: UrdfRobot, spec: SideSpec) -> None:
    """Every name the yaml gives must exist in the URDF, and the wrist must be six joints."""
    joints = {j.name: j for j in robot.joints}
    where = f"{robot.path} ({spec.model_name})"
    for name in (*spec.wrist_trans, *spec.wrist_rot):
        if name not in joints or not joints[name].movable:
            raise StageError(f"{where}: wrist joint '{name}' is not a movable joint of the URDF")
    if len(spec.wrist_trans) != 3 or len(spec.wrist_rot) != 3:
        raise StageError(f"{where}: the wrist needs 3 translation and 3 rotation joints")
    for child, (parent, _, _) in spec.mimic.items():
        if child not in joints or parent not in joints:
            raise StageError(f"{where}: mimic '{child}' <- '{parent}' names a joint the URDF lacks")
        if parent in spec.mimic:
            raise StageError(f"{where}: mimic parent '{parent}' is itself a mimic joint")
    for kind, names in (
        ("keypoint", spec.keypoint_links),
        ("tip", spec.tip_links),
        ("collision", spec.collision_links),
        ("wrist", (spec.wrist_link,)),
    ):
        for n in names:
            if n not in robot.links:
                raise StageError(f"{where}: {kind} link '{n}' is not a link of the URDF")
    for n in spec.collision_links:
        if not robot.links[n].collisions:
            raise StageError(f"{where}: collision link '{n}' has no <collision> in the URDF")


def convert(robot: UrdfRobot, spec: SideSpec, settings: BuildSettings, header: str) -> str:
    """The MJCF text of one hand side. `header` becomes the leading comment."""
    check_spec(robot, spec)
    w = _Writer(robot, spec, settings)
    root = ET.Element("mujoco", model=spec.model_name)
    ET.SubElement(root, "compiler", angle="radian", autolimits="true")
    # The scene builder sets the options from conf/sim; these make the file simulate the same on its own.
    ET.SubElement(root, "option", timestep="0.008333333", integrator="implicitfast", cone="pyramidal")
    w.defaults(root)
    world = ET.SubElement(root, "worldbody")
    w.worldbody(world)
    w.equality(root)
    w.actuators(root)
    ET.indent(root, space="  ")
    body = ET.tostring(root, encoding="unicode")
    lines = "\n".join(f"  {ln}".rstrip() for ln in header.strip().splitlines())
    return f"<!--\n{lines}\n-->\n{body}\n"
