"""PPO on TorchRL's modules and GAE with a clipped PPO loss of our own (src/rl/loss.py, equal to TorchRL's
`ClipPPOLoss` with the bounds loss), set up as the reference's rl_games trains.

As rl_games' a2c_continuous with the reference's settings:
- one ELU trunk shared by the actor and the critic (`shared`; rl_games `separate: False`), a state-independent
  learned log std starting at `init_log_std` (0: std 1);
- rewards x `reward_scale` (0.1) before the returns; value normalisation (`normalize_value`): the critic
  learns returns normalised by their running mean and std, GAE sees its output de-normalised;
- the clipped value loss, weighted by `critic_coef` on (V - R)^2 / 2; advantages normalised over the batch;
- minibatches of num_envs x 8 taken as contiguous slices, one pass of the shared trunk each;
- the KL-adaptive learning rate and the bounds loss on the action mean;
- `epochs: auto` mini-epochs: max(1, int(5 num_envs / 4096)).
Inputs are not normalised unless `normalize_obs` (a running mean and std inside the networks, so checkpoints
carry it). `normalize_return` is the project's former reward normalisation (rewards divided by a running std of
the discounted return). The rollout storage is a preallocated TensorDict of batch [num_envs, horizon].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import torch
from tensordict import TensorDict
from tensordict.nn import AddStateIndependentNormalScale, TensorDictModule
from torch import nn
from torchrl.modules import MLP, IndependentNormal, ProbabilisticActor, ValueOperator
from torchrl.objectives.value.functional import generalized_advantage_estimate

from src.rl.loss import normal_log_prob, normalize_advantages, ppo_loss
from src.rl.settings import ADVANTAGE_NORMS, PPOConfig
from src.rl.update_graph import CapturedSteps

STATS = ("loss_actor", "loss_critic", "kl", "clip_fraction", "entropy", "grad_norm")  # an update's statistics
KL = STATS.index("kl")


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
        # in place: the modules and a captured rollout (src/rl/graphed.py) hold these buffers' addresses
        self.var.copy_((self.var * self.count + var * n + delta**2 * self.count * n / total) / total)
        self.mean += delta * n / total
        self.count.copy_(total)

    def std(self) -> torch.Tensor:
        return (self.var + 1e-5).sqrt()

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if not self.enabled:
            return x
        return ((x - self.mean) / (self.var.sqrt() + 1e-8)).clamp(-self.clip, self.clip)


class ReturnNorm(nn.Module):
    """Reward shaping for learning: x `scale`, then (with `normalize`) divided by a running std of the
    discounted return per env (the former default)."""

    def __init__(self, num_envs: int, gamma: float, scale: float = 1.0, normalize: bool = False):
        super().__init__()
        self.gamma, self.scale, self.normalize = gamma, scale, normalize
        self.stats = RunningNorm(1)
        self.register_buffer("ret", torch.zeros(num_envs), persistent=False)  # per env: PPO.state_dict saves it

    @torch.no_grad()
    def forward(self, reward: torch.Tensor, done: torch.Tensor) -> torch.Tensor:
        """reward (N,), done (N,) bool -> reward for learning (N,)."""
        reward = reward * self.scale
        if not self.normalize:
            return reward
        self.ret.mul_(self.gamma).add_(reward)
        self.stats.update(self.ret[:, None])
        self.ret.masked_fill_(done, 0.0)
        return reward / (self.stats.var.sqrt() + 1e-8)


class Denormalize(nn.Module):
    """The critic head's normalised value -> the value in reward units (running mean and std of returns)."""

    def __init__(self, stats: RunningNorm, enabled: bool):
        super().__init__()
        self.stats, self.enabled = stats, enabled

    def forward(self, v: torch.Tensor) -> torch.Tensor:
        return v * self.stats.std() + self.stats.mean if self.enabled else v


def sample_normal(loc: torch.Tensor, scale: torch.Tensor) -> torch.Tensor:
    """What torch.normal(loc, scale) draws (standard normals, times scale, plus loc), without its check that
    every std is >= 0, which reads a value back to the host."""
    return torch.randn_like(loc).mul_(scale).add_(loc)


@dataclass
class Networks:
    actor: ProbabilisticActor
    critic: ValueOperator  # normalised values
    value: ValueOperator  # de-normalised values
    obs_norm: RunningNorm
    value_stats: RunningNorm
    # the same layers, for `heads`: the trunks (one module when shared), the mean and scale, the value head
    actor_trunk: nn.Module
    critic_trunk: nn.Module
    mean: nn.Linear
    scale: AddStateIndependentNormalScale
    value_head: nn.Linear
    denormalize: Denormalize

    def heads(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """obs (N, O) -> the action mean and std (N, A) and the normalised value (N, 1), from one pass of a
        shared trunk (what `actor` and `critic` compute, each with its own pass)."""
        h = self.actor_trunk(obs)
        loc, scale = self.scale(self.mean(h))
        v = self.value_head(h if self.critic_trunk is self.actor_trunk else self.critic_trunk(obs))
        return loc, scale, v


def make_networks(obs_dim: int, act_dim: int, cfg: PPOConfig) -> Networks:
    norm = RunningNorm(obs_dim, clip=cfg.clip_obs, enabled=cfg.normalize_obs)
    *body, width = cfg.hidden

    def trunk() -> nn.Module:
        mlp = MLP(obs_dim, width, num_cells=body, activation_class=nn.ELU, activate_last_layer=True)
        return nn.Sequential(norm, mlp)

    actor_trunk = trunk()
    critic_trunk = actor_trunk if cfg.shared else trunk()
    mean = nn.Linear(width, act_dim)
    # a near-zero initial mean: the first policy follows the reference (hybrid wrist residuals of 0)
    nn.init.uniform_(mean.weight, -cfg.init_mean_scale, cfg.init_mean_scale)
    nn.init.zeros_(mean.bias)
    scale = AddStateIndependentNormalScale(act_dim, scale_lb=1e-4)
    nn.init.constant_(scale.state_independent_scale, cfg.init_log_std)  # exp mapping: log std
    actor = ProbabilisticActor(
        TensorDictModule(nn.Sequential(actor_trunk, mean, scale), in_keys=["observation"], out_keys=["loc", "scale"]),
        in_keys=["loc", "scale"],
        distribution_class=IndependentNormal,
        return_log_prob=True,
    )
    value_head = nn.Linear(width, 1)
    head = nn.Sequential(critic_trunk, value_head)
    stats = RunningNorm(1)
    denormalize = Denormalize(stats, cfg.normalize_value)
    critic = ValueOperator(head, in_keys=["observation"])
    value = ValueOperator(nn.Sequential(head, denormalize), in_keys=["observation"])
    return Networks(actor, critic, value, norm, stats, actor_trunk, critic_trunk, mean, scale, value_head, denormalize)


@dataclass
class PPO:
    """The learner: modules, loss, optimiser and the update; `explore` serves the rollout, `act` evaluations."""

    obs_dim: int
    act_dim: int
    num_envs: int
    cfg: PPOConfig
    device: torch.device
    capture: bool = False  # the minibatch steps replayed from CUDA graphs (src/rl/update_graph.py; CUDA only)

    def __post_init__(self) -> None:
        c = self.cfg
        if c.advantage_norm not in ADVANTAGE_NORMS:
            raise ValueError(f"rl.ppo.advantage_norm '{c.advantage_norm}' is not one of {', '.join(ADVANTAGE_NORMS)}")
        self.nets = make_networks(self.obs_dim, self.act_dim, c)
        self.actor, self.critic, self.obs_norm = self.nets.actor, self.nets.critic, self.nets.obs_norm
        for m in (self.nets.actor, self.nets.value):
            m.to(self.device)
        self.reward_fn = ReturnNorm(self.num_envs, c.gamma, c.reward_scale, c.normalize_return).to(self.device)
        params = list(self.nets.actor.parameters()) + list(self.nets.value.parameters())
        self.params = list({id(p): p for p in params}.values())
        self.epochs = c.mini_epochs(self.num_envs)
        cuda = torch.device(self.device).type == "cuda"
        # the learning rate lives on the device, where the KL rule adapts it without a read-back; float64 on
        # the CPU (Adam reads it as a Python float there: the same steps as a float lr)
        self.lr_t = torch.tensor(c.lr, dtype=torch.float32 if cuda else torch.float64, device=self.device)
        # on CUDA a fused Adam that a graph can record (capturable: its step count stays on the device)
        self.adam = {"fused": True, "capturable": True} if cuda else {}
        self.optim = torch.optim.Adam(self.params, lr=self.lr_t, **self.adam)
        if self.capture and not cuda:
            raise ValueError(f"PPO(capture=True) records CUDA graphs; the learner is on {self.device}")
        self.graphs: CapturedSteps | None = None

    @property
    def lr(self) -> float:
        return float(self.lr_t)

    @torch.no_grad()
    def act(self, obs: torch.Tensor, deterministic: bool = False) -> tuple[torch.Tensor, torch.Tensor]:
        """obs (N, O) -> raw action (N, A) (the env clips it) and its log prob (N,)."""
        loc, scale = self._loc_scale(obs)
        if deterministic:
            return loc, torch.zeros(obs.shape[0], device=obs.device)
        a = sample_normal(loc, scale)
        return a, normal_log_prob(a, loc, scale)

    @torch.no_grad()
    def explore(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """What the rollout asks: obs (N, O) -> a sampled action (N, A), its log prob (N,) and the state's
        value (N,) in reward units, from one pass of the trunk; GAE reads these values instead of
        evaluating the critic again over the rollout.

        The sample and its log prob are what `IndependentNormal(loc, scale)` gives, written out: the
        distribution's argument checks read values back to the host (several waits a step, and none are
        allowed in a captured rollout)."""
        loc, scale, v = self.nets.heads(obs)
        a = sample_normal(loc, scale)
        return a, normal_log_prob(a, loc, scale), self.nets.denormalize(v).squeeze(-1)

    @torch.no_grad()
    def value(self, obs: torch.Tensor) -> torch.Tensor:
        """obs (N, O) -> (N,) the critic's value in reward units."""
        return self.nets.value.module(obs).squeeze(-1)

    def _loc_scale(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        td = TensorDict({"observation": obs}, batch_size=obs.shape[:1])
        self.actor.get_dist_params(td)
        return td["loc"], td["scale"]

    @torch.no_grad()
    def advantages(self, batch: TensorDict, next_obs: torch.Tensor) -> dict[str, torch.Tensor]:
        """GAE over a rollout `batch` [N, T] whose `state_value` the rollout wrote; `next_obs` (N, O) follows
        its last step. Returns the flat (N T, ...) minibatch inputs: advantage and value_target (reward
        units), value_target and state_value in the critic's normalised units with `normalize_value`.

        The value after step t is the state value of step t + 1 (an episode that ends there ends with a
        terminal step, whose next value GAE does not read), and after the last step that of `next_obs`."""
        c = self.cfg
        value = batch["state_value"]  # (N, T, 1)
        after = torch.cat((value[:, 1:], self.value(next_obs)[:, None, None]), dim=1)
        nxt = batch["next"]
        adv, target = generalized_advantage_estimate(
            c.gamma, c.lmbda, value, after, nxt["reward"], nxt["done"], nxt["terminated"]
        )
        old = value
        if c.normalize_value:  # the critic's targets and old values in its normalised units
            stats = self.nets.value_stats
            stats.update(target.reshape(-1, 1))
            target, old = (target - stats.mean) / stats.std(), (value - stats.mean) / stats.std()
        if c.advantage_norm == "batch":
            adv = normalize_advantages(adv)
        flat = lambda x: x.reshape(-1, *x.shape[2:])  # noqa: E731 (N, T, ...) -> (N T, ...), world by world
        return {
            "observation": flat(batch["observation"]),
            "action": flat(batch["action"]),
            "action_log_prob": flat(batch["action_log_prob"]),
            "advantage": flat(adv),
            "value_target": flat(target),
            "state_value": flat(old),
        }

    def update(self, batch: TensorDict, next_obs: torch.Tensor) -> dict[str, float]:
        """One PPO update on a rollout `batch` [N, T] (observation, action, action_log_prob, state_value,
        next/reward, next/done, next/terminated) whose last step is followed by `next_obs` (N, O).

        Nothing is read back to the host before the statistics at the end (one wait an update)."""
        data = self.advantages(batch, next_obs)
        n = data["observation"].shape[0]
        mb = max(1, n // self.cfg.minibatches)
        graphed = self.capture and not self.cfg.shuffle  # shuffled minibatches are gathered eagerly
        if graphed:
            if self.graphs is None or self.graphs.mb != mb:
                self.graphs = CapturedSteps(self._step, self.params, self.optim, mb)
            self.graphs.load(data)
        stats: list[torch.Tensor] = []  # (len(STATS),) per minibatch step
        for _ in range(self.epochs):
            perm = torch.randperm(n, device=data["observation"].device) if self.cfg.shuffle else None
            for j, i in enumerate(range(0, n - mb + 1, mb)):
                if graphed:
                    stats.append(self.graphs.replay(j).clone())
                    continue
                # rl_games' minibatches are contiguous slices of the flat batch (views, no copy)
                idx = perm[i : i + mb] if perm is not None else slice(i, i + mb)
                stats.append(self._step({k: v[idx] for k, v in data.items()}))
            self._adapt_lr(torch.stack(stats[-self.cfg.minibatches :])[:, KL].mean())
        # after the update: the loss must see the normaliser the rollout's log-probs were computed with
        self.obs_norm.update(batch["observation"])
        values = torch.cat((torch.stack(stats).mean(0).to(self.lr_t.dtype), self.lr_t[None])).tolist()
        return dict(zip((*STATS, "lr"), values, strict=True))

    def _step(self, mb: dict[str, torch.Tensor]) -> torch.Tensor:
        """One gradient step on a minibatch -> its statistics (len(STATS),), on the device (reading them here
        would stall the GPU once per value and minibatch; a captured step cannot read them at all)."""
        loc, scale, value = self.nets.heads(mb["observation"])
        total, terms = ppo_loss(loc, scale, value, mb, self.cfg)
        self.optim.zero_grad(set_to_none=True)
        total.backward()
        grad = torch.nn.utils.clip_grad_norm_(self.params, self.cfg.max_grad_norm)
        self.optim.step()
        return torch.stack([*(terms[k] for k in STATS[:-1]), grad.detach()])

    @torch.no_grad()
    def _adapt_lr(self, kl: torch.Tensor) -> None:
        """rl_games' KL-adaptive rate, on the device: / 1.5 above twice the target, x 1.5 below half of it."""
        c, lr, kl = self.cfg, self.lr_t, kl.double()  # compared in double, as a Python float would be
        down, up = (lr / 1.5).clamp(min=c.lr_min), (lr * 1.5).clamp(max=c.lr_max)
        lr.copy_(torch.where(kl > 2.0 * c.kl_target, down, torch.where(kl < 0.5 * c.kl_target, up, lr)))

    def _set_lr(self, lr: float) -> None:
        """The rate, and the optimiser as this learner runs it: loading a state dict replaced its groups'
        rate and flags by the saved ones, and left the step counts where the saved flags put them."""
        self.lr_t.fill_(lr)
        for g in self.optim.param_groups:
            g.update(lr=self.lr_t, foreach=None, fused=self.adam.get("fused"), capturable=bool(self.adam))
        if self.adam:  # fused, capturable: float32 step counts beside the parameters
            for s in self.optim.state.values():
                s["step"] = s["step"].to(self.device, torch.float32)

    def state_dict(self) -> dict[str, Any]:
        return {
            "actor": self.nets.actor.state_dict(),
            "value": self.nets.value.state_dict(),
            "reward_fn": self.reward_fn.state_dict(),
            "returns": self.reward_fn.ret.clone(),  # per env: restored only into as many envs (resume)
            "optim": self.optim.state_dict(),
            "lr": self.lr,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.nets.actor.load_state_dict(state["actor"])
        self.nets.value.load_state_dict(state["value"])
        self.reward_fn.load_state_dict(state["reward_fn"])
        if state["returns"].shape == self.reward_fn.ret.shape:
            self.reward_fn.ret.copy_(state["returns"])
        self.optim.load_state_dict(state["optim"])  # new state tensors: the recorded steps are stale
        self.graphs = None
        self._set_lr(float(state["lr"]))
