"""`python -m src.sim.hands add`: a new hand from two URDFs, with a conf/hand/<name>.yaml to confirm.

Writes the yaml (what could be inferred, each guess marked `CONFIRM`) and generates the MJCF of both sides
with the same converter as the benchmark hands. The yaml text is written here rather than dumped so that it
keeps its comments.
"""

from __future__ import annotations

import logging
import os
import re
from dataclasses import dataclass
from pathlib import Path

import yaml

from src.errors import StageError
from src.sim.assets import infer
from src.sim.assets.build import build_hand
from src.sim.assets.urdf import UrdfRobot, parse_urdf

log = logging.getLogger("hands")

DEFAULT_GAINS = {  # Allegro's gains (reference hand_cfgs): a middle-of-the-road first choice
    "finger": (30, 2, 100),
    "wrist_rot": (60, 5, 100),
    "wrist_trans": (350, 20, 100),
}


@dataclass
class SideGuess:
    """What `add` found in one side's URDF."""

    side: str
    urdf: Path
    wrist: infer.Wrist
    added_wrist: bool
    finger_joints: list[str]
    mimic: dict[str, tuple[str, float, float]]
    tips: list[str]
    human_idx: list[int]
    tips_by: str  # names | geometry
    collision_links: list[str]
    scaling: float


def guess_side(urdf: Path, side: str) -> tuple[UrdfRobot, SideGuess]:
    robot = parse_urdf(urdf)
    wrist = infer.find_wrist(robot)
    added = wrist is None
    if added:
        robot, wrist = infer.add_wrist(robot, infer.side_prefix(side))
    mimic = infer.mimic_of(robot)
    tips = infer.find_tips(robot, wrist)
    if not tips:
        raise StageError(f"{urdf}: found no fingertip (leaf) links below the wrist")
    fingers, how = infer.name_fingers(robot, wrist, tips)
    ordered, idx = infer.order_tips(fingers)
    coll = infer.collision_links(robot)
    if not coll:
        raise StageError(f"{urdf}: no link has collision geometry; the hand could not touch anything")
    guess = SideGuess(
        side=side,
        urdf=urdf,
        wrist=wrist,
        added_wrist=added,
        finger_joints=infer.finger_joints(robot, wrist, mimic),
        mimic=mimic,
        tips=ordered,
        human_idx=idx,
        tips_by=how,
        collision_links=coll,
        scaling=infer.estimate_scaling(robot, wrist.link, ordered),
    )
    return robot, guess


# ------------------------------------------------------------------------------------------------ yaml text

_PLAIN = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-]*")


def _number(v: float, spec: str = "g") -> str:
    """A float as YAML 1.1 reads it back as a float (PyYAML wants a dot before the exponent: 1.0e-05)."""
    text = format(v, spec)
    mantissa, e, exponent = text.partition("e")
    return f"{mantissa}.0e{exponent}" if e and "." not in mantissa else text


def _scalar(v: object) -> str:
    if isinstance(v, str):
        return v if _PLAIN.fullmatch(v) and v.lower() not in ("true", "false", "null", "yes", "no") else f'"{v}"'
    return _number(v) if isinstance(v, float) else str(v)


def flow_list(values: list, indent: int, width: int = 110) -> str:
    """A YAML flow list, wrapped under `indent` spaces when long."""
    items = [_scalar(v) for v in values]
    one = "[" + ", ".join(items) + "]"
    if indent + len(one) <= width:
        return one
    lines, line, start = [], "[", indent  # `start`: the column where `line` begins
    for i, it in enumerate(items):
        piece = it + (", " if i + 1 < len(items) else "]")
        if start + len(line) + len(piece) > width and line.strip(" ["):
            lines.append(line.rstrip())
            line, start = " " * (indent + 1), 0
        line += piece
    lines.append(line)
    return "\n".join(lines)


def side_yaml(g: SideGuess, urdf: str, mjcf: str, keypoint_links: list[str], notes: dict[str, str]) -> list[str]:
    """Lines of one side's block (`left:` or `right:`); `notes` are trailing comments per key."""

    def line(key: str, value: str, depth: int = 1) -> str:
        c = f"  # {notes[key]}" if key in notes else ""
        return f"{'  ' * depth}{key}:{' ' if value else ''}{value}{c}"

    out = [f"{g.side}:"]
    out.append(line("mjcf", mjcf))
    out.append(line("urdf", _scalar(urdf)))
    out.append(line("add_wrist", "true" if g.added_wrist else "false"))
    out.append(line("wrist_link", _scalar(g.wrist.link)))
    out.append(line("wrist_trans", flow_list(list(g.wrist.trans), 15)))
    out.append(line("wrist_rot", flow_list(list(g.wrist.rot), 13)))
    out.append(line("finger_joints", flow_list(g.finger_joints, 17)))
    if g.mimic:
        out.append(line("mimic", ""))
        for child, (parent, mult, off) in g.mimic.items():
            out.append(f"    {_scalar(child)}: [{_scalar(parent)}, {_number(mult, '.10g')}, {_number(off, '.10g')}]")
    else:
        out.append(line("mimic", "{}"))
    out.append(line("tip_links", flow_list(g.tips, 13)))
    out.append(line("keypoint_links", flow_list(keypoint_links, 18)))
    out.append(line("collision_links", flow_list(g.collision_links, 19)))
    out.append(line("retarget", ""))
    out.append(line("origin_link", _scalar(g.wrist.link), 2))
    out.append(line("target_links", flow_list(g.tips, 18), 2))
    out.append(line("human_idx", flow_list(g.human_idx, 15), 2))
    return out


def hand_yaml(name: str, src_dir: Path, guesses: list[SideGuess], mjcf: dict[str, str]) -> str:
    """The full conf/hand/<name>.yaml text for a new hand; URDF paths are written relative to `src_dir`."""
    scaling = round(sum(g.scaling for g in guesses) / len(guesses), 2)
    lines = [
        f"# {name}: generated by `python -m src.sim.hands add` from {guesses[0].urdf.name} and {guesses[1].urdf.name}.",
        "# Lines marked CONFIRM are guesses; check them, then rebuild with",
        f"# `python -m src.sim.hands build hand={name}` and look at `python -m src.sim.hands show hand={name}`.",
        f"name: {name}",
        "source:  # read only by `build`; runs use the MJCF below",
        f"  root: {_scalar(str(src_dir))}  # folder of the URDFs (absolute: used as it is)",
        "  dir: .",
        "gains:  # CONFIRM: Allegro's gains; kp [N m/rad | N/m], kv [N m s/rad | N s/m], force limit [N m | N]",
    ]
    for group, (kp, kv, force) in DEFAULT_GAINS.items():
        lines.append(f"  {group}: {{kp: {kp}, kv: {kv}, force: {force}}}")
    lines += [
        "retarget:",
        f"  scaling: {scaling}  # CONFIRM: robot wrist-to-tip reach / a human's ({infer.HUMAN_TIP_REACH} m)",
        "  low_pass_alpha: 1.0",
    ]
    for g in guesses:
        keypoints = list(dict.fromkeys([*g.tips, *g.collision_links]))
        notes = {
            "tip_links": f"CONFIRM: one leaf link per finger, ordered by {g.tips_by}",
            "collision_links": f"K = {len(g.collision_links)}: links with URDF collision geometry",
            "keypoint_links": "tips, then the collision links",
            "human_idx": "CONFIRM: MANO joints (ARCTIC order) matched to target_links; 16 thumb .. 20 pinky tip",
            "wrist_link": "the hand base, child of the last wrist joint",
            "add_wrist": "true: the URDF had no 6-DoF wrist, the converter adds one"
            if g.added_wrist
            else "the URDF already has the six wrist joints",
        }
        if g.mimic:
            notes["mimic"] = "child: [parent, multiplier, offset], from the URDF <mimic> tags"
        urdf = os.path.relpath(g.urdf.resolve(), src_dir.resolve())
        lines += side_yaml(g, urdf, mjcf[g.side], keypoints, notes)
    return "\n".join(lines) + "\n"


def confirm_list(guesses: list[SideGuess]) -> list[str]:
    """What the user must check, one line each (printed by `add`)."""
    out = ["gains: copied from Allegro; set the vendor's stiffness and force limits"]
    for g in guesses:
        out.append(
            f"{g.side}: fingertips {g.tips} -> MANO {g.human_idx} (by {g.tips_by}); "
            f"wrist link '{g.wrist.link}'{' (wrist joints added)' if g.added_wrist else ''}"
        )
    out.append("retarget.scaling: estimated from the hand's size")
    out.append("then: python -m src.sim.hands build hand=<name> after edits, and look at `show hand=<name>`")
    return out


def add_hand(name: str, left_urdf: Path, right_urdf: Path, out_root: Path) -> tuple[Path, list[str]]:
    """Write conf/hand/<name>.yaml and assets/hands/<name>/*.xml under `out_root`; return the yaml path and
    what the user must confirm."""
    if not re.fullmatch(r"[a-z][a-z0-9_]*", name):
        raise StageError(f"hand name '{name}' must be lower case letters, digits and '_' (a config file name)")
    yaml_path = out_root / "conf" / "hand" / f"{name}.yaml"
    if yaml_path.exists():
        raise StageError(f"{yaml_path} already exists; pick another name or delete it first")
    guesses = [guess_side(Path(left_urdf).resolve(), "left")[1], guess_side(Path(right_urdf).resolve(), "right")[1]]
    src_dir = Path(os.path.commonpath([g.urdf.parent for g in guesses]))
    mjcf = {g.side: f"assets/hands/{name}/{name}_{g.side}.xml" for g in guesses}
    text = hand_yaml(name, src_dir, guesses, mjcf)
    yaml_path.parent.mkdir(parents=True, exist_ok=True)
    yaml_path.write_text(text)
    try:
        build_hand(yaml.safe_load(text), out_root)
    except Exception:
        yaml_path.unlink()  # a half-made hand would show up as a hand option
        raise
    log.info("added hand '%s': %s", name, yaml_path)
    return yaml_path, confirm_list(guesses)
