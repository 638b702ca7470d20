"""Deterministic evaluation rollouts, shared by `src.eval.evaluate` and the evaluations during training.

Every world runs one episode over the whole clip with the virtual controllers off, nominal gravity and
friction and no early termination; a world that fails (object dropped, unstable) stops counting: its
later frames are failures at every ADD threshold.
"""

from __future__ import annotations

from collections.abc import Callable

import torch

from src.eval import metrics
from src.progress import Progress
from src.rl.conditions import Conditions
from src.rl.env import BimanualEnv


def evaluation_mode(env: BimanualEnv) -> None:
    """The evaluation's conditions (`Conditions.evaluation`): virtual controller off, nominal physics, whole
    episodes that end only when the object falls, a world fails or the clip ends."""
    env.set_conditions(Conditions.evaluation(env.num_envs, env.device))


@torch.no_grad()
def rollout(
    env: BimanualEnv, policy: Callable[[torch.Tensor], torch.Tensor] | None, progress: Progress | None = None
) -> tuple[torch.Tensor, torch.Tensor]:
    """One episode per world. Returns achieved object states (E, T, 8) and the alive mask (E, T).
    `progress` is told the frames stepped (the worlds step together)."""
    evaluation_mode(env)
    E, T = env.num_envs, env.T
    env.reset(torch.ones(E, dtype=torch.bool, device=env.device))
    achieved = torch.zeros(E, T, 8, device=env.device)
    alive = torch.ones(E, T, dtype=torch.bool, device=env.device)
    achieved[:, 0] = env.read().obj
    obs = env.observe()
    zeros = torch.zeros(E, env.act_dim, device=env.device)
    if progress is not None:
        progress.update(0)
    for t in range(1, T):
        action = policy(obs) if policy is not None else zeros
        obs, _, _, info = env.step(action)
        achieved[:, t] = info["obj"]
        alive[:, t] = alive[:, t - 1] & ~info["failed"]
        if progress is not None:
            progress.update(t)
    return achieved, alive


def score(
    achieved: torch.Tensor,
    alive: torch.Tensor,
    target: torch.Tensor,
    part_points: torch.Tensor,
    tau_max: float = metrics.TAU_MAX,
    num_thresholds: int = 101,
) -> dict[str, torch.Tensor]:
    """Per-part ADD (E, T, N), success curves (E, S) and ADD-AUC per episode (E,)."""
    add = metrics.add_per_part(achieved, target[None], part_points)
    frame = metrics.frame_add(add, alive)
    th = metrics.thresholds(num_thresholds, tau_max).to(achieved.device)
    return {
        "add": torch.where(alive[..., None], add, float("nan")),
        "thresholds": th,
        "success": metrics.success_curve(frame, th),
        "add_auc": metrics.add_auc(frame, tau_max),
    }
