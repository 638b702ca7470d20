"""Entry `python -m src.sim.bench hand=<h> clip=<c> sim=<cpu|warp> num_envs=<n> steps=<s>`: throughput.

Measures (1) physics alone: world-steps per second of the backend with constant controls, counting
every substep; (2) the whole environment step with random actions (actions, virtual controller, physics,
rewards, terminations, resets, observations), in environment steps per second; and, with
`bench.profile=true`, where the time of an environment step goes. The last line is
`physics_steps_per_s=<x> env_steps_per_s=<y> num_envs=<n> device=<name>`.
"""

from __future__ import annotations

import logging
import time

import torch
from omegaconf import DictConfig

from src.app.env import make_env
from src.app.store import Store
from src.entry import stage_main
from src.sim.backends import resolve_backend
from src.sim.timing import device_name, sync, timed

log = logging.getLogger("bench")


def time_physics(env, steps: int, warmup: int) -> float:
    b = env.backend
    for _ in range(warmup):
        b.step()
    sync(env.device)
    t0 = time.perf_counter()
    for _ in range(steps):
        b.step()
    sync(env.device)
    return env.num_envs * b.substeps * steps / (time.perf_counter() - t0)


def time_env(env, steps: int, warmup: int) -> float:
    g = torch.Generator(device=env.device).manual_seed(0)
    actions = [torch.rand(env.num_envs, env.act_dim, generator=g, device=env.device) * 2 - 1 for _ in range(8)]
    for i in range(warmup):
        env.step(actions[i % 8])
    sync(env.device)
    t0 = time.perf_counter()
    unstable = torch.zeros((), device=env.device)
    for i in range(steps):
        env.step(actions[i % 8])
        unstable += env.backend.unstable().sum()
    sync(env.device)
    rate = env.num_envs * steps / (time.perf_counter() - t0)
    share = 100 * unstable.item() / (env.num_envs * steps)
    log.info("unstable or overflowed worlds: %.3f %% of world-steps", share)
    return rate


def profile_env(env, steps: int) -> dict[str, float]:
    """Seconds per environment step in each part, measured with device synchronisation around each."""
    parts: dict[str, float] = {}
    a = torch.zeros(env.num_envs, env.act_dim, device=env.device)

    def part(name, fn, *args):
        return timed(fn, parts, name, env.device)(*args)

    for _ in range(steps):
        part("actions+controller", env._apply, a)
        part("physics", env.backend.step)
        env.t += 1
        env.steps += 1
        s = part("read state", env.read)
        unstable = part("stability check", env.backend.unstable)
        terms = part("rewards", env.reward_terms, s, a)
        why = part("terminations", env.terminated, s, terms, unstable)
        done = torch.stack(list(why.values())).any(0) | (env.t >= env.T - 1)
        part("resets", env.reset, done)
        part("observations", env.observe)
    return {k: v / steps for k, v in parts.items()}


@stage_main(
    "bench",
    "physics and environment throughput of one (hand, clip) scene",
    aliases={"num_envs": "bench.num_envs", "steps": "bench.steps"},
)
def main(cfg: DictConfig) -> str:
    n, steps, warmup = int(cfg.bench.num_envs), int(cfg.bench.steps), int(cfg.bench.warmup)
    t0 = time.perf_counter()
    env = make_env(Store(cfg), n)
    log.info(
        "built %s x %d worlds on %s (%s) in %.1f s: nq %d, ngeom %d, obs %d, actions %d",
        cfg.hand.name,
        n,
        resolve_backend(cfg.sim.backend),
        env.device,
        time.perf_counter() - t0,
        env.backend.model.nq,
        env.backend.model.ngeom,
        env.obs_dim,
        env.act_dim,
    )
    physics = time_physics(env, steps, warmup)
    env_rate = time_env(env, steps, warmup)
    if cfg.bench.profile:
        prof = profile_env(env, max(5, steps // 4))
        total = sum(prof.values())
        for k, v in sorted(prof.items(), key=lambda kv: -kv[1]):
            print(f"  {k:20s} {1e3 * v:8.3f} ms/step  {100 * v / total:5.1f} %")
    name = device_name(env.device)
    return f"physics_steps_per_s={physics:.1f} env_steps_per_s={env_rate:.1f} num_envs={n} device={name}"


if __name__ == "__main__":
    main()
