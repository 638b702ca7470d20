"""Collect a rollout of `horizon` steps from a batched environment into a preallocated TensorDict.

The environment resets finished worlds inside `step`; an episode ends at the end of the clip or on a
failure and both are terminal (the policy observes the episode phase, so the horizon is part of the
task), hence `next/terminated` equals `next/done`.
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import Protocol

import torch
from tensordict import TensorDict

from src.sim.timing import timed


class BatchedEnv(Protocol):
    num_envs: int
    obs_dim: int
    act_dim: int
    device: torch.device

    def observe(self) -> torch.Tensor: ...  # (N, O)

    def step(self, action: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, dict]: ...


def profiled(env: BatchedEnv, policy, reward_fn, parts: dict[str, float]):
    """(env, policy, reward_fn) for `collect` that time themselves into `parts` (policy, env, reward_norm);
    synchronised, so for profiling runs (`rl.profile=true`) only."""
    dev = env.device
    env_timed = SimpleNamespace(step=timed(env.step, parts, "env", dev))
    return env_timed, timed(policy, parts, "policy", dev), timed(reward_fn, parts, "reward_norm", dev)


def make_buffer(env: BatchedEnv, horizon: int) -> TensorDict:
    """Preallocated storage [N, T] for one rollout."""
    N, O, A, dev = env.num_envs, env.obs_dim, env.act_dim, env.device
    z = lambda *s, dtype=torch.float32: torch.zeros(N, horizon, *s, dtype=dtype, device=dev)  # noqa: E731
    return TensorDict(
        {
            "observation": z(O),
            "action": z(A),
            "action_log_prob": z(),
            "state_value": z(1),
            "next": {
                "observation": z(O),
                "reward": z(1),
                "done": z(1, dtype=torch.bool),
                "terminated": z(1, dtype=torch.bool),
            },
        },
        batch_size=[N, horizon],
        device=dev,
    )


def collect(
    env: BatchedEnv, policy, buffer: TensorDict, obs: torch.Tensor, reward_fn=None
) -> tuple[torch.Tensor, list[dict]]:
    """Fill `buffer` [N, T] starting from `obs` (N, O); return the last observation and per-step infos.

    `policy(obs) -> (action, log_prob, value)`; `reward_fn(reward, done) -> reward` rescales rewards for
    learning.
    """
    infos = []
    for t in range(buffer.shape[1]):
        action, logp, value = policy(obs)
        next_obs, reward, done, info = env.step(action)
        learn_reward = reward_fn(reward, done) if reward_fn is not None else reward
        buffer["observation"][:, t] = obs
        buffer["action"][:, t] = action
        buffer["action_log_prob"][:, t] = logp
        buffer["state_value"][:, t, 0] = value
        nxt = buffer["next"]
        nxt["observation"][:, t] = next_obs
        nxt["reward"][:, t, 0] = learn_reward
        nxt["done"][:, t, 0] = done
        nxt["terminated"][:, t, 0] = done
        infos.append(info)
        obs = next_obs
    return obs, infos
