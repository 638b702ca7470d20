"""Reward terms of the paper (section 4: task, imitation, behaviour cloning, contact) as pure functions.

Each term returns a (B,) tensor; the environment weights and sums them and logs each one. Distances:
    d_pos = ||p - p*||,  d_rot = 2 acos(|<q, q*>|),  d_hinge = |a - a*|
    r_task = exp(-b_pos d_pos) exp(-b_rot d_rot) exp(-b_hinge d_hinge)
    r_imi  = mean_k exp(-b_imi ||x_k - x*_k||)               over the keypoints of both hands
    r_bc   = mean_j exp(-b_bc |q_j - q*_j|)                    over the joints of both hands
    r_con  = mean_{hand, part, link} exp(-b_con D),  D = ||c - c*|| if both in contact, d_max if exactly one
             is, 0 if neither is
Penalties: mean squared action, and contact force above a threshold.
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
    r_pos, r_rot, r_hinge = (torch.exp(-b * d) for b, d in zip(betas, (d_pos, d_rot, d_hinge), strict=True))
    return {
        "task": r_pos * r_rot * r_hinge,
        "task_pos": r_pos,
        "task_rot": r_rot,
        "task_hinge": r_hinge,
        "err_pos": d_pos,
        "err_rot": d_rot,
        "err_hinge": d_hinge,
    }


def imitation(keypoints: torch.Tensor, reference: torch.Tensor, beta: float) -> torch.Tensor:
    """keypoints, reference (B, Kp, 3) (both hands stacked) -> (B,)."""
    return torch.exp(-beta * (keypoints - reference).norm(dim=-1)).mean(dim=-1)


def behaviour_cloning(q: torch.Tensor, reference: torch.Tensor, beta: float) -> torch.Tensor:
    """q, reference (B, J) joint positions of both hands -> (B,)."""
    return torch.exp(-beta * (q - reference).abs()).mean(dim=-1)


def contact(
    pos: torch.Tensor,
    valid: torch.Tensor,
    demo_pos: torch.Tensor,
    demo_valid: torch.Tensor,
    beta: float,
    d_max: float,
) -> torch.Tensor:
    """Contact matching.

    pos, demo_pos (B, H, N, K, 3) contact points in the object frame; valid, demo_valid (B, H, N, K) bool
    (H hands, N parts, K links) -> (B,).
    """
    d = (pos - demo_pos).norm(dim=-1)  # (B, H, N, K)
    d = torch.where(valid & demo_valid, d, torch.where(valid ^ demo_valid, torch.full_like(d, d_max), 0.0))
    return torch.exp(-beta * d).flatten(1).mean(dim=-1)


def action_penalty(action: torch.Tensor) -> torch.Tensor:
    """action (B, A) in [-1, 1] -> (B,) mean square."""
    return action.square().mean(dim=-1)


def force_penalty(force: torch.Tensor, threshold: float) -> torch.Tensor:
    """force (B, M) contact force magnitudes (N) -> (B,) mean excess over `threshold`."""
    return (force - threshold).clamp(min=0.0).mean(dim=-1)
