"""`HandModel`: one robot hand pair as the rest of the project sees it (names, joint order, limits, gains).

Loaded from the composed `cfg.hand` node (conf/hand/<name>.yaml) plus the committed MJCF of each side,
which is the truth for joint order (MuJoCo qpos order, the six wrist joints first) and joint ranges. Names
are unprefixed; a scene adds `left/` or `right/` (src/sim/scene.py).

Shapes: J joints per side, A independent (actuated) joints, M mimic joints (J = A + M), Kp keypoints,
K collision links.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from src.artifacts import SIDES
from src.errors import StageError
from src.settings import plain
from src.sim.settings import GROUPS, check_keys

REPO = Path(__file__).resolve().parents[2]


@dataclass(frozen=True)
class RetargetSide:
    """Vector retargeting targets of one side (dex-retargeting style): robot links <- MANO joints."""

    origin_link: str
    target_links: tuple[str, ...]
    human_idx: tuple[int, ...]  # ARCTIC/MANO joint index per target link; the origin is joint 0


@dataclass(frozen=True)
class Retarget:
    scaling: float  # human vectors are multiplied by this before matching the robot's
    low_pass_alpha: float


@dataclass(frozen=True, eq=False)
class SideModel:
    """One side of a hand: names and index arrays. All names are unprefixed."""

    side: str
    mjcf: Path
    joints: tuple[str, ...]  # (J,) MJCF qpos order, 6 wrist joints first
    actuated: tuple[str, ...]  # (A,) action order: wrist trans, wrist rot, then finger joints
    mimic: Mapping[str, tuple[str, float, float]]  # child -> (parent, multiplier, offset)
    wrist_trans: tuple[str, ...]  # (3,)
    wrist_rot: tuple[str, ...]  # (3,)
    lower: np.ndarray  # (J,) joint lower limits (m | rad)
    upper: np.ndarray  # (J,)
    wrist_link: str
    wrist_site: str
    keypoint_links: tuple[str, ...]  # (Kp,)
    keypoint_sites: tuple[str, ...]  # (Kp,) `<link>_site`
    tip_links: tuple[str, ...]
    tip_sites: tuple[str, ...]
    collision_bodies: tuple[str, ...]  # (K,)
    link_centre_sites: tuple[str, ...]  # (K,) `<link>_centre`
    groups: tuple[str, ...]  # (A,) gain group of each actuated joint
    retarget: RetargetSide
    actuated_idx: np.ndarray = field(init=False)  # (A,) index of each actuated joint in `joints`
    mimic_idx: np.ndarray = field(init=False)  # (M,) index in `joints`
    mimic_parent_idx: np.ndarray = field(init=False)  # (M,) index of the parent in `actuated`
    mimic_mult: np.ndarray = field(init=False)  # (M,)
    mimic_offset: np.ndarray = field(init=False)  # (M,)

    def __post_init__(self) -> None:
        pos = {n: i for i, n in enumerate(self.joints)}
        act = {n: i for i, n in enumerate(self.actuated)}
        children = list(self.mimic)
        sets = {
            "actuated_idx": np.array([pos[n] for n in self.actuated], np.int64),
            "mimic_idx": np.array([pos[c] for c in children], np.int64),
            "mimic_parent_idx": np.array([act[self.mimic[c][0]] for c in children], np.int64),
            "mimic_mult": np.array([self.mimic[c][1] for c in children], np.float64),
            "mimic_offset": np.array([self.mimic[c][2] for c in children], np.float64),
        }
        for k, v in sets.items():
            object.__setattr__(self, k, v)

    @property
    def dof(self) -> int:
        return len(self.joints)

    @property
    def num_actions(self) -> int:
        return len(self.actuated)

    @property
    def actuators(self) -> tuple[str, ...]:
        """(A,) actuator names, in action order."""
        return tuple(f"{j}_act" for j in self.actuated)

    @property
    def act_lower(self) -> np.ndarray:
        """(A,) lower limits of the actuated joints."""
        return self.lower[self.actuated_idx]

    @property
    def act_upper(self) -> np.ndarray:
        return self.upper[self.actuated_idx]

    @property
    def rest_act(self) -> np.ndarray:
        """(A,) the rest targets: zero where the range allows, else the nearest limit (wrist at the origin)."""
        return np.clip(0.0, self.act_lower, self.act_upper)

    @property
    def rest_qpos(self) -> np.ndarray:
        """(J,) the rest configuration, mimic joints included."""
        return self.expand_mimic(self.rest_act)

    def expand_mimic(self, q_act: Any) -> Any:
        """(..., A) independent joint values -> (..., J) all joints (mimic = multiplier * parent + offset).

        Works on numpy arrays and torch tensors (the result has the input's type, dtype and device).
        """
        if hasattr(q_act, "new_zeros"):  # a torch tensor (torch is imported only when one is passed)
            import torch

            out = q_act.new_zeros((*q_act.shape[:-1], self.dof))
            out[..., torch.as_tensor(self.actuated_idx, device=q_act.device)] = q_act
            if len(self.mimic_idx):
                parent = q_act[..., torch.as_tensor(self.mimic_parent_idx, device=q_act.device)]
                mult, off = q_act.new_tensor(self.mimic_mult), q_act.new_tensor(self.mimic_offset)
                out[..., torch.as_tensor(self.mimic_idx, device=q_act.device)] = parent * mult + off
            return out
        q_act = np.asarray(q_act)
        out = np.zeros((*q_act.shape[:-1], self.dof), dtype=np.result_type(q_act.dtype, np.float32))
        out[..., self.actuated_idx] = q_act
        if len(self.mimic_idx):
            out[..., self.mimic_idx] = q_act[..., self.mimic_parent_idx] * self.mimic_mult + self.mimic_offset
        return out


@dataclass(frozen=True)
class Gain:
    """A position servo's gains: kp, kv and the force (torque) limit."""

    kp: float
    kv: float
    force: float


@dataclass(frozen=True, eq=False)
class HandModel:
    """A left and a right hand with their gains and retargeting settings."""

    name: str
    left: SideModel
    right: SideModel
    gains: Mapping[str, Gain]  # finger | wrist_rot | wrist_trans
    retarget: Retarget

    @property
    def sides(self) -> tuple[SideModel, SideModel]:
        return (self.left, self.right)

    def side(self, side: str) -> SideModel:
        if side not in SIDES:
            raise ValueError(f"side must be one of {SIDES}, got '{side}'")
        return self.left if side == "left" else self.right


# ---------------------------------------------------------------------------------------------- config nodes


def _need(cfg: Mapping, key: str, where: str) -> Any:
    if key not in cfg or cfg[key] is None:
        raise StageError(f"{where}: '{key}' is missing")
    return cfg[key]


def gains_of(hand_cfg: Mapping) -> dict[str, Gain]:
    g = _need(hand_cfg, "gains", f"conf/hand/{hand_cfg.get('name')}.yaml")
    return {k: Gain(float(g[k]["kp"]), float(g[k]["kv"]), float(g[k]["force"])) for k in GROUPS}


def mimic_of(side_cfg: Mapping) -> dict[str, tuple[str, float, float]]:
    """`child: [parent, multiplier, offset]` entries of a side's yaml (offset may be left out)."""
    out = {}
    for child, v in (side_cfg.get("mimic") or {}).items():
        parent, mult, *rest = v
        out[str(child)] = (str(parent), float(mult), float(rest[0]) if rest else 0.0)
    return out


def resolve(path: str | Path, root: Path = REPO) -> Path:
    p = Path(path)
    return p if p.is_absolute() else root / p


# ----------------------------------------------------------------------------------------------------- loading


def _model_names(m: mujoco.MjModel, objtype: mujoco.mjtObj, n: int) -> list[str]:
    return [mujoco.mj_id2name(m, objtype, i) for i in range(n)]


def _check_names(names: list[str], have: list[str], what: str, where: Path) -> None:
    missing = [n for n in names if n not in have]
    if missing:
        raise StageError(
            f"{where}: {what} '{missing[0]}' is not in the model; rebuild it (python -m src.sim.hands build)"
        )


def load_side(hand_cfg: Mapping, side: str, root: Path = REPO) -> SideModel:
    """One side from its yaml node and its compiled MJCF (checked against each other)."""
    hand_cfg = plain(hand_cfg)
    where_cfg = f"conf/hand/{hand_cfg['name']}.yaml"
    s = _need(hand_cfg, side, where_cfg)
    path = resolve(_need(s, "mjcf", f"{where_cfg} {side}"), root)
    if not path.is_file():
        raise StageError(
            f"{path}: no such MJCF; generate it with `python -m src.sim.hands build hand={hand_cfg['name']}`"
        )
    try:
        m = mujoco.MjModel.from_xml_path(str(path))
    except ValueError as e:
        raise StageError(f"{path}: does not compile: {e}") from None
    joints = _model_names(m, mujoco.mjtObj.mjOBJ_JOINT, m.njnt)
    mimic = mimic_of(s)
    actuated = [*s["wrist_trans"], *s["wrist_rot"], *s["finger_joints"]]
    _check_names(actuated + list(mimic), joints, "joint", path)
    if sorted(actuated + list(mimic)) != sorted(joints):
        extra = sorted(set(joints) - set(actuated) - set(mimic))
        raise StageError(f"{where_cfg} {side}: joints {extra} of {path.name} are neither actuated nor mimic")
    acts = _model_names(m, mujoco.mjtObj.mjOBJ_ACTUATOR, m.nu)
    if acts != [f"{j}_act" for j in actuated]:
        raise StageError(f"{path}: actuators {acts} do not follow the yaml's action order; rebuild it")
    sites = _model_names(m, mujoco.mjtObj.mjOBJ_SITE, m.nsite)
    bodies = _model_names(m, mujoco.mjtObj.mjOBJ_BODY, m.nbody)
    kp_links, tip_links, coll = tuple(s["keypoint_links"]), tuple(s["tip_links"]), tuple(s["collision_links"])
    kp_sites, tip_sites = tuple(f"{n}_site" for n in kp_links), tuple(f"{n}_site" for n in tip_links)
    centres = tuple(f"{n}_centre" for n in coll)
    _check_names([*kp_sites, *tip_sites, *centres, "wrist_site"], sites, "site", path)
    _check_names(list(coll), bodies, "body", path)
    limited = m.jnt_limited.astype(bool)
    lower = np.where(limited, m.jnt_range[:, 0], -np.inf)  # (J,)
    upper = np.where(limited, m.jnt_range[:, 1], np.inf)
    r = s.get("retarget") or {}
    group = {**{j: "wrist_trans" for j in s["wrist_trans"]}, **{j: "wrist_rot" for j in s["wrist_rot"]}}
    return SideModel(
        side=side,
        mjcf=path,
        joints=tuple(joints),
        actuated=tuple(actuated),
        mimic=mimic,
        wrist_trans=tuple(s["wrist_trans"]),
        wrist_rot=tuple(s["wrist_rot"]),
        lower=lower,
        upper=upper,
        wrist_link=s["wrist_link"],
        wrist_site="wrist_site",
        keypoint_links=kp_links,
        keypoint_sites=kp_sites,
        tip_links=tip_links,
        tip_sites=tip_sites,
        collision_bodies=coll,
        link_centre_sites=centres,
        groups=tuple(group.get(j, "finger") for j in actuated),
        retarget=RetargetSide(
            origin_link=r.get("origin_link", s["wrist_link"]),
            target_links=tuple(r.get("target_links", tip_links)),
            human_idx=tuple(int(i) for i in r.get("human_idx", ())),
        ),
    )


def load_hand(hand_cfg: Mapping, root: Path = REPO) -> HandModel:
    """The `HandModel` of a composed `cfg.hand` node (paths relative to `root`, the repository)."""
    hand_cfg = plain(hand_cfg)
    check_keys(hand_cfg)
    r = hand_cfg.get("retarget") or {}
    return HandModel(
        name=hand_cfg["name"],
        left=load_side(hand_cfg, "left", root),
        right=load_side(hand_cfg, "right", root),
        gains=gains_of(hand_cfg),
        retarget=Retarget(float(r.get("scaling", 1.0)), float(r.get("low_pass_alpha", 1.0))),
    )
