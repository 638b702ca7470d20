"""Observation terms (state-based), each a pure function returning (B, d); `observe` concatenates them.

Order and normalisation (the policy also normalises with running statistics, src/rl/ppo.py):
  per hand (left, then right):
    target error    PD target - q of the actuated joints                      (A)      rad | m
    joints          q mapped to [-1, 1] by the joint limits                   (J)
    joint velocity  qdot * qvel_scale                                          (J)
    keypoints       keypoint positions relative to the object base, world axes (3 Kp)   m
    wrist           wrist position relative to the object base (3), quat wxyz (4)
  object:
    pose            base position (3), base quat (4), top-part quat (4), hinge (1)
    error           to the next demo frame: position (3), rotation vector (3), hinge (1)
    velocity        angular (body frame) * ang_vel_scale (3), linear * lin_vel_scale (3), hinge rate (1)
  phase             2 t / T - 1                                                 (1)
  distances         nearest object-surface distance of each keypoint (`distance_links: keypoints`, the
                    reference's) or fingertip (`tips`), per part                  (2 * nd * N)   m
  contact forces    |F| * force_scale per (hand, part, link)                     (2 * N * K)
Non-finite values become 0 and everything is clipped to +-clip.
"""

from __future__ import annotations

import torch

from src import quat
from src.data.demo import HINGE_AXIS
from src.rl.settings import ObsScales


def top_quat(obj: torch.Tensor) -> torch.Tensor:
    """(B, 8) object state -> (B, 4) orientation of the top part."""
    return quat.mul(obj[:, 3:7], quat.about_axis(HINGE_AXIS, obj[:, 7]))


def to_object_frame(points: torch.Tensor, obj: torch.Tensor) -> torch.Tensor:
    """points (B, ..., 3) world -> object base frame, obj (B, 8)."""
    shape = (obj.shape[0],) + (1,) * (points.dim() - 2)
    p, q = obj[:, :3].view(*shape, 3), quat.conj(obj[:, 3:7]).view(*shape, 4)
    return quat.rotate(q, points - p)


def hand_terms(
    q: torch.Tensor,
    qd: torch.Tensor,
    q_act: torch.Tensor,
    target: torch.Tensor,
    lower: torch.Tensor,
    upper: torch.Tensor,
    keypoints: torch.Tensor,
    wrist: torch.Tensor,
    obj: torch.Tensor,
    s: ObsScales,
) -> torch.Tensor:
    """q, qd (B, 2, J); q_act, target (B, 2, A); lower, upper (2, J); keypoints (B, 2, Kp, 3); wrist (B, 2, 7)."""
    B = q.shape[0]
    base = obj[:, None, None, :3]
    parts = (
        target - q_act,
        2.0 * (q - lower) / (upper - lower).clamp_min(1e-6) - 1.0,
        qd * s.qvel,
        (keypoints - base).flatten(2),
        wrist[..., :3] - obj[:, None, :3],
        wrist[..., 3:],
    )
    return torch.cat(parts, dim=-1).reshape(B, -1)


def object_terms(obj: torch.Tensor, obj_vel: torch.Tensor, target: torch.Tensor, s: ObsScales) -> torch.Tensor:
    """obj (B, 8); obj_vel (B, 7) = linear (world), angular (body), hinge rate; target (B, 8)."""
    err_rot = quat.to_axis_angle(quat.mul(target[:, 3:7], quat.conj(obj[:, 3:7])))
    return torch.cat(
        (
            obj[:, :7],
            top_quat(obj),
            obj[:, 7:],
            target[:, :3] - obj[:, :3],
            err_rot,
            target[:, 7:] - obj[:, 7:],
            obj_vel[:, 3:6] * s.ang_vel,
            obj_vel[:, :3] * s.lin_vel,
            obj_vel[:, 6:],
        ),
        dim=-1,
    )


def surface_distances(points: torch.Tensor, obj: torch.Tensor, probes: torch.Tensor) -> torch.Tensor:
    """points (B, 2, nd, 3) world, obj (B, 8), probes (N, Pp, 3) canonical -> (B, 2 * nd * N) distances.

    The few points are moved into each part's frame (not the many probe points into the world), so each
    part is one matrix product against its fixed probes: |a - b|^2 = |a|^2 + |b|^2 - 2 a.b. That is 4-5x
    faster than a batched cdist on the CPU, and accurate to about 1e-3 mm at these scales.
    """
    B = obj.shape[0]
    local = to_object_frame(points, obj).flatten(1, 2)  # (B, 2 nd, 3) base frame
    q_top = quat.about_axis(HINGE_AXIS, obj[:, 7])  # (B, 4) top part in the base frame
    in_top = quat.rotate(quat.conj(q_top)[:, None], local)  # (B, 2 nd, 3) top part frame
    out = []
    for pts, part in ((local, probes[0]), (in_top, probes[1])):
        flat = pts.reshape(-1, 3)  # (B 2nd, 3)
        d2 = torch.addmm(part.square().sum(-1), flat, part.T, alpha=-2.0)  # (B 2nd, Pp) without |a|^2
        d2 = d2.amin(dim=-1) + flat.square().sum(-1)
        out.append(d2.clamp_min(0.0).sqrt().view(B, -1))
    return torch.stack(out, dim=-1).flatten(1)


def finalize(parts: list[torch.Tensor], clip: float) -> torch.Tensor:
    obs = torch.cat(parts, dim=-1)
    return torch.nan_to_num(obs, nan=0.0, posinf=0.0, neginf=0.0).clamp(-clip, clip)
