"""The clipped PPO loss with the value and bounds losses, from one pass of the shared trunk.

The terms are TorchRL's `ClipPPOLoss` (advantages normalised per minibatch, or once over the batch as rl_games
does, log-ratio clipped to [log(1 - eps), log(1 + eps)],
the clipped value loss of squared errors weighted by `critic_coeff`, the entropy bonus) plus the bounds
loss on the action mean, as `src/rl/ppo.py` configures them; tests/test_loss.py checks that the losses and
their gradients equal TorchRL's on fixed batches. What differs is the work: TorchRL's loss runs the trunk
once for the actor and once more for the critic, and the bounds loss needed a third pass; its distribution
and entropy checks read values back to the host every minibatch. Here the trunk runs once (both heads on
one pass, as rl_games does) and nothing is read back.
"""

from __future__ import annotations

import math

import torch

from src.rl.settings import PPOConfig

ADV_EPS = torch.finfo(torch.float).resolution  # TorchRL's floor on the advantages' std
LOG_2PI_HALF = 0.5 + 0.5 * math.log(2 * math.pi)  # a normal's entropy is this + log(scale), per dimension


def normal_log_prob(a: torch.Tensor, loc: torch.Tensor, scale: torch.Tensor) -> torch.Tensor:
    """(N, A) actions under independent normals -> (N,) log prob, as torch.distributions computes it."""
    return (-((a - loc) ** 2) / (2 * scale**2) - scale.log() - math.log(math.sqrt(2 * math.pi))).sum(-1)


def normalize_advantages(adv: torch.Tensor) -> torch.Tensor:
    """Advantages of the whole batch, normalised once as rl_games does (`advantage_norm: batch`)."""
    return (adv - adv.mean()) / (adv.std() + 1e-8)


def bounds_loss(loc: torch.Tensor, bound: float = 1.1) -> torch.Tensor:
    """rl_games' penalty on action means outside +-bound: mean over samples of the summed squared excess."""
    return ((loc - bound).clamp(min=0) ** 2 + (-bound - loc).clamp(min=0) ** 2).sum(-1).mean()


def ppo_loss(
    loc: torch.Tensor,
    scale: torch.Tensor,
    value: torch.Tensor,
    mb: dict[str, torch.Tensor],
    cfg: PPOConfig,
) -> tuple[torch.Tensor, dict[str, torch.Tensor]]:
    """The total loss and its (detached) terms for one minibatch.

    loc, scale (M, A): the policy's current distribution; value (M, 1): the critic's normalised value;
    mb: action (M, A), action_log_prob (M,), advantage, value_target and state_value (M, 1) (the last two
    in the critic's normalised units; the advantages already normalised over the batch unless
    `cfg.advantage_norm` is minibatch)."""
    adv = mb["advantage"]
    if cfg.advantage_norm == "minibatch":  # else `normalize_advantages` did it over the whole batch
        adv = (adv - adv.mean()) / adv.std().clamp_min(ADV_EPS)
    log_prob = normal_log_prob(mb["action"], loc, scale)
    log_weight = (log_prob - mb["action_log_prob"]).unsqueeze(-1)  # (M, 1)
    clipped = log_weight.clamp(math.log1p(-cfg.clip), math.log1p(cfg.clip))
    gain = torch.minimum(log_weight.exp() * adv, clipped.exp() * adv)
    loss_actor = (-gain).mean()
    entropy = (LOG_2PI_HALF + scale.log()).sum(-1)  # (M,)
    loss_entropy = (-cfg.entropy * entropy).mean()
    target, old = mb["value_target"], mb["state_value"]
    loss_value = (target - value) ** 2
    if cfg.clip_value:
        v_clipped = old + (value - old).clamp(-cfg.clip, cfg.clip)
        loss_value = torch.maximum(loss_value, (target - v_clipped) ** 2)
    loss_critic = (0.5 * cfg.critic_coef * loss_value).mean()  # rl_games weighs (V - R)^2 / 2
    bounds = bounds_loss(loc) if cfg.bounds_coef > 0 else torch.zeros((), device=loc.device)
    total = loss_actor + loss_critic + loss_entropy + cfg.bounds_coef * bounds
    terms = {
        "loss_actor": loss_actor.detach(),
        "loss_critic": loss_critic.detach(),
        "kl": (mb["action_log_prob"] - log_prob).detach().mean(),
        "clip_fraction": (clipped != log_weight).float().mean().detach(),
        "entropy": entropy.detach().mean(),
    }
    return total, terms
