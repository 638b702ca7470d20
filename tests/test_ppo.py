"""PPO on TorchRL, with the settings of conf/rl/default.yaml, learns a small batched torch task (a point
reaching a random goal); value normalisation, the shared trunk and the state round trip."""

from __future__ import annotations

import dataclasses

import pytest
import torch

from src.app.env import ppo_config
from src.rl.ppo import PPO, RunningNorm
from src.rl.rollout import collect, make_buffer


@pytest.fixture
def reference(compose):
    """rl.ppo as users run it."""
    return ppo_config(compose())


class PointReach:
    """A real (tiny) batched task: move a 2-D point to a goal; reward exp(-5 d); 20-step episodes."""

    def __init__(self, n: int, seed: int = 0):
        self.num_envs, self.obs_dim, self.act_dim, self.device = n, 4, 2, torch.device("cpu")
        self.g = torch.Generator().manual_seed(seed)
        self.pos, self.goal, self.t = torch.zeros(n, 2), torch.zeros(n, 2), torch.zeros(n, dtype=torch.long)
        self.reset(torch.ones(n, dtype=torch.bool))

    def reset(self, mask):
        k = int(mask.sum())
        self.pos[mask] = torch.rand(k, 2, generator=self.g) * 2 - 1
        self.goal[mask] = torch.rand(k, 2, generator=self.g) * 2 - 1
        self.t[mask] = 0

    def observe(self):
        return torch.cat((self.pos, self.goal - self.pos), -1)

    def step(self, action):
        self.pos = self.pos + 0.1 * action.clamp(-1, 1)
        self.t += 1
        reward = torch.exp(-5 * (self.pos - self.goal).norm(dim=-1))
        done = self.t >= 20
        self.reset(done)
        return self.observe(), reward, done, {"reward": reward}


def test_running_norm_matches_batch_statistics():
    x = torch.randn(1000, 3) * torch.tensor([1.0, 5.0, 0.1]) + torch.tensor([2.0, -1.0, 0.0])
    n = RunningNorm(3, clip=100.0)
    for chunk in x.split(100):
        n.update(chunk)
    torch.testing.assert_close(n.mean, x.mean(0), atol=1e-4, rtol=0)
    torch.testing.assert_close(n.var, x.var(0, unbiased=False), atol=1e-3, rtol=1e-3)


def test_ppo_learns_point_reach(reference):
    torch.manual_seed(0)
    env = PointReach(64)
    cfg = dataclasses.replace(reference, hidden=(64, 64), epochs=4, lr=1e-3)
    ppo = PPO(env.obs_dim, env.act_dim, env.num_envs, cfg, env.device)
    buf, obs = make_buffer(env, 20), env.observe()
    means = []
    for _ in range(40):
        obs, infos = collect(env, ppo.act, buf, obs, ppo.reward_fn)
        means.append(torch.stack([i["reward"] for i in infos]).mean().item())
        stats = ppo.update(buf)
    assert {"loss_actor", "loss_critic", "kl", "lr"} <= stats.keys()
    assert sum(means[-5:]) / 5 > sum(means[:5]) / 5 + 0.15, means
    # value normalisation: the critic's statistics follow the (x 0.1 scaled) returns
    assert 0.0 < ppo.nets.value_stats.mean.item() < 2.0 and ppo.nets.value_stats.count > 1000


def test_reference_settings(reference):
    assert (reference.shared, reference.normalize_obs, reference.normalize_value, reference.clip_value) == (
        True,
        False,
        True,
        True,
    )
    assert (reference.init_log_std, reference.reward_scale, reference.minibatches, reference.critic_coef) == (
        0.0,
        0.1,
        2,
        4.0,
    )
    assert reference.mini_epochs(4096) == 5 and reference.mini_epochs(32) == 1 and reference.mini_epochs(12000) == 14
    ppo = PPO(4, 2, 8, dataclasses.replace(reference, hidden=(16, 8)), torch.device("cpu"))
    assert ppo.act(torch.zeros(1000, 4))[0].std().item() == pytest.approx(1.0, abs=0.1)  # initial std 1
    trunk = [m for m in ppo.nets.actor.modules() if isinstance(m, torch.nn.Linear)][0]
    assert any(p is trunk.weight for p in ppo.nets.critic.parameters())  # one trunk for both


def test_the_critic_loss_trains_the_shared_trunk(reference):
    env = PointReach(16)
    ppo = PPO(env.obs_dim, env.act_dim, env.num_envs, dataclasses.replace(reference, hidden=(16, 8)), env.device)
    buf, obs = make_buffer(env, 8), env.observe()
    collect(env, ppo.act, buf, obs, ppo.reward_fn)
    ppo.gae(buf)
    trunk = [m for m in ppo.nets.actor.modules() if isinstance(m, torch.nn.Linear)][0]
    out = ppo.loss(buf.reshape(-1))
    grad = torch.autograd.grad(out["loss_critic"], trunk.weight, allow_unused=True)[0]
    assert grad is not None and grad.abs().sum() > 0


def test_state_round_trip(reference):
    env = PointReach(8)
    cfg = dataclasses.replace(reference, hidden=(16,), normalize_obs=True)
    a = PPO(env.obs_dim, env.act_dim, env.num_envs, cfg, env.device)
    b = PPO(env.obs_dim, env.act_dim, env.num_envs, cfg, env.device)
    a.obs_norm.update(torch.randn(10, 4))
    a.nets.value_stats.update(torch.randn(10, 1))
    b.load_state_dict(a.state_dict())
    obs = torch.randn(5, 4)
    torch.testing.assert_close(a.act(obs, deterministic=True)[0], b.act(obs, deterministic=True)[0])
    torch.testing.assert_close(a.nets.value.module(obs), b.nets.value.module(obs))  # de-normalised values
