"""PPO on TorchRL learns a small batched torch task (a point reaching a random goal)."""

from __future__ import annotations

import torch

from src.rl.ppo import PPO, PPOConfig, RunningNorm
from src.rl.rollout import collect, make_buffer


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


def test_ppo_learns_point_reach():
    torch.manual_seed(0)
    env = PointReach(64)
    cfg = PPOConfig(hidden=(64, 64), epochs=4, minibatches=4, init_log_std=-0.5, lr=1e-3)
    ppo = PPO(env.obs_dim, env.act_dim, env.num_envs, cfg, env.device)
    buf, obs = make_buffer(env, 20), env.observe()
    means = []
    for _ in range(40):
        obs, infos = collect(env, ppo.act, buf, obs, ppo.return_norm)
        means.append(torch.stack([i["reward"] for i in infos]).mean().item())
        stats = ppo.update(buf)
    assert {"loss_actor", "loss_critic", "kl", "lr"} <= stats.keys()
    assert sum(means[-5:]) / 5 > sum(means[:5]) / 5 + 0.15, means


def test_state_round_trip():
    env = PointReach(8)
    a = PPO(env.obs_dim, env.act_dim, env.num_envs, PPOConfig(hidden=(16,)), env.device)
    b = PPO(env.obs_dim, env.act_dim, env.num_envs, PPOConfig(hidden=(16,)), env.device)
    a.obs_norm.update(torch.randn(10, 4))
    b.load_state_dict(a.state_dict())
    obs = torch.randn(5, 4)
    torch.testing.assert_close(a.act(obs, deterministic=True)[0], b.act(obs, deterministic=True)[0])
