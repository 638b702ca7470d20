"""Entry `python -m src.rl.bench [key=value ...]`: training throughput, measured on the training code path.

It trains `bench.warmup_epochs + bench.epochs` real epochs of the composed run (any hand, clip, method and
`rl.*`: the rollout, the PPO update, the curriculum, logging and checkpoints, as `python -m src.rl.train`
runs them) in a scratch directory that it removes afterwards, and times the last `bench.epochs` end to end.
Then, in the same process and on the state the training left, it times the physics alone (the backend's
substeps of `horizon` control steps) and the policy alone (its `horizon` forward passes and samples,
replayed from a CUDA graph where the rollout is one). The split of an epoch:
    physics       the physics-only time of its control steps
    env           the rest of the collection: actions, controller, rewards, terminations, resets, observations
    policy        the policy's forward passes and samples
    update        the PPO update (GAE, the mini-epochs, the statistics)
    bookkeeping   the rest: episode statistics, the curriculum, logging, checkpoints, evaluations
The last line: `samples_per_s=<end to end> physics_per_s=<physics only, samples/s> ratio=<their ratio>
split_ms=physics:..,env:..,policy:..,update:..,bookkeeping:.. contacts=<mean>/<max>/<nconmax>
rows=<max>/<njmax> epochs=<n> num_envs=<n> horizon=<n> capture=<on|off> rollout_syncs=<none | the first call
that waited for the GPU in one more epoch's collection under torch's sync debug mode>
update_syncs=<how often one more update waited for the GPU; 1 is its statistics at the end>
graph_vs_eager=<the largest difference between an epoch replayed from the graph and stepped eagerly from the
same state> update_graph_vs_eager=<the largest difference in the weights after one update replayed from its
graphs and one run eagerly from the same state> card=<name> rev=<git revision>`.
"""

from __future__ import annotations

import csv
import logging
import os
import shutil
import subprocess
import time
import warnings
from pathlib import Path

import torch
from omegaconf import DictConfig

from src.app.store import Store
from src.app.training import Trainer, prepare_run_dir
from src.entry import stage_main
from src.errors import StageError
from src.rl.checkpoint import to_host
from src.rl.graphed import CapturedRollout
from src.rl.rollout import collect
from src.sim.timing import device_name, sync

log = logging.getLogger("bench")


def revision() -> str:
    """The git revision of the code (with -dirty for uncommitted changes), or 'unknown' outside a checkout."""
    try:
        out = subprocess.run(
            ["git", "describe", "--always", "--dirty", "--abbrev=10"],
            cwd=Path(__file__).resolve().parent,
            capture_output=True,
            text=True,
            timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return out.stdout.strip() if out.returncode == 0 and out.stdout.strip() else "unknown"


def time_physics(trainer: Trainer, epochs: int) -> tuple[float, dict[str, float]]:
    """Seconds of physics per epoch (the backend's substeps alone), and the buffers' use seen meanwhile."""
    env, horizon = trainer.env, trainer.rl.horizon
    b = env.backend
    use: dict[str, float] = {}
    for _ in range(horizon):  # warm
        b.step()
    sync(env.device)
    total = 0.0
    for _ in range(epochs):
        t0 = time.perf_counter()
        for _ in range(horizon):
            b.step()
        sync(env.device)
        total += time.perf_counter() - t0
        for k, v in (b.buffer_use() or {}).items():  # untimed: reads back to the host
            use[k] = max(use.get(k, 0.0), v)
    return total / epochs, use


def time_policy(trainer: Trainer, epochs: int, captured: bool) -> float:
    """Seconds per epoch of the policy's `horizon` forward passes and samples, as the rollout runs them."""
    env, horizon, act = trainer.env, trainer.rl.horizon, trainer.ppo.explore
    obs = env.observe()

    def passes() -> None:
        for _ in range(horizon):
            act(obs)

    run = passes
    if captured:  # recorded as the rollout is (torch work only here)
        run, _ = env.backend.capture(passes, lambda: trainer.ppo.act(obs, deterministic=True))
    run()
    sync(env.device)
    t0 = time.perf_counter()
    for _ in range(epochs):
        run()
    sync(env.device)
    return (time.perf_counter() - t0) / epochs


def rollout_syncs(trainer: Trainer) -> str:
    """One more epoch's collection under torch's sync debug mode: 'none' when it never waits for the GPU,
    else the first waiting call's message ('-' on the CPU)."""
    env = trainer.env
    if env.device.type != "cuda":
        return "-"
    obs = trainer.obs.clone()
    torch.cuda.synchronize(env.device)
    torch.cuda.set_sync_debug_mode("error")
    try:
        trainer.collector(obs)
    except RuntimeError as e:
        return str(e).splitlines()[0].replace(" ", "_")[:80]
    finally:
        torch.cuda.set_sync_debug_mode("default")
    return "none"


def update_syncs(trainer: Trainer) -> str:
    """How many times one more update (on the last epoch's buffer) waits for the GPU ('-' on the CPU)."""
    if trainer.env.device.type != "cuda":
        return "-"
    torch.cuda.synchronize(trainer.env.device)
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        torch.cuda.set_sync_debug_mode("warn")
        try:
            trainer.ppo.update(trainer.buffer, trainer.obs)
        finally:
            torch.cuda.set_sync_debug_mode("default")
    return str(sum("synchroniz" in str(w.message) for w in seen))


def update_agreement(trainer: Trainer) -> str:
    """The largest difference in the weights after one update replayed from its graphs and the same update
    run eagerly from the same state ('-' when the update is not captured)."""
    ppo = trainer.ppo
    if not ppo.capture:
        return "-"
    buffer, obs, state = trainer.buffer, trainer.obs, to_host(ppo.state_dict())
    ppo.update(buffer, obs)
    replayed = [p.detach().clone() for p in ppo.params]
    ppo.load_state_dict(state)
    ppo.capture = False
    try:
        ppo.update(buffer, obs)
    finally:
        ppo.capture = True
    diff = max((p.detach() - q).abs().max().item() for p, q in zip(ppo.params, replayed, strict=True))
    ppo.load_state_dict(state)
    return f"{diff:.1e}"


def capture_agreement(trainer: Trainer) -> str:
    """The largest difference between one epoch replayed from the graph and the same epoch stepped eagerly
    from the same state and random numbers, over the buffer's observations, actions, rewards and values
    ('-' without a captured rollout)."""
    collector = trainer.collector
    if not isinstance(collector, CapturedRollout) or collector.eager:
        return "-"
    env, buffer = trainer.env, collector.buffer
    obs, state, rng = trainer.obs.clone(), env.state_dict(), torch.cuda.get_rng_state(env.device)
    returns = collector.reward_fn.ret.clone() if collector.reward_fn is not None else None
    keys = ("observation", "action", "state_value", ("next", "reward"), ("next", "done"))
    collector(obs)
    replayed = {k: buffer[k].clone() for k in keys}
    env.load_state_dict(state)
    torch.cuda.set_rng_state(rng, env.device)
    if returns is not None:  # the running return that rl.ppo.normalize_return divides by
        collector.reward_fn.ret.copy_(returns)
    collect(env, collector.policy, buffer, obs, collector.reward_fn)
    diff = max((buffer[k].float() - replayed[k].float()).abs().max().item() for k in keys)
    return f"{diff:.1e}"


def read_rows(path: Path) -> list[dict[str, float]]:
    with path.open(newline="") as f:
        return [{k: float(v) for k, v in row.items() if v not in ("", None)} for row in csv.DictReader(f)]


def measure(cfg: DictConfig, run_dir: Path) -> str:
    b = cfg.bench
    warm, epochs = int(b.warmup_epochs), int(b.epochs)  # positive integers (src/config_checks.py)
    if not cfg.method.learn:
        raise StageError(f"method={cfg.method.name} does not learn: the training benchmark needs a method that trains")
    store = Store(cfg)
    prepare_run_dir(cfg, run_dir)
    trainer = Trainer(store, run_dir)
    trainer.max_epochs = warm + epochs  # the curriculum keeps the configured rl.max_epochs' counts
    trainer.run()
    if trainer.iteration != warm + epochs:
        raise StageError(
            f"training stopped at epoch {trainer.iteration} of {warm + epochs} (rl.max_minutes or a signal): "
            "nothing to time; raise rl.max_minutes"
        )
    rows = read_rows(run_dir / "log.csv")[warm - 1 :]  # the row before the timed epochs, then those
    env, horizon = trainer.env, trainer.rl.horizon
    samples = env.num_envs * horizon
    wall = rows[-1]["wall_s"] - rows[0]["wall_s"]  # every part of the timed epochs, evaluations included
    timed = rows[1:]
    mean = lambda key: sum(r.get(key, 0.0) for r in timed) / len(timed)  # noqa: E731
    e2e = samples * epochs / wall
    syncs = rollout_syncs(trainer)
    waits = update_syncs(trainer)
    agreement = capture_agreement(trainer)
    update_agreed = update_agreement(trainer)
    physics, use = time_physics(trainer, epochs)
    captured = isinstance(trainer.collector, CapturedRollout) and not trainer.collector.eager
    policy = time_policy(trainer, epochs, captured)
    collect, update = mean("time_collect_s"), mean("time_update_s")
    split = {
        "physics": physics,
        "env": max(0.0, collect - physics - policy),
        "policy": policy,
        "update": update,
        "bookkeeping": max(0.0, wall / epochs - collect - update),
    }
    parts = ",".join(f"{k}:{1e3 * v:.1f}" for k, v in split.items())
    contacts = (
        f"{use['contacts_mean']:.1f}/{use['contacts_max']:.0f}/{use['nconmax']:.0f}"
        f" rows={use['rows_max']:.0f}/{use['njmax']:.0f}"
        if use
        else "-/-/- rows=-/-"
    )
    return (
        f"samples_per_s={e2e:.0f} physics_per_s={samples / physics:.0f} ratio={e2e * physics / samples:.3g} "
        f"split_ms={parts} contacts={contacts} epochs={epochs} num_envs={env.num_envs} horizon={horizon} "
        f"capture={'on' if captured else 'off'} rollout_syncs={syncs} update_syncs={waits} "
        f"graph_vs_eager={agreement} update_graph_vs_eager={update_agreed} "
        f"card={device_name(env.device)} rev={revision()}"
    )


@stage_main("rl.bench", "training throughput on the training code path, with the split of an epoch")
def main(cfg: DictConfig) -> str:
    run_dir = Path(cfg.paths.outputs) / "bench" / f"train-{os.getpid()}"
    try:
        return measure(cfg, run_dir)
    finally:
        shutil.rmtree(run_dir, ignore_errors=True)


if __name__ == "__main__":
    main()
