"""What can be inferred about a new hand from its URDF: wrist joints, fingertips, a first MANO mapping.

Used by `python -m src.sim.hands add`. Everything here is a guess that the generated conf/hand/<name>.yaml
marks for the user to confirm; the six benchmark hands' configs were checked against the reference.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from src.sim.assets.urdf import Pose, UrdfJoint, UrdfLink, UrdfRobot, compose

# Human (MANO, ARCTIC order) fingertip joint index per finger; the wrist is joint 0.
MANO_TIP = {"thumb": 16, "index": 17, "middle": 18, "ring": 19, "pinky": 20}
FINGERS = tuple(MANO_TIP)
# Name fragments that identify a finger (tokens of link and joint names, lower case).
FINGER_WORDS = {
    "thumb": ("thumb", "th"),
    "index": ("index", "ff", "idx", "first"),
    "middle": ("middle", "mid", "mf"),
    "ring": ("ring", "rf"),
    "pinky": ("pinky", "little", "lf", "small"),
}
# Mean wrist-to-fingertip distance of an adult human hand (m), for a first retargeting scale.
HUMAN_TIP_REACH = 0.155
WRIST_AXES = (("tx", (1, 0, 0)), ("ty", (0, 1, 0)), ("tz", (0, 0, 1)))
WRIST_ROT_AXES = (("roll", (0, 0, 1)), ("pitch", (1, 0, 0)), ("yaw", (0, -1, 0)))


@dataclass(frozen=True)
class Wrist:
    trans: tuple[str, ...]
    rot: tuple[str, ...]
    link: str  # the hand base: child of the last wrist joint


def find_wrist(robot: UrdfRobot) -> Wrist | None:
    """The six wrist joints (3 prismatic then 3 revolute, names with 'forearm'), or None if absent."""
    chain = [j for j in robot.movable_joints() if "forearm" in j.name.lower()]
    if len(chain) != 6:
        return None
    kinds = [j.type for j in chain]
    if kinds[:3] != ["prismatic"] * 3 or any(k not in ("revolute", "continuous") for k in kinds[3:]):
        return None
    return Wrist(tuple(j.name for j in chain[:3]), tuple(j.name for j in chain[3:]), chain[-1].child)


def add_wrist(robot: UrdfRobot, prefix: str) -> tuple[UrdfRobot, Wrist]:
    """A copy of `robot` with the project's 6-DoF wrist chain put above its root link.

    Same convention as the benchmark hands: prismatic x, y, z (+-5 m) then revolute z, x, -y (+-6.2 rad),
    joints named `<prefix>_forearm_<axis>_link_joint`, so the hand base sits at the world origin at zero.
    """
    base = robot.root
    links = dict(robot.links)
    joints: list[UrdfJoint] = []
    names = [f"{prefix}_forearm_{a}_link" for a, _ in (*WRIST_AXES, *WRIST_ROT_AXES)]
    for n in names:
        links[n] = UrdfLink(n)
    kinds = ["prismatic"] * 3 + ["revolute"] * 3
    axes = [a for _, a in (*WRIST_AXES, *WRIST_ROT_AXES)]
    for i, (name, kind, axis) in enumerate(zip(names, kinds, axes, strict=True)):
        child = names[i + 1] if i + 1 < len(names) else base
        lim = 5.0 if kind == "prismatic" else 6.2
        joints.append(UrdfJoint(f"{name}_joint", kind, name, child, Pose.identity(), np.array(axis, float), -lim, lim))
    out = UrdfRobot(robot.name, robot.path, links, joints + list(robot.joints))
    j = [x.name for x in joints]
    return out, Wrist(tuple(j[:3]), tuple(j[3:]), base)


def link_poses(robot: UrdfRobot) -> dict[str, Pose]:
    """World pose of every link at zero joint angles."""
    poses = {robot.root: Pose.identity()}
    stack = [robot.root]
    while stack:
        link = stack.pop()
        for j in robot.children(link):
            poses[j.child] = compose(poses[link], j.origin)
            stack.append(j.child)
    return poses


def _path(robot: UrdfRobot, link: str) -> list[UrdfJoint]:
    """Joints from the root down to `link`."""
    out = []
    j = robot.parent_joint(link)
    while j is not None:
        out.append(j)
        j = robot.parent_joint(j.parent)
    return out[::-1]


def find_tips(robot: UrdfRobot, wrist: Wrist) -> list[str]:
    """One fingertip link per finger: the leaf links, grouped by the last movable joint above them.

    A finger can end in several leaves (a tip and a pad frame); the one named '*tip*' wins, else the one
    farthest from the hand base.
    """
    wrist_joints = set(wrist.trans) | set(wrist.rot)
    poses = link_poses(robot)
    groups: dict[str, list[str]] = {}
    for name in robot.links:
        if robot.children(name):
            continue
        movable = [j for j in _path(robot, name) if j.movable and j.name not in wrist_joints]
        if movable:
            groups.setdefault(movable[-1].name, []).append(name)
    base = poses[wrist.link].pos

    def score(link: str) -> tuple[bool, float]:
        return ("tip" in link.lower(), float(np.linalg.norm(poses[link].pos - base)))

    return [max(leaves, key=score) for leaves in groups.values()]


def _tokens(text: str) -> set[str]:
    words = re.split(r"[^a-z]+", text.lower())
    out = set(words)
    out.update(w[: -len("tip")] for w in words if w.endswith("tip") and len(w) > 3)  # thtip -> th
    return {w for w in out if w}


def _finger_by_name(robot: UrdfRobot, tip: str) -> str | None:
    """The finger a tip's names point to: its own name first, then its links', then its joints'."""
    path = [j for j in _path(robot, tip) if "forearm" not in j.name.lower()]
    for names in ([tip], [j.child for j in path], [j.name for j in path]):
        tokens = set().union(*(_tokens(n) for n in names))
        hits = [f for f, words in FINGER_WORDS.items() if tokens & set(words)]
        if len(hits) == 1:
            return hits[0]
    return None


def name_fingers(robot: UrdfRobot, wrist: Wrist, tips: list[str]) -> tuple[dict[str, str], str]:
    """tip link -> finger name, and how it was decided ('names' or 'geometry').

    By names when every tip names a different finger; otherwise by geometry at zero angles: the thumb is
    the tip farthest from the others, and the other fingers follow by the distance of their first link
    from the thumb's (index nearest).
    """
    by_name = {t: _finger_by_name(robot, t) for t in tips}
    found = [f for f in by_name.values() if f]
    if len(found) == len(tips) and len(set(found)) == len(found) and "thumb" in found:
        return by_name, "names"
    poses = link_poses(robot)
    pos = np.array([poses[t].pos for t in tips])  # (F, 3)
    spread = [np.linalg.norm(pos[i] - np.delete(pos, i, 0).mean(0)) for i in range(len(tips))]
    thumb = int(np.argmax(spread))
    roots = np.array([poses[_finger_root(robot, wrist, t)].pos for t in tips])  # (F, 3)
    others = [i for i in range(len(tips)) if i != thumb]
    # The other fingers' roots lie along a line across the palm; the index is the end nearer the thumb.
    centred = roots[others] - roots[others].mean(0)
    axis = np.linalg.svd(centred, full_matrices=False)[2][0] if len(others) > 1 else np.zeros(3)
    along = {i: float((roots[i] - roots[others].mean(0)) @ axis) for i in others}
    toward_thumb = (roots[thumb] - roots[others].mean(0)) @ axis
    order = sorted(others, key=lambda i: -along[i] if toward_thumb > 0 else along[i])
    out = {tips[thumb]: "thumb"}
    for k, i in enumerate(order):
        out[tips[i]] = FINGERS[1 + k] if 1 + k < len(FINGERS) else f"finger{k + 2}"
    return out, "geometry"


def _finger_root(robot: UrdfRobot, wrist: Wrist, tip: str) -> str:
    wrist_joints = set(wrist.trans) | set(wrist.rot)
    for j in _path(robot, tip):
        if j.movable and j.name not in wrist_joints:
            return j.child
    return tip


def order_tips(fingers: dict[str, str]) -> tuple[list[str], list[int]]:
    """Tips in MANO order (thumb, index, middle, ring, pinky) and their MANO joint indices."""
    rank = {f: i for i, f in enumerate(FINGERS)}
    tips = sorted(fingers, key=lambda t: rank.get(fingers[t], len(rank)))
    return tips, [MANO_TIP.get(fingers[t], -1) for t in tips]


def estimate_scaling(robot: UrdfRobot, wrist_link: str, tips: list[str]) -> float:
    """Robot wrist-to-tip reach over a human's, a first guess of the retargeting scale."""
    poses = link_poses(robot)
    reach = np.mean([np.linalg.norm(poses[t].pos - poses[wrist_link].pos) for t in tips])
    return round(float(reach / HUMAN_TIP_REACH), 2)


def mimic_of(robot: UrdfRobot) -> dict[str, tuple[str, float, float]]:
    return {j.name: j.mimic for j in robot.movable_joints() if j.mimic is not None}


def finger_joints(robot: UrdfRobot, wrist: Wrist, mimic: dict) -> list[str]:
    """Independent finger joints in tree order (the action order after the six wrist joints)."""
    skip = set(wrist.trans) | set(wrist.rot) | set(mimic)
    return [j.name for j in robot.movable_joints() if j.name not in skip]


def collision_links(robot: UrdfRobot) -> list[str]:
    """Links with collision geometry, in tree order (the K links)."""
    order = [robot.root] + [j.child for j in _tree_joints(robot)]
    return [n for n in order if robot.links[n].collisions]


def _tree_joints(robot: UrdfRobot) -> list[UrdfJoint]:
    out: list[UrdfJoint] = []

    def visit(link: str) -> None:
        for j in robot.children(link):
            out.append(j)
            visit(j.child)

    visit(robot.root)
    return out


def side_prefix(side: str) -> str:
    return "L" if side == "left" else "R"
