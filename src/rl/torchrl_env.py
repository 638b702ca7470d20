"""The environment as a TorchRL `EnvBase` (batch size = number of worlds), for TorchRL collectors,
transforms and tools. Training uses the faster direct loop (src/rl/rollout.py) on the same environment.
"""

from __future__ import annotations

import torch
from tensordict import TensorDict
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from src.rl.env import BimanualEnv


class TorchRLEnv(EnvBase):
    def __init__(self, env: BimanualEnv):
        N, dev = env.num_envs, env.device
        super().__init__(device=dev, batch_size=torch.Size([N]))
        self.env = env
        self.observation_spec = Composite(observation=Unbounded(shape=(N, env.obs_dim), device=dev), shape=(N,))
        self.action_spec = Bounded(low=-1.0, high=1.0, shape=(N, env.act_dim), device=dev)
        self.reward_spec = Unbounded(shape=(N, 1), device=dev)
        flag = lambda: Categorical(2, shape=(N, 1), dtype=torch.bool, device=dev)  # noqa: E731
        self.done_spec = Composite(done=flag(), terminated=flag(), truncated=flag(), shape=(N,))

    def _reset(self, tensordict: TensorDict | None = None, **kwargs) -> TensorDict:
        N = self.env.num_envs
        mask = torch.ones(N, dtype=torch.bool, device=self.device)
        if tensordict is not None and "_reset" in tensordict.keys():
            mask = tensordict["_reset"].reshape(N)
        self.env.reset(mask)
        false = torch.zeros(N, 1, dtype=torch.bool, device=self.device)
        return TensorDict(
            {"observation": self.env.observe(), "done": false, "terminated": false.clone(), "truncated": false.clone()},
            batch_size=self.batch_size,
            device=self.device,
        )

    def _step(self, tensordict: TensorDict) -> TensorDict:
        obs, reward, done, info = self.env.step(tensordict["action"], auto_reset=False)
        failed = info["failed"][:, None]
        done = done[:, None]
        return TensorDict(
            {
                "observation": obs,
                "reward": reward[:, None],
                "done": done,
                "terminated": failed,
                "truncated": done & ~failed,
            },
            batch_size=self.batch_size,
            device=self.device,
        )

    def _set_seed(self, seed: int | None) -> None:
        if seed is not None:
            torch.manual_seed(seed)
