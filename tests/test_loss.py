"""Our PPO loss (src/rl/loss.py, one trunk pass) equals TorchRL's ClipPPOLoss with the bounds loss, as the
learner was configured before it, in value and gradient; GAE over the values the rollout kept equals
TorchRL's GAE evaluating the critic again."""

from __future__ import annotations

import dataclasses

import pytest
import torch
from tensordict import TensorDict
from torchrl.objectives import ClipPPOLoss
from torchrl.objectives.value import GAE

from src.app.env import ppo_config
from src.rl.loss import bounds_loss, normal_log_prob, normalize_advantages, ppo_loss
from src.rl.ppo import PPO
from src.rl.rollout import collect, make_buffer
from tests.test_ppo import PointReach


@pytest.fixture
def reference(compose):
    return ppo_config(compose())


def torchrl_loss(ppo: PPO) -> ClipPPOLoss:
    c = ppo.cfg
    return ClipPPOLoss(
        ppo.nets.actor,
        ppo.nets.critic,
        clip_epsilon=c.clip,
        entropy_coeff=c.entropy,
        critic_coeff=0.5 * c.critic_coef,
        loss_critic_type="l2",
        normalize_advantage=True,
        clip_value=c.clip if c.clip_value else None,
        functional=False,
    )


def fixed_batch(ppo: PPO, n: int = 256, seed: int = 0) -> dict[str, torch.Tensor]:
    """A minibatch as the update sees it: the rollout's actions and log probs under a slightly older policy."""
    g = torch.Generator().manual_seed(seed)
    obs = torch.randn(n, ppo.obs_dim, generator=g) * 2
    with torch.no_grad():
        loc, scale, value = ppo.nets.heads(obs)
    action = loc + scale * torch.randn(n, ppo.act_dim, generator=g) * 1.5
    action[:8] += 3.0  # means pushed out of +-1.1 for the bounds loss
    drift = 0.3 * torch.randn(n, generator=g)  # ratios on both sides of the clip
    return {
        "observation": obs,
        "action": action,
        "action_log_prob": normal_log_prob(action, loc, scale) + drift,
        "advantage": torch.randn(n, 1, generator=g) * 3 + 0.5,
        "value_target": value + torch.randn(n, 1, generator=g),
        "state_value": value + 0.4 * torch.randn(n, 1, generator=g),  # some beyond the value clip
    }


def grads(ppo: PPO, total: torch.Tensor) -> list[torch.Tensor]:
    ppo.optim.zero_grad(set_to_none=True)
    total.backward()
    return [p.grad.clone() if p.grad is not None else torch.zeros_like(p) for p in ppo.params]


@pytest.mark.parametrize(
    "change",
    [
        {},
        {"shared": False},
        {"clip_value": False},
        {"normalize_obs": True, "entropy": 0.01},
        {"bounds_coef": 0.0},
        {"advantage_norm": "batch"},  # advantages normalised beforehand; TorchRL then leaves them as they are
    ],
)
def test_loss_and_gradients_equal_torchrl(reference, change):
    torch.manual_seed(0)
    cfg = dataclasses.replace(reference, hidden=(32, 16), **{"advantage_norm": "minibatch", **change})
    ppo = PPO(6, 3, 16, cfg, torch.device("cpu"))
    ppo.nets.scale.state_independent_scale.data.uniform_(-0.5, 0.3)  # a learned std, not the initial 1
    if cfg.normalize_obs:
        ppo.obs_norm.update(torch.randn(500, 6) * 3 + 1)
    mb = fixed_batch(ppo)

    if cfg.advantage_norm == "batch":
        mb["advantage"] = normalize_advantages(mb["advantage"])
    td = TensorDict(dict(mb), batch_size=[len(mb["action"])])
    loss = torchrl_loss(ppo)
    loss.normalize_advantage = cfg.advantage_norm == "minibatch"
    out = loss(td)
    loc, _ = ppo._loc_scale(mb["observation"])  # the learner's former second actor pass
    theirs = out["loss_objective"] + out["loss_critic"] + out["loss_entropy"] + cfg.bounds_coef * bounds_loss(loc)
    g_theirs = grads(ppo, theirs)

    loc, scale, value = ppo.nets.heads(mb["observation"])
    ours, terms = ppo_loss(loc, scale, value, mb, cfg)
    g_ours = grads(ppo, ours)

    close = dict(rtol=1e-5, atol=1e-6)
    torch.testing.assert_close(ours, theirs, **close)
    torch.testing.assert_close(terms["loss_actor"], out["loss_objective"], **close)
    torch.testing.assert_close(terms["loss_critic"], out["loss_critic"], **close)
    torch.testing.assert_close(terms["kl"], out["kl_approx"], **close)
    torch.testing.assert_close(terms["entropy"], out["entropy"], **close)
    torch.testing.assert_close(terms["clip_fraction"], out["clip_fraction"], **close)
    assert 0.05 < terms["clip_fraction"] < 0.95  # the batch exercises the clip
    for a, b in zip(g_ours, g_theirs, strict=True):
        torch.testing.assert_close(a, b, rtol=1e-4, atol=1e-6)
    assert sum(g.abs().sum() for g in g_ours) > 0


def test_gae_over_kept_values_equals_torchrl_gae(reference):
    torch.manual_seed(1)
    env = PointReach(32)
    cfg = dataclasses.replace(reference, hidden=(32, 16), advantage_norm="minibatch")  # GAE's own advantages
    ppo = PPO(env.obs_dim, env.act_dim, env.num_envs, cfg, env.device)
    buf, obs = make_buffer(env, 30), env.observe()  # 30 steps: every world ends an episode at step 20
    obs, _ = collect(env, ppo.explore, buf, obs, ppo.reward_fn)
    assert buf["next", "done"].any()
    stats = ppo.nets.value_stats
    before = (stats.mean.clone(), stats.var.clone(), stats.count.clone())
    ours = ppo.advantages(buf, obs)
    mean, std = stats.mean.clone(), stats.std().clone()  # updated with the targets, which it normalised by

    stats.mean.copy_(before[0]), stats.var.copy_(before[1]), stats.count.copy_(before[2])
    theirs = buf.exclude("state_value").clone()  # the buffer as it was: GAE evaluates the critic
    theirs["next", "observation"] = torch.cat((buf["observation"][:, 1:], obs[:, None]), 1)  # as collected
    GAE(gamma=ppo.cfg.gamma, lmbda=ppo.cfg.lmbda, value_network=ppo.nets.value, average_gae=False)(theirs)
    torch.testing.assert_close(ours["advantage"], theirs["advantage"].reshape(-1, 1), rtol=1e-5, atol=1e-5)
    target = (theirs["value_target"].reshape(-1, 1) - mean) / std
    torch.testing.assert_close(ours["value_target"], target, rtol=1e-5, atol=1e-5)
