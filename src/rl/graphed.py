"""An epoch's rollout recorded once as a CUDA graph and replayed: one launch instead of thousands.

`collect` (src/rl/rollout.py) runs the steps eagerly. `CapturedRollout` records the same calls through the
backend's `capture` (src/sim/backends/warp.py): the policy's forward pass and sampling, the actions, the
virtual controller, the physics substeps, rewards, terminations, resets, observations and the buffer writes
of all `horizon` steps, then replays that recording each epoch. What is computed is the same; nothing is read
back to the host inside it. The environment and the learner keep their state in place for this (rebinding a
tensor after the capture would go unseen by the replay).

A recording bakes in what the task's conditions decide in Python (the early reset on or off, the error
limits), so it is keyed by them: conditions seen before replay their own graph, new ones are recorded, and
past `MAX_GRAPHS` (the ManipTrans schedule moves its limits every epoch) the rollout runs eagerly from then on.
"""

from __future__ import annotations

import logging
from collections.abc import Callable

import torch
from tensordict import TensorDict

from src.rl.rollout import collect

log = logging.getLogger("train")

MAX_GRAPHS = 4


class CapturedRollout:
    """`collect(env, policy, buffer, obs, reward_fn)` replayed from CUDA graphs; same signature and results."""

    def __init__(self, env, policy: Callable, buffer: TensorDict, reward_fn=None, warmup: Callable | None = None):
        """`warmup(obs)`: a side-effect-free call of the policy's layers, run once on the capture's stream
        before recording (cuBLAS sets itself up per stream)."""
        self.env, self.policy, self.buffer, self.reward_fn, self.warmup = env, policy, buffer, reward_fn, warmup
        self.graphs: dict[tuple, tuple[Callable[[], None], torch.Tensor, list[dict]]] = {}
        self.eager = False

    def key(self) -> tuple:
        c = self.env.conditions
        return (c.early_reset, c.limits)

    def __call__(self, obs: torch.Tensor) -> tuple[torch.Tensor, list[dict]]:
        key = self.key()
        if key not in self.graphs and not self.eager:
            if len(self.graphs) >= MAX_GRAPHS:
                self.eager = True
                self.graphs.clear()  # their memory goes back
                log.info("the task's conditions changed %d times: the rollout runs eagerly from here", MAX_GRAPHS)
            else:
                self.graphs[key] = self._record(obs)
        if self.eager:
            return collect(self.env, self.policy, self.buffer, obs, self.reward_fn)
        replay, static_obs, infos = self.graphs[key]
        if obs is not static_obs:
            static_obs.copy_(obs)
        replay()
        return static_obs, infos

    def _record(self, obs: torch.Tensor) -> tuple[Callable[[], None], torch.Tensor, list[dict]]:
        static_obs = obs.clone()
        warmup = (lambda: self.warmup(static_obs)) if self.warmup is not None else None

        def rollout() -> list[dict]:
            last, infos = collect(self.env, self.policy, self.buffer, static_obs, self.reward_fn)
            static_obs.copy_(last)  # the next replay starts where this one ended
            return infos

        replay, infos = self.env.backend.capture(rollout, warmup)
        log.info(
            "rollout recorded as a CUDA graph (%d so far): %d steps of %d worlds",
            len(self.graphs) + 1,
            self.buffer.shape[1],
            self.env.num_envs,
        )
        return replay, static_obs, infos
