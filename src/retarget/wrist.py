"""Where the robot wrist starts: the human wrist pose carried over to each robot hand's base frame.

The MANO wrist frame (a demo's `wrist_quat`) and a robot hand's base (origin) link frame have unrelated
axes, so a fixed rotation per hand side links them. It is derived from palm geometry, the part of both
hands that is rigid with the wrist:
    palm frame = (f, s, n): f from the wrist to the mean of the finger bases (MCP joints), s toward the
    index side (index base minus the outermost finger's base, made orthogonal to f), n = f x s.
Human: wrist joint 0 and the MCP joints of the fingers the robot has (MANO 1 index, 4 middle, 10 ring,
7 pinky). Robot: the origin link and, per finger, the first link that branches off the palm (found by
walking from each fingertip link up the kinematic tree), at the rest pose, in the origin-link frame.
Because the MCP joints are children of the MANO wrist only, the human palm frame is constant in the
MANO wrist frame; it is fitted over the clip (a rotation average) and its spread is reported. Then
    R_base(t) = R_mano(t) @ P_human_in_mano @ P_robot_in_base^T.
The same definition on both sides handles the mirror images: a left human hand maps to a left robot hand.

The six wrist joints (world x, y, z slides, then three hinges about world-fixed axes, chained) are then
solved from R_base(t) and the human wrist position: the hinge angles as Tait-Bryan angles of the hinge
axes (the branch closest to the previous frame, so the sequence has no flips), the slides so that the
origin link sits on the human wrist joint.
"""

from __future__ import annotations

import mujoco
import numpy as np
from scipy.spatial.transform import Rotation

from src.sim.handmodel import SideModel

TIP_TO_MCP = {17: 1, 18: 4, 19: 10, 20: 7}  # human fingertip index -> its MCP joint (index, middle, ring, pinky)
LATERAL_ORDER = (17, 18, 19, 20)  # index ... pinky: the lateral axis runs from the last present to the first


def palm_frame(wrist: np.ndarray, bases: np.ndarray) -> np.ndarray:
    """wrist (..., 3), finger bases (..., n, 3) ordered index -> outermost -> (..., 3, 3) columns f, s, n."""
    f = bases.mean(axis=-2) - wrist
    f = f / np.linalg.norm(f, axis=-1, keepdims=True)
    lat = bases[..., 0, :] - bases[..., -1, :]
    s = lat - (lat * f).sum(-1, keepdims=True) * f
    s = s / np.linalg.norm(s, axis=-1, keepdims=True)
    return np.stack([f, s, np.cross(f, s)], axis=-1)


def finger_tips(side: SideModel) -> list[tuple[int, str]]:
    """(human tip index, robot target link) of the non-thumb fingers, index first."""
    pairs = dict(zip(side.retarget.human_idx, side.retarget.target_links, strict=True))
    out = [(h, pairs[h]) for h in LATERAL_ORDER if h in pairs]
    if len(out) < 2:
        raise ValueError(f"{side.mjcf.name}: the retarget targets need at least two non-thumb fingertips")
    return out


def _chain(model: mujoco.MjModel, body: int) -> list[int]:
    out = [body]
    while out[-1] != 0:
        out.append(int(model.body_parentid[out[-1]]))
    return out


def robot_palm(side: SideModel) -> np.ndarray:
    """(3, 3) the robot palm frame at the rest pose, in the origin-link frame."""
    m = mujoco.MjModel.from_xml_path(str(side.mjcf))
    d = mujoco.MjData(m)
    d.qpos[:] = side.rest_qpos
    mujoco.mj_kinematics(m, d)
    chains = [_chain(m, m.body(link).id) for _, link in finger_tips(side)]
    common = [b for b in chains[0] if all(b in c for c in chains[1:])]
    palm = common[0]  # the lowest common ancestor of the fingertips
    bases = np.stack([d.xpos[c[c.index(palm) - 1]] for c in chains])  # (n, 3) first link off the palm
    o = m.body(side.retarget.origin_link).id
    R_o, p_o = d.xmat[o].reshape(3, 3), d.xpos[o]
    P = palm_frame(p_o, bases)
    return R_o.T @ P


def human_palm(joints: np.ndarray, side: SideModel) -> np.ndarray:
    """joints (T, 21, 3) -> (T, 3, 3) human palm frames (world) over the fingers the robot has."""
    mcp = [TIP_TO_MCP[h] for h, _ in finger_tips(side)]
    return palm_frame(joints[:, 0], joints[:, mcp])


def rotation_mean(R: np.ndarray) -> np.ndarray:
    """Chordal L2 mean of rotations (T, 3, 3) -> (3, 3)."""
    u, _, vt = np.linalg.svd(R.sum(axis=0))
    d = np.sign(np.linalg.det(u @ vt))
    return u @ np.diag([1.0, 1.0, d]) @ vt


def base_rotations(joints: np.ndarray, wrist_quat: np.ndarray, side: SideModel, mode: str = "mano"):
    """World rotations (T, 3, 3) of the robot origin link, and the alignment's spread (deg, max over frames).

    mode "mano": R_mano(t) @ fitted alignment (uses wrist_quat); "palm": from the human palm frame of each
    frame directly (ignores wrist_quat; for sources whose wrist orientation is missing or unreliable).
    """
    P_h = human_palm(joints, side)  # (T, 3, 3)
    P_r = robot_palm(side)
    if mode == "palm":
        return P_h @ P_r.T, 0.0
    if mode != "mano":
        raise ValueError(f"retarget.wrist_init must be mano or palm, got '{mode}'")
    R_m = Rotation.from_quat(np.asarray(wrist_quat, np.float64), scalar_first=True).as_matrix()  # (T, 3, 3)
    local = np.swapaxes(R_m, -1, -2) @ P_h  # palm in the MANO frame, constant for a consistent source
    A = rotation_mean(local)
    spread = Rotation.from_matrix(np.swapaxes(local, -1, -2) @ A).magnitude().max()
    return R_m @ A @ P_r.T, float(np.degrees(spread))


def _axis_letter(axis: np.ndarray) -> tuple[str, float]:
    k = int(np.argmax(np.abs(axis)))
    if not np.isclose(abs(axis[k]), 1.0) or np.count_nonzero(np.abs(axis) > 1e-9) != 1:
        raise ValueError(f"wrist hinge axis {axis} is not a coordinate axis")
    return "XYZ"[k], float(np.sign(axis[k]))


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


def hinge_angles(R_rot: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """Angles (T, 3) of three chained hinges about fixed coordinate `axes` (3, 3) with product R_rot (T, 3, 3).

    Of the two Tait-Bryan solutions the first frame takes the one with the smaller angles and each later
    frame the one closest to its predecessor, unwrapped onto it, so the sequence is continuous.
    """
    letters, signs = zip(*(_axis_letter(a) for a in axes), strict=True)
    if len(set(letters)) != 3:
        raise ValueError(f"wrist hinge axes {axes.tolist()} are not three different axes")
    e1 = Rotation.from_matrix(R_rot).as_euler("".join(letters))  # (T, 3) intrinsic, middle in [-pi/2, pi/2]
    e2 = np.stack([e1[:, 0] + np.pi, np.pi - e1[:, 1], e1[:, 2] + np.pi], axis=-1)
    sols = np.stack([e1, e2], axis=1) * np.asarray(signs)  # (T, 2, 3) joint angles
    sols = _wrap(sols)
    out = np.empty((len(R_rot), 3))
    prev = sols[0, np.argmin(np.abs(sols[0]).sum(-1))]
    for t in range(len(R_rot)):
        cand = prev + _wrap(sols[t] - prev)  # (2, 3) each branch unwrapped onto the previous frame
        prev = cand[np.argmin(np.abs(cand - prev).sum(-1))]
        out[t] = prev
    return out
