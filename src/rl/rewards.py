"""Reward terms as the reference release computes them (its envs/rewards.py), as pure functions.

Each term returns a (B,) tensor; the environment weights and sums them and logs each one.
    task       exp(-b_pos d_pos) exp(-b_rot d_rot) exp(-b_hinge (a - a*)^2 / 2),
               d_pos = ||p - p*||, d_rot = 2 asin(min(1, ||vec(q q*^-1)||))
    imitation  w_wrist * wrist + (1 - w_wrist) * keypoints:
               keypoints = mean over both hands' keypoints of exp(-b_kp ||k - k*||),
               wrist = mean over the hands of (exp(-b_wrot theta_w) + exp(-b_wpos d_w)) / 2
    bc         mean over the actuated joints of exp(-b_bc (target - q_ref)^2 / (2 range)): the PD target the
               action set against the replayed joints it was set around, range = the joint's (train-time) range
    contact    mean over (hand, part, robot link) of exp(-b_con D): D = ||c - c*|| (object frame) when both the
               policy and the demonstration touch, d_max when only one does, and also d_max when neither does
               (the reference's mask_zero_contact; with `mask_zero_contact=False`, the paper's text, 0)
Penalties: mean squared action, and the mean contact force above a threshold.
"""

from __future__ import annotations

import torch

from src import quat


def task_terms(
    pos: torch.Tensor,
    q: torch.Tensor,
    hinge: torch.Tensor,
    pos_t: torch.Tensor,
    q_t: torch.Tensor,
    hinge_t: torch.Tensor,
    betas: tuple[float, float, float],
) -> dict[str, torch.Tensor]:
    """Object tracking. pos (B, 3), q (B, 4) wxyz, hinge (B,), the same for the targets -> terms (B,)."""
    d_pos = (pos - pos_t).norm(dim=-1)
    d_rot = quat.angle_between(q, q_t)
    d_hinge = (hinge - hinge_t).abs()
    b_pos, b_rot, b_hinge = betas
    r_pos, r_rot = torch.exp(-b_pos * d_pos), torch.exp(-b_rot * d_rot)
    r_hinge = torch.exp(-b_hinge * 0.5 * d_hinge.square())
    return {
        "task": r_pos * r_rot * r_hinge,
        "task_pos": r_pos,
        "task_rot": r_rot,
        "task_hinge": r_hinge,
        "err_pos": d_pos,
        "err_rot": d_rot,
        "err_hinge": d_hinge,
    }


def keypoint_imitation(keypoints: torch.Tensor, reference: torch.Tensor, beta: float) -> torch.Tensor:
    """keypoints, reference (B, Kp, 3) (both hands stacked) -> (B,)."""
    return torch.exp(-beta * (keypoints - reference).norm(dim=-1)).mean(dim=-1)


def wrist_imitation(wrist: torch.Tensor, reference: torch.Tensor, beta_rot: float, beta_pos: float) -> torch.Tensor:
    """wrist, reference (B, H, 7) poses (pos, quat wxyz) -> (B,) mean over the hands."""
    theta = quat.angle_between(wrist[..., 3:], reference[..., 3:])
    d = (wrist[..., :3] - reference[..., :3]).norm(dim=-1)
    return (0.5 * (torch.exp(-beta_rot * theta) + torch.exp(-beta_pos * d))).mean(dim=-1)


def imitation(
    keypoints: torch.Tensor,
    kp_ref: torch.Tensor,
    wrist: torch.Tensor,
    wrist_ref: torch.Tensor,
    beta: float,
    wrist_betas: tuple[float, float],
    wrist_weight: float,
) -> torch.Tensor:
    """Keypoints (B, Kp, 3) and wrist poses (B, H, 7) against their references -> (B,)."""
    k = keypoint_imitation(keypoints, kp_ref, beta)
    if wrist_weight == 0.0:
        return k
    return wrist_weight * wrist_imitation(wrist, wrist_ref, *wrist_betas) + (1.0 - wrist_weight) * k


def behaviour_cloning(target: torch.Tensor, reference: torch.Tensor, span: torch.Tensor, beta: float) -> torch.Tensor:
    """PD targets and the reference joints (B, J) around which they were set, joint ranges (J,) -> (B,)."""
    err = 0.5 * (target - reference).square() / span.clamp(min=1e-6)
    return torch.exp(-beta * err).mean(dim=-1)


def contact(
    pos: torch.Tensor,
    valid: torch.Tensor,
    demo_pos: torch.Tensor,
    demo_valid: torch.Tensor,
    beta: float,
    d_max: float,
    mask_zero_contact: bool = True,
) -> torch.Tensor:
    """Contact matching.

    pos, demo_pos (B, H, N, K, 3) contact points in the object frame; valid, demo_valid (B, H, N, K) bool
    (H hands, N parts, K links) -> (B,).
    """
    d = (pos - demo_pos).norm(dim=-1)  # (B, H, N, K)
    neither = torch.full_like(d, d_max) if mask_zero_contact else torch.zeros_like(d)
    d = torch.where(valid & demo_valid, d, torch.where(valid ^ demo_valid, torch.full_like(d, d_max), neither))
    return torch.exp(-beta * d).flatten(1).mean(dim=-1)


def action_penalty(action: torch.Tensor) -> torch.Tensor:
    """action (B, A) in [-1, 1] -> (B,) mean square."""
    return action.square().mean(dim=-1)


def force_penalty(force: torch.Tensor, threshold: float) -> torch.Tensor:
    """force (B, M) contact force magnitudes (N) -> (B,) mean excess over `threshold`."""
    return (force - threshold).clamp(min=0.0).mean(dim=-1)
