"""Compose one simulation scene: a left hand, a right hand, a floor, a support box and an optional object.

Built with MuJoCo's `MjSpec`, so every name stays addressable: the left hand is attached with the prefix
`left/`, the right with `right/`, the object with `object/` (`left/<joint>`, `object/bottom`,
`object/hinge`, `object/root`). The spec is returned uncompiled so the environment can still add sensors.

The robot wrist joints are in world coordinates (their zero is the world origin), so hands are attached
at the origin; the object is attached at `scene.object_pos` (its free joint's initial position).

Collision bits (project-wide): 1 object, 2 hands, 4 floor and support. Hand geoms always collide with the
object. `collision.hand_self` and `collision.hand_hand` add contacts inside a hand and between the hands
with scene-internal bits (8/16 per hand for self contact, 32/64 across hands), plus <exclude> pairs for
links at most two joints apart (adjacent links, palm and proximal phalanges); `collision.hand_world` adds
the floor and the support (all three on: the reference's scene).

The hands' position servos get the hand config's gains (`hand.gains.<group>`: kp, kv, force limit), so an
override reaches the physics; the built MJCF holds the same values by default. Every hand DoF gets
`scene.hand_armature` and `scene.hand_damping` (the reference's simulator ignores the
URDF's dynamics and sets 0.1 and 1.0); null keeps the hand model's own.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from src.errors import StageError
from src.sim.handmodel import Gain, HandModel, SideModel
from src.sim.settings import CONES, INTEGRATORS, SOLVERS, SimSettings

OBJECT = 1
HAND = 2
WORLD = 4
SELF_BIT = {"left": 8, "right": 16}
CROSS_BIT = {"left": (32, 64), "right": (64, 32)}  # (what this hand is, what it collides with)


@dataclass
class Scene:
    """An uncompiled two-hand scene and the names needed to address its parts."""

    spec: mujoco.MjSpec
    hand: HandModel
    options: SimSettings
    has_object: bool

    @staticmethod
    def prefix(part: str) -> str:
        """'left' -> 'left/', 'right' -> 'right/', 'object' -> 'object/'."""
        return f"{part}/"

    def name(self, part: str, name: str) -> str:
        return f"{part}/{name}"

    def joints(self, side: str) -> list[str]:
        """(J,) prefixed joint names of a side, in qpos order."""
        return [self.name(side, j) for j in self.hand.side(side).joints]

    def actuators(self, side: str) -> list[str]:
        """(A,) prefixed actuator names of a side, in action order."""
        return [self.name(side, a) for a in self.hand.side(side).actuators]

    def compile(self) -> mujoco.MjModel:
        try:
            return self.spec.compile()
        except ValueError as e:
            raise StageError(f"the {self.hand.name} scene does not compile: {e}") from None


def _set_options(spec: mujoco.MjSpec, o: SimSettings) -> None:
    for key, table in (("integrator", INTEGRATORS), ("solver", SOLVERS), ("cone", CONES)):
        if getattr(o, key) not in table:
            raise StageError(f"sim.{key} '{getattr(o, key)}' is not one of {', '.join(table)}")
    spec.option.timestep = o.timestep
    spec.option.integrator = getattr(mujoco.mjtIntegrator, INTEGRATORS[o.integrator])
    spec.option.solver = getattr(mujoco.mjtSolver, SOLVERS[o.solver])
    spec.option.cone = getattr(mujoco.mjtCone, CONES[o.cone])
    spec.option.iterations = o.iterations
    spec.option.ls_iterations = o.ls_iterations


def _add_world(spec: mujoco.MjSpec, o: SimSettings, obj: str | None) -> None:
    world = spec.worldbody
    if o.scene.floor:
        world.add_geom(
            name="floor",
            type=mujoco.mjtGeom.mjGEOM_PLANE,
            size=[0, 0, 0.05],
            contype=WORLD,
            conaffinity=OBJECT,
            rgba=[0.82, 0.82, 0.8, 1],
        )
    sup = o.scene.support
    if sup.enabled:
        sx, sy, sz = sup.size_for(obj)
        world.add_geom(
            name="support",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[sx / 2, sy / 2, sz / 2],
            pos=[sup.xy[0], sup.xy[1], sup.top - sz / 2],
            contype=WORLD,
            conaffinity=OBJECT,
            friction=[sup.friction, 0.005, 0.0001],
            rgba=[0.55, 0.42, 0.3, 1],
        )
    world.add_light(pos=[0, -0.6, 2.2], dir=[0, 0.4, -1], diffuse=[0.7, 0.7, 0.7])


def _load_child(path: Path, parent: mujoco.MjSpec) -> mujoco.MjSpec:
    """A part's spec with the scene's options copied in: the part's own <option> would only raise
    attach-conflict warnings (the parent's options win anyway)."""
    try:
        child = mujoco.MjSpec.from_file(str(path))
    except ValueError as e:
        raise StageError(f"{path}: does not load: {e}") from None
    for key in ("timestep", "integrator", "solver", "cone", "iterations", "ls_iterations", "gravity"):
        setattr(child.option, key, getattr(parent.option, key))
    return child


def _collision_bits(side: str, o: SimSettings) -> tuple[int, int]:
    contype, conaffinity = HAND, OBJECT
    if o.collision.hand_world:
        conaffinity |= WORLD
    if o.collision.hand_self:
        contype |= SELF_BIT[side]
        conaffinity |= SELF_BIT[side]
    if o.collision.hand_hand:
        is_bit, hits_bit = CROSS_BIT[side]
        contype |= is_bit
        conaffinity |= hits_bit
    return contype, conaffinity


def _joint_distance_pairs(spec: mujoco.MjSpec, bodies: list[str], max_joints: int = 2) -> list[tuple[str, str]]:
    """Pairs of `bodies` at most `max_joints` moving joints apart along the tree (self-contact excludes)."""

    def chain(name: str) -> list[tuple[str, int]]:
        out, b, joints = [], spec.body(name), 0
        while b is not None and b.name != "world":
            out.append((b.name, joints))
            joints += len(b.joints)
            b = b.parent
        return out

    paths = {b: dict(chain(b)) for b in bodies}
    pairs = []
    for i, a in enumerate(bodies):
        for b in bodies[i + 1 :]:
            common = [n for n in paths[a] if n in paths[b]]
            if common:
                n = common[0]  # the lowest common ancestor
                if paths[a][n] + paths[b][n] <= max_joints:
                    pairs.append((a, b))
    return pairs


def _set_damping(joint: mujoco.MjsJoint, damping: float) -> None:
    """Linear joint damping (MuJoCo 4.2's spec holds polynomial coefficients: the others become 0)."""
    current = np.atleast_1d(np.asarray(joint.damping, dtype=np.float64))
    joint.damping = np.r_[damping, np.zeros(current.size - 1)] if current.size > 1 else damping


def _set_gains(spec: mujoco.MjSpec, side: SideModel, gains: dict[str, Gain], prefix: str) -> None:
    """The hand config's servo gains (`hand.gains.<group>`) on the side's position actuators: what the
    built model holds by default, and an override of them reaches the physics."""
    for name, group in zip(side.actuators, side.groups, strict=True):
        act, g = spec.actuator(prefix + name), gains[group]
        act.gainprm[0] = g.kp
        act.biasprm[1], act.biasprm[2] = -g.kp, -g.kv
        act.forcerange = [-g.force, g.force]
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE


def _attach_hand(spec: mujoco.MjSpec, side: SideModel, gains: dict[str, Gain], o: SimSettings) -> None:
    child = _load_child(side.mjcf, spec)
    prefix = Scene.prefix(side.side)
    spec.attach(child, prefix=prefix, frame=spec.worldbody.add_frame())
    _set_gains(spec, side, gains, prefix)
    contype, conaffinity = _collision_bits(side.side, o)
    for body in spec.bodies:
        if body.name.startswith(prefix):
            body.gravcomp = o.scene.hand_gravcomp
    for joint in spec.joints:
        if joint.name.startswith(prefix):
            if o.scene.hand_armature is not None:
                joint.armature = o.scene.hand_armature
            if o.scene.hand_damping is not None:
                _set_damping(joint, o.scene.hand_damping)
    for geom in spec.geoms:
        if geom.name.startswith(prefix) and geom.contype:
            geom.contype, geom.conaffinity = contype, conaffinity
    if o.collision.hand_self:
        names = [prefix + b for b in side.collision_bodies]
        for a, b in _joint_distance_pairs(spec, names):
            spec.add_exclude(bodyname1=a, bodyname2=b)


def _attach_object(spec: mujoco.MjSpec, child: mujoco.MjSpec, object_xml: Path, o: SimSettings) -> None:
    frame = spec.worldbody.add_frame(pos=list(o.scene.object_pos))
    spec.attach(child, prefix=Scene.prefix("object"), frame=frame)
    for required in ("object/bottom", "object/top"):
        if spec.body(required) is None:
            raise StageError(f"{object_xml}: needs bodies 'bottom' and 'top' (found no '{required[7:]}')")


def build_scene(hand: HandModel, object_xml: Path | str | None, o: SimSettings) -> Scene:
    """Left hand, right hand, floor, support box and (if given) the object, as one uncompiled MjSpec."""
    spec = mujoco.MjSpec()
    spec.modelname = f"{hand.name}_scene"
    spec.compiler.degree = False
    _set_options(spec, o)
    child = _load_child(Path(object_xml), spec) if object_xml is not None else None
    _add_world(spec, o, child.modelname if child is not None else None)  # the support may depend on the object
    for side in hand.sides:
        _attach_hand(spec, side, hand.gains, o)
    if child is not None:
        _attach_object(spec, child, Path(object_xml), o)
    return Scene(spec=spec, hand=hand, options=o, has_object=object_xml is not None)
