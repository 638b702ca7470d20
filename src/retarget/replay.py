"""Object-aware replay of the kinematic result, penetration measurement and free-space tracking.

Replay (paper appendix "Object-aware Retargeting Post-processing"): the environment's own scene with one
world per demo frame. Every world starts at its frame's kinematic joints with the object at its frame's
demonstrated state; for `steps` physics steps the object is pinned there (its qpos and qvel written back
before each step) while the hands' PD actuators hold the kinematic joints as targets, so contacts push
penetrating links out and the controllers keep the rest of the pose. The frames are independent worlds of
one batched backend (MuJoCo Warp on a GPU, `mujoco.rollout` threads on the CPU). What is read at the end:
joints, keypoint sites, wrist site pose and collision-link centres (kinematics of the final state).

Penetration: the deepest hand-object contact (MuJoCo's contact distance, negative = overlap) of a state,
from C MuJoCo's collision detection on each frame.

Tracking: one world without the object plays the kinematic trajectory as PD targets, one demo frame per
control step (the environment's rate), from the first frame; the error after each step against the target
of that step says whether the gains follow the demonstration's speed (the reference tuned gains on this).
"""

from __future__ import annotations

import copy
import time
from dataclasses import dataclass

import mujoco
import numpy as np
import torch

from src.errors import StageError
from src.sim.backends import make_backend
from src.sim.handmodel import HandModel
from src.sim.layout import SceneLayout, initial_qpos


def stiffer_wrists(model: mujoco.MjModel, layout: SceneLayout, hand: HandModel, scale: float) -> mujoco.MjModel:
    """A copy of `model` whose wrist actuators (translation and rotation) have kp and kv times `scale`."""
    out = copy.deepcopy(model)
    for i, sm in enumerate(hand.sides):
        for j, group in enumerate(sm.groups):
            if group != "finger":
                a = int(layout.ctrl[i, j])
                out.actuator_gainprm[a, 0] *= scale
                out.actuator_biasprm[a, 1:3] *= scale
    return out


@dataclass
class SideReplay:
    qpos: np.ndarray  # (T, J)
    keypoints: np.ndarray  # (T, Kp, 3)
    wrist_pose: np.ndarray  # (T, 7) pos + wxyz
    link_pos: np.ndarray  # (T, K, 3)


def replay(
    hand: HandModel,
    model: mujoco.MjModel,
    layout: SceneLayout,
    q_kin: np.ndarray,
    obj: np.ndarray,
    steps: int,
    backend: str,
    wrist_gain_scale: float = 1.0,
) -> tuple[np.ndarray, float]:
    """Physics replay of q_kin (T, 2, J) with the object pinned at obj (T, 8) -> joints (T, 2, J), seconds.
    `wrist_gain_scale`: the wrist servos' kp and kv times this (on a copy of the model)."""
    t0 = time.perf_counter()
    if wrist_gain_scale != 1.0:
        model = stiffer_wrists(model, layout, hand, wrist_gain_scale)
    T = q_kin.shape[0]
    states = initial_qpos(model, layout, q_kin, obj)  # (T, nq)
    b = make_backend(model, T, backend, substeps=1, qpos_init=states[0])
    L = layout.to(b.device)
    qpos0 = torch.as_tensor(states, dtype=b.qpos.dtype, device=b.device)
    b.reset(torch.ones(T, dtype=torch.bool, device=b.device), qpos0, torch.zeros_like(b.qvel))
    act = np.stack([q_kin[:, i, sm.actuated_idx] for i, sm in enumerate(hand.sides)], axis=1)  # (T, 2, A)
    targets = torch.as_tensor(act.reshape(T, -1), dtype=b.ctrl.dtype, device=b.device)
    pin = torch.as_tensor(obj, dtype=b.qpos.dtype, device=b.device)
    bad = torch.zeros(T, dtype=torch.bool, device=b.device)
    for _ in range(steps):
        b.ctrl[:, L.ctrl.flatten()] = targets  # a reset clears the inputs; write them every step
        b.qpos[:, L.obj_qpos] = pin
        b.qvel[:, L.obj_qvel] = 0.0
        b.step()
        bad |= b.unstable().to(bad.device)
    q = b.qpos[:, L.qpos.flatten()].double().cpu().numpy().reshape(T, 2, -1)
    bad = bad.cpu().numpy() | ~np.isfinite(q).all(axis=(1, 2))
    if bad.any():  # never cache a retarget built from exploded physics
        frames = np.flatnonzero(bad)
        shown = ", ".join(map(str, frames[:10])) + (", ..." if len(frames) > 10 else "")
        raise StageError(
            f"retarget replay diverged in {len(frames)} of {T} frames ({shown}): the physics is unstable "
            "(check sim.timestep and the hand's gains); nothing was written"
        )
    if hasattr(b, "close"):
        b.close()
    return q, time.perf_counter() - t0


def read_frames(hand: HandModel, model: mujoco.MjModel, qpos: np.ndarray) -> dict[str, SideReplay]:
    """Kinematics of states qpos (T, nq): per side joints, keypoints, wrist pose, link centres."""
    d = mujoco.MjData(model)
    sites = {
        sm.side: (
            [model.site(f"{sm.side}/{s}").id for s in sm.keypoint_sites],
            model.site(f"{sm.side}/{sm.wrist_site}").id,
            [model.site(f"{sm.side}/{s}").id for s in sm.link_centre_sites],
            [model.joint(f"{sm.side}/{j}").qposadr[0] for j in sm.joints],
        )
        for sm in hand.sides
    }
    T = qpos.shape[0]
    out = {
        sm.side: SideReplay(
            qpos=np.zeros((T, sm.dof)),
            keypoints=np.zeros((T, len(sm.keypoint_sites), 3)),
            wrist_pose=np.zeros((T, 7)),
            link_pos=np.zeros((T, len(sm.link_centre_sites), 3)),
        )
        for sm in hand.sides
    }
    quat = np.zeros(4)
    for t in range(T):
        d.qpos[:] = qpos[t]
        mujoco.mj_kinematics(model, d)
        for side, (kp, wr, lc, qa) in sites.items():
            o = out[side]
            o.qpos[t] = qpos[t, qa]
            o.keypoints[t] = d.site_xpos[kp]
            mujoco.mju_mat2Quat(quat, d.site_xmat[wr])
            o.wrist_pose[t, :3], o.wrist_pose[t, 3:] = d.site_xpos[wr], quat
            o.link_pos[t] = d.site_xpos[lc]
    return out


def penetration(model: mujoco.MjModel, qpos: np.ndarray) -> dict[str, np.ndarray]:
    """Deepest hand-object overlap per frame and side (T,) in metres (0 when none), states qpos (T, nq)."""
    d = mujoco.MjData(model)
    side_of = {}
    for b in range(model.nbody):
        name = model.body(b).name
        for part in ("left", "right", "object"):
            if name.startswith(part + "/"):
                side_of[b] = part
    geom_part = np.array([side_of.get(int(model.geom_bodyid[g]), "") for g in range(model.ngeom)])
    out = {"left": np.zeros(len(qpos)), "right": np.zeros(len(qpos))}
    for t in range(len(qpos)):
        d.qpos[:] = qpos[t]
        mujoco.mj_fwdPosition(model, d)
        for c in d.contact[: d.ncon]:
            a, b = geom_part[c.geom1], geom_part[c.geom2]
            if "object" in (a, b) and a != b:
                side = b if a == "object" else a
                if side in out:
                    out[side][t] = max(out[side][t], -float(c.dist))
    return out


def tracking(
    hand: HandModel, model: mujoco.MjModel, layout: SceneLayout, q_kin: np.ndarray, substeps: int
) -> dict[str, dict[str, float]]:
    """Free-space PD tracking of q_kin (T, 2, J), one frame per control step; errors per side and group."""
    T = q_kin.shape[0]
    # one world stepped frame by frame with a read-back each: C MuJoCo beats a GPU there (0.08 s on a 2-core
    # CPU against 35 s on an H100 for the long clip, most of it compiling kernels for this one use)
    b = make_backend(model, 1, "cpu", substeps=substeps)
    L = layout.to(b.device)
    q0 = torch.as_tensor(initial_qpos(model, layout, q_kin[:1], None), dtype=b.qpos.dtype, device=b.device)
    b.reset(torch.ones(1, dtype=torch.bool, device=b.device), q0, torch.zeros_like(b.qvel))
    act = np.stack([q_kin[:, i, sm.actuated_idx] for i, sm in enumerate(hand.sides)], axis=1)  # (T, 2, A)
    reached = np.zeros_like(q_kin)
    reached[0] = q_kin[0]
    for t in range(1, T):
        b.ctrl[:, L.ctrl.flatten()] = torch.as_tensor(act[t].reshape(1, -1), dtype=b.ctrl.dtype, device=b.device)
        b.step()
        reached[t] = b.qpos[0, L.qpos.flatten()].double().cpu().numpy().reshape(2, -1)
    if hasattr(b, "close"):
        b.close()
    full = initial_qpos(model, layout, reached, None)
    want = initial_qpos(model, layout, q_kin, None)
    got_f, want_f = read_frames(hand, model, full), read_frames(hand, model, want)
    out = {}
    for i, sm in enumerate(hand.sides):
        err = np.abs(reached[:, i] - q_kin[:, i])[1:]  # (T-1, J)
        groups = np.array(
            [{"wrist_trans": "wrist_trans", "wrist_rot": "wrist_rot"}.get(g, "finger") for g in sm.groups]
        )
        act_err = err[:, sm.actuated_idx]
        tips = [sm.keypoint_sites.index(s) for s in sm.tip_sites]
        tip = np.linalg.norm(got_f[sm.side].keypoints[1:, tips] - want_f[sm.side].keypoints[1:, tips], axis=-1)
        res = {"tip_mean_mm": float(tip.mean() * 1000), "tip_max_mm": float(tip.max() * 1000)}
        for g, scale, unit in (("finger", 1.0, "rad"), ("wrist_rot", 1.0, "rad"), ("wrist_trans", 1000.0, "mm")):
            e = act_err[:, groups == g] * scale
            if e.size:
                res[f"{g}_mean_{unit}"] = float(e.mean())
                res[f"{g}_max_{unit}"] = float(e.max())
        out[sm.side] = res
    return out
