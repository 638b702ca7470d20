"""The scripted bimanual demonstration played on every synthetic object (one sequence, s01/u01).

Frames are meant to be played one per 1/60 s control step. Timeline (frame numbers at 60 fps, see
TIMELINE):
      0- 15  both hands move in from pre-grasps 4 cm off the ends and close on them
     22- 58  lift by `lift` (8-12 cm)
     45- 92  rotate by `yaw` about the vertical (20-40 deg) and tilt toward the person by `tilt`
     92-100  hold                                     (frames 0-100: a complete, learnable manipulation)
    100-159  the left hand lets go of its end and moves under the object, palm up (the right hand holds)
    159-218  the right hand lets go and moves to the lid's front lip, fingertips under it
    220-257  the right hand opens the lid to `lid` (60-85 deg); 259-296 it closes it again
    297-356  the right hand lets go of the lid and takes its end again
    359-418  the left hand comes back from below to its end
    422-466  the object is turned back halfway, tilted back and set down on the table; 470-484 release
Every channel is a chain of minimum-jerk segments (zero velocity and acceleration at each key), so all
motion is C2. Hands are keyed relative to a part (usually the bottom; the top while on the lid), so a
held grasp moves rigidly with the object and its contacts stay exact.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from src.data.rotations import continuous, hinge_quat, mat_to_quat, quat_mul, quat_to_mat
from src.data.synthetic.grasps import Grasp, Solver, grasp_specs, open_pose, solve_grasp
from src.data.synthetic.hand import HandModel
from src.data.synthetic.objects import SyntheticObject

TABLE_TOP = 0.95  # m, the support box's top face (world z)
TABLE_CENTRE = (0.0, -0.08)  # m, world x, y of the support box
# Canonical -> world rotation at rest: canonical x -> world +y, y -> +z (up), z -> +x.
REST_ROT = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
# Key frames of the script (60 fps). A hand changing grasps backs off 4 cm (RETREAT frames), swings
# around the object turning its palm (AROUND), moves across to 4 cm from the new grasp (ACROSS) and
# closes in (APPROACH): 59 frames, with wrists near 1 m/s at most.
RETREAT, AROUND, ACROSS, APPROACH = 11, 20, 17, 11
MOVE = RETREAT + AROUND + ACROSS + APPROACH
TIMELINE = {
    "grasp": 15,  # both hands closed on the ends
    "lift": (22, 58),
    "rotate": (45, 92),
    "left_off": 100,  # the left hand lets go of its end ...
    "left_under": 100 + MOVE,  # ... and holds the object from below
    "right_off": 100 + MOVE,  # the right hand lets go of its end ...
    "right_lip": 100 + 2 * MOVE,  # ... and has its fingertips under the lid's lip (218)
    "open": (220, 257),
    "close": (259, 296),  # the right hand lets go of the lid at 297 and returns to its end
    "right_end": 297 + MOVE,
    "left_back": 300 + MOVE,  # the left hand leaves from below ...
    "left_end": 300 + 2 * MOVE,  # ... and takes its end again (418)
    "put_down": (422, 466),
    "release": 470,
}
NUM_FRAMES = 492


@dataclass(frozen=True)
class MotionParams:
    """The randomised amounts of one demonstration (drawn from `data.synthetic` ranges with the seed)."""

    lift: float
    yaw: float  # rad
    tilt: float  # rad
    lid: float  # rad
    pregrasp: float  # m


@dataclass
class Demonstration:
    """A generated sequence, world frame: object (T, ...), hands per side, grasp frame ranges."""

    obj_pos: np.ndarray  # (T, 3) canonical-frame origin
    obj_quat: np.ndarray  # (T, 4) wxyz
    obj_hinge: np.ndarray  # (T,)
    joints: dict[str, np.ndarray]  # side -> (T, 21, 3)
    wrist_quat: dict[str, np.ndarray]  # side -> (T, 4)
    verts: dict[str, np.ndarray]  # side -> (T, V, 3)
    grasps: dict[str, list[tuple[int, int, str]]]  # side -> [(first, last frame, part)] of held grasps
    params: MotionParams


def sample_params(cfg: dict, seed: int, index: int) -> MotionParams:
    """Draw the amounts for object number `index` from the configured ranges, deterministically."""
    rng = np.random.default_rng([seed, index])
    u = lambda r: float(r[0] + (r[1] - r[0]) * rng.random())  # noqa: E731
    return MotionParams(
        lift=u(cfg["lift"]),
        yaw=np.radians(u(cfg["rotate_deg"])),
        tilt=np.radians(u(cfg["tilt_deg"])),
        lid=np.radians(u(cfg["lid_deg"])),
        pregrasp=float(cfg["pregrasp"]),
    )


def minjerk(u: np.ndarray) -> np.ndarray:
    u = np.clip(u, 0.0, 1.0)
    return u**3 * (10 - 15 * u + 6 * u**2)


def _phase(frames: np.ndarray, keys: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """Segment index (T,) and min-jerk progress (T,) of each frame along key frames."""
    keys_a = np.asarray(keys)
    i = np.clip(np.searchsorted(keys_a, frames, side="right") - 1, 0, max(len(keys) - 2, 0))
    if len(keys) == 1:
        return i, np.zeros(len(frames))
    span = np.maximum(keys_a[i + 1] - keys_a[i], 1)
    return i, minjerk((frames - keys_a[i]) / span)


def track(frames: np.ndarray, keys: list[tuple[int, np.ndarray | float]]) -> np.ndarray:
    """Min-jerk interpolation of values keyed at frames: (T, ...) ; constant outside the keys."""
    k = [f for f, _ in keys]
    v = np.asarray([np.asarray(x, dtype=np.float64) for _, x in keys])
    i, u = _phase(frames, k)
    j = np.minimum(i + 1, len(v) - 1)
    u = u.reshape(-1, *([1] * (v.ndim - 1)))
    return v[i] + (v[j] - v[i]) * u


def _slerp(a: np.ndarray, b: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Slerp between unit quaternions a, b (T, 4) at fractions u (T,)."""
    dot = np.sum(a * b, axis=-1)
    b = np.where(dot[:, None] < 0, -b, b)
    dot = np.abs(dot)
    theta = np.arccos(np.clip(dot, -1.0, 1.0))
    small = theta < 1e-6
    s = np.where(small, 1.0, np.sin(theta))
    wa = np.where(small, 1 - u, np.sin((1 - u) * theta) / s)
    wb = np.where(small, u, np.sin(u * theta) / s)
    q = wa[:, None] * a + wb[:, None] * b
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


@dataclass(frozen=True)
class Key:
    """A hand key: at `frame` the hand is at `grasp` (a pose relative to a part, with finger pose)."""

    frame: int
    grasp: Grasp


def object_track(obj: SyntheticObject, p: MotionParams, frames: np.ndarray) -> tuple[np.ndarray, ...]:
    """Object pose (T, 3), (T, 4) and hinge (T,), from the rest pose on the table."""
    c = obj.centre()
    # The canonical origin sits above the table so that the bottom face (canonical y = -height) is on it
    # and the bottom part's footprint is centred on the support box.
    foot = np.array(
        [0.5 * (obj.bottom.lo[0] + obj.bottom.hi[0]), -obj.height, 0.5 * (obj.bottom.lo[2] + obj.bottom.hi[2])]
    )
    origin = np.array([TABLE_CENTRE[0], TABLE_CENTRE[1], TABLE_TOP]) - REST_ROT @ foot
    centre0 = origin + REST_ROT @ c
    f = TIMELINE
    (l0, l1), (r0, r1), (d0, d1) = f["lift"], f["rotate"], f["put_down"]
    lift = track(frames, [(l0, 0.0), (l1, p.lift), (d0, p.lift), (d1, 0.0)])
    yaw = track(frames, [(r0, 0.0), (r1, p.yaw), (d0, p.yaw), (d1, 0.5 * p.yaw)])
    tilt = track(frames, [(r0, 0.0), (r1, p.tilt), (d0, p.tilt), (d1, 0.0)])
    (o0, o1), (c0, c1) = f["open"], f["close"]
    hinge = track(frames, [(o0, 0.0), (o1, p.lid), (c0, p.lid), (c1, 0.0)])
    cy, sy, ct, st = np.cos(yaw), np.sin(yaw), np.cos(tilt), np.sin(tilt)
    one, zero = np.ones_like(yaw), np.zeros_like(yaw)
    rz = np.stack([np.stack([cy, -sy, zero], -1), np.stack([sy, cy, zero], -1), np.stack([zero, zero, one], -1)], -2)
    rx = np.stack([np.stack([one, zero, zero], -1), np.stack([zero, ct, -st], -1), np.stack([zero, st, ct], -1)], -2)
    rot = rz @ rx @ REST_ROT  # (T, 3, 3): tilt about world x (the person's left-right), then yaw
    centre = centre0 + np.stack([zero, zero, lift], -1)
    pos = centre - np.einsum("tij,j->ti", rot, c)
    return pos, continuous(mat_to_quat(rot)), hinge


def hand_track(
    keys: list[Key], frames: np.ndarray, obj_pos: np.ndarray, obj_quat: np.ndarray, hinge: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Wrist positions (T, 3), rotations (T, 3, 3) and finger poses (T, 10) in the world."""
    i, u = _phase(frames, [k.frame for k in keys])
    j = np.minimum(i + 1, len(keys) - 1)
    pick = lambda attr: np.asarray([getattr(k.grasp, attr) for k in keys])  # noqa: E731
    pos, rot, q = pick("pos"), pick("rot"), pick("q")
    quat = mat_to_quat(rot)
    rel_pos = pos[i] + (pos[j] - pos[i]) * u[:, None]
    rel_rot = quat_to_mat(_slerp(quat[i], quat[j], u))
    fingers = q[i] + (q[j] - q[i]) * u[:, None]
    on_top = np.array([keys[a].grasp.ref == "top" and keys[b].grasp.ref == "top" for a, b in zip(i, j, strict=True)])
    part_q = np.where(on_top[:, None], quat_mul(obj_quat, hinge_quat(hinge)), obj_quat)
    part_r = quat_to_mat(part_q)
    wrist_pos = obj_pos + np.einsum("tij,tj->ti", part_r, rel_pos)
    return wrist_pos, part_r @ rel_rot, fingers


def script(obj: SyntheticObject, p: MotionParams, solver: Solver) -> tuple[dict[str, list[Key]], dict]:
    """The hand keys of both hands and the grasp frame ranges."""
    g = {name: solve_grasp(solver, obj, spec) for name, spec in grasp_specs(obj, p.lid, solver.hand).items()}
    end_l, end_r, under, lip = g["end_left"], g["end_right"], g["under_left"], g["lip_right"]
    pre = lambda x: x.backed_off("pre_" + x.name, p.pregrasp, open_pose(x))  # noqa: E731
    w = obj.half_width
    # The left hand's way from its end to below: out, down past the bottom face turning palm up, in, up.
    low_l = Grasp(
        "low_left",
        "left",
        "bottom",
        np.array([pre(under).pos[0], pre(under).pos[1], -w - 0.10]),
        under.rot,
        open_pose(under),
        under.normal,
    )
    # The right hand's way from its end to the lid's lip: out, forward and down turning palm up, in.
    front_r = Grasp(
        "front_right",
        "right",
        "bottom",
        pre(lip).pos + np.array([-0.04, -0.02, w + 0.06]),
        lip.rot,
        open_pose(lip),
        lip.normal,
    )
    lip_pre = lip.backed_off("pre_lip_right", p.pregrasp, lip.q, extra=np.array([-0.03, 0.0, 0.0]))
    lip_pre = Grasp(lip_pre.name, "right", "bottom", lip_pre.pos, lip_pre.rot, lip_pre.q, lip.normal)
    lip_bottom = Grasp(lip.name, "right", "bottom", lip.pos, lip.rot, lip.q, lip.normal)  # hinge 0: same frame
    lip_top = lip
    f, r, a, x = TIMELINE, RETREAT, AROUND, ACROSS
    lo, lb, ro, cl = f["left_off"], f["left_back"], f["right_off"], f["close"][1] + 1
    left = [
        Key(0, pre(end_l)), Key(f["grasp"], end_l), Key(lo, end_l), Key(lo + r, pre(end_l)), Key(lo + r + a, low_l),
        Key(lo + r + a + x, pre(under)), Key(f["left_under"], under), Key(lb, under), Key(lb + r, pre(under)),
        Key(lb + r + x, low_l), Key(lb + r + x + a, pre(end_l)), Key(f["left_end"], end_l), Key(f["release"], end_l),
        Key(f["release"] + 14, pre(end_l)),
    ]  # fmt: skip
    right = [
        Key(0, pre(end_r)), Key(f["grasp"], end_r), Key(ro, end_r), Key(ro + r, pre(end_r)), Key(ro + r + a, front_r),
        Key(ro + r + a + x, lip_pre), Key(f["right_lip"], lip_bottom), Key(f["right_lip"] + 1, lip_top),
        Key(cl - 1, lip_top), Key(cl, lip_bottom), Key(cl + r, lip_pre), Key(cl + r + x, front_r),
        Key(cl + r + x + a, pre(end_r)), Key(f["right_end"], end_r), Key(f["release"], end_r),
        Key(f["release"] + 14, pre(end_r)),
    ]  # fmt: skip
    held = {
        "left": [(f["grasp"], f["left_off"], "bottom"), (f["left_under"], f["left_back"], "bottom"),
                 (f["left_end"], f["release"], "bottom")],
        "right": [(f["grasp"], f["right_off"], "bottom"), (f["right_lip"], f["close"][1], "top"),
                  (f["right_end"], f["release"], "bottom")],
    }  # fmt: skip
    info = {"grasp_gaps": {k: v.gaps for k, v in g.items()}}
    return {"left": left, "right": right}, {"held": held, **info}


def generate(obj: SyntheticObject, p: MotionParams, hand: HandModel, clearance: float) -> Demonstration:
    """Generate the full demonstration of `obj`."""
    frames = np.arange(NUM_FRAMES)
    pos, quat, hinge = object_track(obj, p, frames)
    keys, info = script(obj, p, Solver(hand, clearance=clearance))
    joints, wq, verts = {}, {}, {}
    for side, k in keys.items():
        wpos, wrot, q = hand_track(k, frames, pos, quat, hinge)
        joints[side], verts[side] = hand.world(side, q, wpos, wrot)
        wq[side] = continuous(mat_to_quat(wrot))
    return Demonstration(pos, quat, hinge, joints, wq, verts, info["held"], p)
