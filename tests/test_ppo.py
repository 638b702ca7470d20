"""PPO on TorchRL, with the settings of conf/rl/default.yaml, learns a small batched torch task (a point
reaching a random goal); value normalisation, the shared trunk and the state round trip."""

from __future__ import annotations

import dataclasses

import pytest
import torch

from src.app.env import ppo_config
from src.rl.loss import ppo_loss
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
        obs, infos = collect(env, ppo.explore, buf, obs, ppo.reward_fn)
        means.append(torch.stack([i["reward"] for i in infos]).mean().item())
        stats = ppo.update(buf, obs)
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
        4,  # minibatches of num_envs x 8 at horizon 32, on any machine
        4.0,
    )
    assert (reference.shuffle, reference.advantage_norm) == (False, "batch")
    assert reference.mini_epochs(4096) == 5 and reference.mini_epochs(32) == 1 and reference.mini_epochs(12000) == 14
    ppo = PPO(4, 2, 8, dataclasses.replace(reference, hidden=(16, 8)), torch.device("cpu"))
    assert ppo.act(torch.zeros(1000, 4))[0].std().item() == pytest.approx(1.0, abs=0.1)  # initial std 1
    trunk = [m for m in ppo.nets.actor.modules() if isinstance(m, torch.nn.Linear)][0]
    assert any(p is trunk.weight for p in ppo.nets.critic.parameters())  # one trunk for both


def test_gpu_preset_is_the_reference_epoch(compose, monkeypatch):
    """On a GPU: 4096 worlds x 32 steps (rl_games' horizon_length), minibatches of 4096 x 8 taken as
    contiguous slices, 5 mini-epochs, advantages normalised over the batch, 5000 epochs."""
    from omegaconf import OmegaConf

    monkeypatch.setattr(torch.cuda, "is_available", lambda: True)
    rl = OmegaConf.to_container(compose().rl, resolve=True)
    assert (rl["num_envs"], rl["horizon"], rl["max_epochs"]) == (4096, 32, 5000)
    ppo = rl["ppo"]
    assert rl["num_envs"] * rl["horizon"] // ppo["minibatches"] == 4096 * 8
    assert (ppo["shuffle"], ppo["advantage_norm"], ppo["epochs"]) == (False, "batch", "auto")


def test_minibatches_are_contiguous_slices_unless_shuffled(reference, monkeypatch):
    env = PointReach(16)
    seen: dict[bool, list[torch.Tensor]] = {}
    for shuffle in (False, True):
        cfg = dataclasses.replace(reference, hidden=(16,), epochs=2, minibatches=4, shuffle=shuffle)
        ppo = PPO(env.obs_dim, env.act_dim, env.num_envs, cfg, env.device)
        buf, obs = make_buffer(env, 8), env.observe()
        obs, _ = collect(env, ppo.explore, buf, obs, ppo.reward_fn)
        flat = buf["observation"].reshape(-1, env.obs_dim).clone()
        step = ppo._step
        got = seen[shuffle] = []
        monkeypatch.setattr(ppo, "_step", lambda mb, step=step, got=got: got.append(mb["observation"]) or step(mb))
        ppo.update(buf, obs)
        assert len(got) == 2 * 4
        if not shuffle:  # world-major order, as rl_games flattens (worlds, steps)
            for j, mb in enumerate(got):
                assert torch.equal(mb, flat[(j % 4) * 32 : (j % 4 + 1) * 32])
    assert not all(torch.equal(a, b) for a, b in zip(seen[True], seen[False], strict=True))


def test_advantages_are_normalised_over_the_batch(reference):
    env = PointReach(16)
    ppo = PPO(env.obs_dim, env.act_dim, env.num_envs, dataclasses.replace(reference, hidden=(16,)), env.device)
    buf, obs = make_buffer(env, 8), env.observe()
    obs, _ = collect(env, ppo.explore, buf, obs, ppo.reward_fn)
    adv = ppo.advantages(buf, obs)["advantage"]
    assert abs(adv.mean().item()) < 1e-5 and adv.std().item() == pytest.approx(1.0, abs=1e-4)


def test_the_critic_loss_trains_the_shared_trunk(reference):
    env = PointReach(16)
    cfg = dataclasses.replace(reference, hidden=(16, 8), bounds_coef=0.0)
    ppo = PPO(env.obs_dim, env.act_dim, env.num_envs, cfg, env.device)
    buf, obs = make_buffer(env, 8), env.observe()
    obs, _ = collect(env, ppo.explore, buf, obs, ppo.reward_fn)
    data = ppo.advantages(buf, obs)
    trunk = [m for m in ppo.nets.actor.modules() if isinstance(m, torch.nn.Linear)][0]
    loc, scale, value = ppo.nets.heads(data["observation"])
    total, _ = ppo_loss(loc.detach(), scale.detach(), value, data, cfg)  # the critic's part alone
    grad = torch.autograd.grad(total, trunk.weight, allow_unused=True)[0]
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


def test_the_kl_rule_adapts_the_rate_on_the_device(reference):
    """rl_games' rule: / 1.5 when the KL is above twice the target, x 1.5 below half of it, within
    [lr_min, lr_max]; the rate is a tensor the optimiser reads, so no value is read back to apply it."""
    cfg = dataclasses.replace(reference, hidden=(8,), lr=1e-3, lr_min=1e-6, lr_max=1e-2, kl_target=0.01)
    ppo = PPO(4, 2, 8, cfg, torch.device("cpu"))
    assert ppo.optim.param_groups[0]["lr"] is ppo.lr_t
    for kl, want in ((0.03, 1e-3 / 1.5), (0.001, 1e-3), (0.01, 1e-3), (0.001, 1.5e-3)):
        ppo._adapt_lr(torch.tensor(kl))
        assert ppo.lr == want
    ppo._set_lr(9e-3)
    ppo._adapt_lr(torch.tensor(0.0))
    assert ppo.lr == 1e-2  # at lr_max
    ppo._set_lr(1.2e-6)
    ppo._adapt_lr(torch.tensor(1.0))
    assert ppo.lr == 1e-6  # at lr_min


def test_a_loaded_learner_steps_with_its_own_rate(reference):
    """Loading an optimiser's state replaces its groups' rate by the saved number; the learner's rate
    tensor is linked again, so the KL rule still reaches the steps."""
    env = PointReach(8)
    cfg = dataclasses.replace(reference, hidden=(16,))
    a = PPO(env.obs_dim, env.act_dim, env.num_envs, cfg, env.device)
    b = PPO(env.obs_dim, env.act_dim, env.num_envs, cfg, env.device)
    buf, obs = make_buffer(env, 8), env.observe()
    obs, _ = collect(env, a.explore, buf, obs, a.reward_fn)
    a.update(buf, obs)
    state = a.state_dict()
    state["optim"]["param_groups"][0]["lr"] = 123.0  # as a checkpoint of a float rate holds it
    b.load_state_dict(state)
    assert b.optim.param_groups[0]["lr"] is b.lr_t and b.lr == a.lr
    b._adapt_lr(torch.tensor(1.0))
    assert b.optim.param_groups[0]["lr"].item() == b.lr < a.lr


def test_a_captured_learner_needs_cuda(reference):
    with pytest.raises(ValueError, match="records CUDA graphs"):
        PPO(4, 2, 8, dataclasses.replace(reference, hidden=(8,)), torch.device("cpu"), capture=True)
