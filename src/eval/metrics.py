"""ADD and ADD-AUC for articulated objects, the project's success metric (paper appendix "Policy
Evaluation Setup", which the reference implementation never shipped).

Definition (one place, used by every method, the kinematic baseline included):
    parts:  the bottom part is posed by the object base pose (p, q); the top part by the base pose after a
            rotation by the hinge angle about the canonical -z axis through the origin (`pose_parts`,
            src/data/demo.py, with the other object conventions).
    ADD_{t,n} = mean_p || T_achieved(t, n) v_p - T_demo(t, n) v_p ||   over the surface points v_p of part n
    ADD_t     = mean_n ADD_{t,n}                                         (average over parts, then AUC)
    success(tau) = fraction of the T frames with ADD_t <= tau,  tau in [0, tau_max], tau_max = 0.10 m
    ADD-AUC   = (1 / tau_max) * integral_0^tau_max success(tau) d tau  =  mean_t max(0, 1 - ADD_t / tau_max)
A frame after an early termination has ADD = inf: it fails at every threshold. ADD-AUC lies in [0, 1] and
is 1 exactly for a perfect replay. Reported as the mean over episodes (and seeds) with its std.

A clip's floor (`static_floor`) is the ADD-AUC of leaving the object where it starts: achieved state = the
demo's first frame at every frame. A policy that moves nothing scores about this; results report it beside
every ADD-AUC.
"""

from __future__ import annotations

import torch

from src.data.demo import pose_parts

TAU_MAX = 0.10  # m


def add_per_part(achieved: torch.Tensor, target: torch.Tensor, part_points: torch.Tensor) -> torch.Tensor:
    """ADD per part. achieved, target (..., 8) = pos (3), quat wxyz (4), hinge (1) -> (..., N) metres."""
    a = pose_parts(achieved[..., :3], achieved[..., 3:7], achieved[..., 7], part_points)
    b = pose_parts(target[..., :3], target[..., 3:7], target[..., 7], part_points)
    return (a - b).norm(dim=-1).mean(dim=-1)


def frame_add(add_parts: torch.Tensor, alive: torch.Tensor) -> torch.Tensor:
    """(..., T, N) per-part ADD and (..., T) alive mask -> (..., T) ADD per frame, inf where not alive."""
    add = add_parts.mean(dim=-1)
    return torch.where(alive, add, torch.full_like(add, float("inf")))


def success_curve(add: torch.Tensor, thresholds: torch.Tensor) -> torch.Tensor:
    """(..., T) frame ADD, (S,) thresholds -> (..., S) fraction of frames with ADD <= threshold."""
    return (add[..., None, :] <= thresholds[:, None]).float().mean(dim=-1)


def add_auc(add: torch.Tensor, tau_max: float = TAU_MAX) -> torch.Tensor:
    """(..., T) frame ADD -> (...) area under the success curve on [0, tau_max], divided by tau_max."""
    return (1.0 - add / tau_max).clamp(min=0.0).mean(dim=-1)


def thresholds(num: int = 101, tau_max: float = TAU_MAX) -> torch.Tensor:
    """(S,) evenly spaced ADD thresholds from 0 to tau_max, for plotting and the eval artifact."""
    return torch.linspace(0.0, tau_max, num)


def static_floor(target: torch.Tensor, part_points: torch.Tensor, tau_max: float = TAU_MAX) -> float:
    """The clip's floor: ADD-AUC of the object held at its first demonstrated state for all T frames.

    target (T, 8) demonstrated object states (pos, quat wxyz, hinge), part_points (N, P, 3). Scored as an
    evaluation is (`src.app.evaluation.score`), with every frame alive. A simulated object left on its support
    settles by a fraction of a millimetre, so such a rollout scores slightly below this."""
    held = target[:1].expand_as(target)
    alive = torch.ones(target.shape[0], dtype=torch.bool, device=target.device)
    frame = frame_add(add_per_part(held, target, part_points), alive)
    return float(add_auc(frame, tau_max))
