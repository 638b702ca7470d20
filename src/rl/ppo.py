"""PPO on TorchRL: its actor/critic modules, GAE and clipped PPO loss, with an explicit update schedule.

What TorchRL does not have and rl_games (the reference) does, kept small here:
- `RunningNorm`, observation normalisation with running statistics (inside the networks, so checkpoints
  carry it);
- return-based reward normalisation (rewards divided by a running std of the discounted return), which
  plays the role of rl_games' value normalisation without changing TorchRL's loss;
- the KL-adaptive learning rate and the bounds loss on the action mean.
The rollout storage is a preallocated TensorDict of batch [num_envs, horizon] (time last, as GAE wants).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import torch
from tensordict import TensorDict
from tensordict.nn import AddStateIndependentNormalScale, TensorDictModule
from torch import nn
from torchrl.modules import MLP, IndependentNormal, ProbabilisticActor, ValueOperator
from torchrl.objectives import ClipPPOLoss
from torchrl.objectives.value import GAE


@dataclass
class PPOConfig:
    hidden: tuple[int, ...] = (512, 512, 256, 128)
    lr: float = 3e-4
    lr_min: float = 1e-6
    lr_max: float = 1e-2
    kl_target: float = 0.008  # adaptive lr: /1.5 above 2x, *1.5 below 0.5x
    gamma: float = 0.99
    lmbda: float = 0.95
    clip: float = 0.2
    entropy: float = 0.0
    critic_coef: float = 2.0
    epochs: int = 5
    minibatches: int = 4
    max_grad_norm: float = 1.0
    init_log_std: float = 0.0
    init_mean_scale: float = 0.01  # bound of the uniform init of the action-mean layer's weights
    bounds_coef: float = 1e-4
    normalize_obs: bool = True
    normalize_reward: bool = True
    clip_obs: float = 5.0

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> PPOConfig:
        known = {k: v for k, v in d.items() if k in cls.__dataclass_fields__}
        if "hidden" in known:
            known["hidden"] = tuple(known["hidden"])
        return cls(**known)


class RunningNorm(nn.Module):
    """Normalise inputs by running mean and std (parallel Welford update); statistics are buffers."""

    def __init__(self, size: int, clip: float = 5.0, enabled: bool = True):
        super().__init__()
        self.clip, self.enabled = clip, enabled
        self.register_buffer("mean", torch.zeros(size))
        self.register_buffer("var", torch.ones(size))
        self.register_buffer("count", torch.tensor(1e-4))

    @torch.no_grad()
    def update(self, x: torch.Tensor) -> None:
        x = x.reshape(-1, x.shape[-1])
        n = x.shape[0]
        mean, var = x.mean(0), x.var(0, unbiased=False)
        total = self.count + n
        delta = mean - self.mean
        # in place: TorchRL's loss holds references to these buffers, rebinding would detach them
        self.var.copy_((self.var * self.count + var * n + delta**2 * self.count * n / total) / total)
        self.mean += delta * n / total
        self.count.copy_(total)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if not self.enabled:
            return x
        return ((x - self.mean) / (self.var.sqrt() + 1e-8)).clamp(-self.clip, self.clip)


class ReturnNorm(nn.Module):
    """Running std of the discounted return per env; rewards are divided by it (not centred)."""

    def __init__(self, num_envs: int, gamma: float, enabled: bool = True):
        super().__init__()
        self.gamma, self.enabled = gamma, enabled
        self.stats = RunningNorm(1)
        self.register_buffer("ret", torch.zeros(num_envs), persistent=False)  # per env: not checkpointed

    @torch.no_grad()
    def forward(self, reward: torch.Tensor, done: torch.Tensor) -> torch.Tensor:
        """reward (N,), done (N,) bool -> scaled reward (N,)."""
        if not self.enabled:
            return reward
        self.ret.mul_(self.gamma).add_(reward)
        self.stats.update(self.ret[:, None])
        self.ret.masked_fill_(done, 0.0)
        return reward / (self.stats.var.sqrt() + 1e-8)


def make_actor_critic(
    obs_dim: int, act_dim: int, cfg: PPOConfig
) -> tuple[ProbabilisticActor, ValueOperator, RunningNorm]:
    norm = RunningNorm(obs_dim, clip=cfg.clip_obs, enabled=cfg.normalize_obs)
    actor_mlp = MLP(in_features=obs_dim, out_features=act_dim, num_cells=list(cfg.hidden), activation_class=nn.ELU)
    # a near-zero initial mean: the first policy follows the reference (hybrid wrist residuals of 0) instead
    # of a random offset that grows as the observation statistics settle
    last = actor_mlp[-1]
    nn.init.uniform_(last.weight, -cfg.init_mean_scale, cfg.init_mean_scale)
    nn.init.zeros_(last.bias)
    scale = AddStateIndependentNormalScale(act_dim, scale_lb=1e-4)
    nn.init.constant_(scale.state_independent_scale, cfg.init_log_std)  # exp mapping: log std
    actor = ProbabilisticActor(
        TensorDictModule(nn.Sequential(norm, actor_mlp, scale), in_keys=["observation"], out_keys=["loc", "scale"]),
        in_keys=["loc", "scale"],
        distribution_class=IndependentNormal,
        return_log_prob=True,
    )
    critic_mlp = MLP(in_features=obs_dim, out_features=1, num_cells=list(cfg.hidden), activation_class=nn.ELU)
    critic = ValueOperator(nn.Sequential(norm, critic_mlp), in_keys=["observation"])
    return actor, critic, norm


@dataclass
class PPO:
    """The learner: modules, loss, optimiser and the update; `act` serves the rollout."""

    obs_dim: int
    act_dim: int
    num_envs: int
    cfg: PPOConfig
    device: torch.device
    lr: float = field(init=False)

    def __post_init__(self) -> None:
        self.actor, self.critic, self.obs_norm = make_actor_critic(self.obs_dim, self.act_dim, self.cfg)
        self.actor.to(self.device)
        self.critic.to(self.device)
        self.return_norm = ReturnNorm(self.num_envs, self.cfg.gamma, self.cfg.normalize_reward).to(self.device)
        self.gae = GAE(gamma=self.cfg.gamma, lmbda=self.cfg.lmbda, value_network=self.critic, average_gae=False)
        self.loss = ClipPPOLoss(
            self.actor,
            self.critic,
            clip_epsilon=self.cfg.clip,
            entropy_coeff=self.cfg.entropy,
            critic_coeff=self.cfg.critic_coef,
            loss_critic_type="l2",
            normalize_advantage=True,
        )
        params = list(self.actor.parameters()) + [p for p in self.critic.parameters()]
        self.params = list({id(p): p for p in params}.values())
        self.lr = self.cfg.lr
        self.optim = torch.optim.Adam(self.params, lr=self.lr)

    @torch.no_grad()
    def act(self, obs: torch.Tensor, deterministic: bool = False) -> tuple[torch.Tensor, torch.Tensor]:
        """obs (N, O) -> raw action (N, A) (the env clips it) and its log prob (N,)."""
        loc, scale = self._loc_scale(obs)
        if deterministic:
            return loc, torch.zeros(obs.shape[0], device=obs.device)
        dist = IndependentNormal(loc, scale)
        a = dist.sample()
        return a, dist.log_prob(a)

    def _loc_scale(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        td = TensorDict({"observation": obs}, batch_size=obs.shape[:1])
        self.actor.get_dist_params(td)
        return td["loc"], td["scale"]

    def update(self, batch: TensorDict) -> dict[str, float]:
        """One PPO update on a rollout `batch` [N, T] with observation, action, action_log_prob, next/*."""
        with torch.no_grad():
            self.gae(batch)
        flat = batch.reshape(-1)
        n = flat.shape[0]
        mb = max(1, n // self.cfg.minibatches)
        stats: dict[str, list[torch.Tensor]] = {}
        for _ in range(self.cfg.epochs):
            perm = torch.randperm(n, device=flat.device)
            for i in range(0, n - mb + 1, mb):
                out = self._step(flat[perm[i : i + mb]])
                for k, v in out.items():
                    stats.setdefault(k, []).append(v)
            recent = stats["kl"][-self.cfg.minibatches :]
            self._adapt_lr(torch.stack(recent).mean().item())  # the one host sync per epoch
        # after the update: the loss must see the normaliser the rollout's log-probs were computed with
        self.obs_norm.update(batch["observation"])
        result = dict(zip(stats, torch.stack([torch.stack(v).mean() for v in stats.values()]).tolist(), strict=True))
        result["lr"] = self.lr
        return result

    def _step(self, mb: TensorDict) -> dict[str, torch.Tensor]:
        out = self.loss(mb)
        bounds = torch.zeros((), device=self.device)
        if self.cfg.bounds_coef > 0:
            loc, _ = self._loc_scale(mb["observation"])
            bounds = ((loc - 1.1).clamp(min=0) ** 2 + (-1.1 - loc).clamp(min=0) ** 2).sum(-1).mean()
        total = (
            out["loss_objective"] + out["loss_critic"] + out.get("loss_entropy", 0.0) + self.cfg.bounds_coef * bounds
        )
        self.optim.zero_grad(set_to_none=True)
        total.backward()
        grad = torch.nn.utils.clip_grad_norm_(self.params, self.cfg.max_grad_norm)
        self.optim.step()
        # detached device scalars: reading them here would stall the GPU once per value and minibatch
        return {
            "loss_actor": out["loss_objective"].detach(),
            "loss_critic": out["loss_critic"].detach(),
            "kl": out["kl_approx"].detach(),
            "clip_fraction": out["clip_fraction"].detach(),
            "entropy": out["entropy"].detach(),
            "grad_norm": grad.detach(),
        }

    def _adapt_lr(self, kl: float) -> None:
        if kl > 2.0 * self.cfg.kl_target:
            self._set_lr(max(self.cfg.lr_min, self.lr / 1.5))
        elif kl < 0.5 * self.cfg.kl_target:
            self._set_lr(min(self.cfg.lr_max, self.lr * 1.5))

    def _set_lr(self, lr: float) -> None:
        self.lr = lr
        for g in self.optim.param_groups:
            g["lr"] = lr

    def state_dict(self) -> dict[str, Any]:
        return {
            "actor": self.actor.state_dict(),
            "critic": self.critic.state_dict(),
            "return_norm": self.return_norm.state_dict(),
            "optim": self.optim.state_dict(),
            "lr": self.lr,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.actor.load_state_dict(state["actor"])
        self.critic.load_state_dict(state["critic"])
        self.return_norm.load_state_dict(state["return_norm"])
        self.optim.load_state_dict(state["optim"])
        self._set_lr(state["lr"])
