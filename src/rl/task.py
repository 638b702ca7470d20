"""The per-clip targets an episode follows, as device tensors (time-first, sides stacked left, right).

Built from the three artifacts of a (hand, clip): the demo (object states), the retarget (replayed robot
joints, keypoints, wrist poses) and the contacts. Object velocities come from finite differences of the
demo at the control rate (one demo frame per control step).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from src import quat
from src.artifacts import SIDES, Artifact
from src.sim.handmodel import HandModel


@dataclass
class TaskData:
    obj: torch.Tensor  # (T, 8) object pos, quat wxyz, hinge
    obj_vel: torch.Tensor  # (T, 7) linear (world), angular (world), hinge rate
    q_ref: torch.Tensor  # (T, 2, J) replayed hand joints
    q_ref_act: torch.Tensor  # (T, 2, A) their independent (actuated) joints
    kp_ref: torch.Tensor  # (T, 2, Kp, 3) replayed keypoints, world
    wrist_ref: torch.Tensor  # (T, 2, 7) replayed wrist poses
    contact_pos: torch.Tensor  # (T, 2, N, K, 3) demonstrated contact points, object base frame
    contact_valid: torch.Tensor  # (T, 2, N, K) bool
    part_points: torch.Tensor  # (N, P, 3) surface points, canonical frame
    probe_points: torch.Tensor  # (N, Pp, 3) the subset used for fingertip distances
    dt: float  # s per control step

    @property
    def num_frames(self) -> int:
        return self.obj.shape[0]

    @classmethod
    def from_artifacts(
        cls,
        demo: Artifact,
        retarget: Artifact,
        contacts: Artifact,
        hand: HandModel,
        dt: float,
        device: torch.device,
        probe_points: int = 300,
    ) -> TaskData:
        f = lambda a: torch.as_tensor(a, dtype=torch.float32, device=device)  # noqa: E731
        obj = torch.cat((f(demo["obj_pos"]), f(demo["obj_quat"]), f(demo["obj_hinge"])[:, None]), dim=-1)
        q_ref = torch.stack([f(retarget[f"{s}/qpos"]) for s in SIDES], dim=1)
        act_idx = [torch.as_tensor(sm.actuated_idx, device=device) for sm in hand.sides]
        q_ref_act = torch.stack([q_ref[:, i, idx] for i, idx in enumerate(act_idx)], dim=1)
        points = f(demo["part_points"])
        stride = max(1, points.shape[1] // probe_points)
        return cls(
            obj=obj,
            obj_vel=finite_difference_velocity(obj, dt),
            q_ref=q_ref,
            q_ref_act=q_ref_act,
            kp_ref=torch.stack([f(retarget[f"{s}/keypoints"]) for s in SIDES], dim=1),
            wrist_ref=torch.stack([f(retarget[f"{s}/wrist_pose"]) for s in SIDES], dim=1),
            contact_pos=torch.stack([f(contacts[f"{s}/pos"]) for s in SIDES], dim=1),
            contact_valid=torch.stack([torch.as_tensor(contacts[f"{s}/valid"], device=device) for s in SIDES], 1),
            part_points=points,
            probe_points=points[:, ::stride][:, :probe_points],
            dt=dt,
        )


def finite_difference_velocity(obj: torch.Tensor, dt: float) -> torch.Tensor:
    """(T, 8) states -> (T, 7) central-difference velocities (one-sided at the ends); angular in world frame."""
    T = obj.shape[0]
    if T < 2:
        return obj.new_zeros(T, 7)
    nxt = torch.cat((obj[1:], obj[-1:]))
    prv = torch.cat((obj[:1], obj[:-1]))
    span = torch.full((T, 1), 2 * dt, device=obj.device)
    span[0] = span[-1] = dt
    lin = (nxt[:, :3] - prv[:, :3]) / span
    ang = quat.to_axis_angle(quat.mul(nxt[:, 3:7], quat.conj(prv[:, 3:7]))) / span
    hinge = (nxt[:, 7:] - prv[:, 7:]) / span
    return torch.cat((lin, ang, hinge), dim=-1)
