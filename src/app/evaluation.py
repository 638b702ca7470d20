"""The evaluation protocol, shared by training (its in-training and final evaluations) and
`python -m src.eval.evaluate`.

Every world runs one episode over the whole clip with the virtual controllers off, nominal gravity and
friction and no early termination; a world that fails (object dropped, unstable) stops counting: its
later frames are failures at every ADD threshold. `evaluate_run` scores a checkpoint (or the kinematic
replay) by ADD-AUC and writes the `eval` artifact in `<run dir>/eval/`, a per-episode CSV and the small JSON
summary that results folders keep (`src/eval/summary.py`, with the clip's floor).
"""

from __future__ import annotations

import csv
import logging
from collections.abc import Callable
from pathlib import Path

import torch
from omegaconf import DictConfig

from src import artifacts
from src.app.config import plain
from src.app.env import make_env, ppo_config
from src.app.store import Store
from src.artifacts import Provenance
from src.errors import StageError
from src.eval import metrics, summary
from src.eval.metrics import static_floor
from src.progress import Progress
from src.rl import checkpoint as ckpt
from src.rl.conditions import Conditions
from src.rl.env import BimanualEnv
from src.rl.ppo import PPO

log = logging.getLogger("eval")


def evaluation_mode(env: BimanualEnv) -> None:
    """The evaluation's conditions (`Conditions.evaluation`): virtual controller off, nominal physics, whole
    episodes that end only when the object falls, a world fails or the clip ends."""
    env.set_conditions(Conditions.evaluation(env.num_envs, env.device))


@torch.no_grad()
def rollout(
    env: BimanualEnv,
    policy: Callable[[torch.Tensor], torch.Tensor] | None,
    progress: Progress | None = None,
    on_frame: Callable[[int], None] | None = None,
    auto_reset: bool = True,
) -> tuple[torch.Tensor, torch.Tensor]:
    """One episode per world. Returns achieved object states (E, T, 8) and the alive mask (E, T).
    `progress` is told the frames stepped (the worlds step together); `on_frame(t)` is called once frame t is
    in the environment (t = 0 after the reset). Without `auto_reset` a failed world steps on instead of
    starting over (its frames are masked as dead all the same), so the last frame is the episode's own."""
    evaluation_mode(env)
    E, T = env.num_envs, env.T
    env.reset(torch.ones(E, dtype=torch.bool, device=env.device))
    achieved = torch.zeros(E, T, 8, device=env.device)
    alive = torch.ones(E, T, dtype=torch.bool, device=env.device)
    achieved[:, 0] = env.read().obj
    obs = env.observe()
    zeros = torch.zeros(E, env.act_dim, device=env.device)
    for t in range(T):
        if t > 0:
            action = policy(obs) if policy is not None else zeros
            obs, _, _, info = env.step(action, auto_reset=auto_reset)
            achieved[:, t] = info["obj"]
            alive[:, t] = alive[:, t - 1] & ~info["failed"]
        if on_frame is not None:
            on_frame(t)
        if progress is not None:
            progress.update(t)
    return achieved, alive


def score(
    achieved: torch.Tensor,
    alive: torch.Tensor,
    target: torch.Tensor,
    part_points: torch.Tensor,
    tau_max: float = metrics.TAU_MAX,
    num_thresholds: int = 101,
) -> dict[str, torch.Tensor]:
    """Per-part ADD (E, T, N), success curves (E, S) and ADD-AUC per episode (E,)."""
    add = metrics.add_per_part(achieved, target[None], part_points)
    frame = metrics.frame_add(add, alive)
    th = metrics.thresholds(num_thresholds, tau_max).to(achieved.device)
    return {
        "add": torch.where(alive[..., None], add, float("nan")),
        "thresholds": th,
        "success": metrics.success_curve(frame, th),
        "add_auc": metrics.add_auc(frame, tau_max),
    }


def load_ppo(checkpoint: Path, cfg: DictConfig, num_envs: int, device: torch.device) -> tuple[PPO, dict]:
    """A checkpoint's learner (`act` samples actions, or gives their mean with `deterministic=True`) and state."""
    state = ckpt.load(checkpoint, device)
    ppo = PPO(state["obs_dim"], state["act_dim"], num_envs, ppo_config(cfg), device)
    ppo.load_state_dict(state["ppo"])
    return ppo, state


def load_policy(checkpoint: Path, cfg: DictConfig, num_envs: int, device: torch.device):
    """The deterministic policy of a checkpoint: obs (E, O) -> action (E, A)."""
    ppo, state = load_ppo(checkpoint, cfg, num_envs, device)
    return (lambda obs: ppo.act(obs, deterministic=True)[0]), state


def check_fits(checkpoint: Path, state: dict, env: BimanualEnv) -> None:
    """A checkpoint's policy (its saved `state`) fits `env`: the same observation and action sizes."""
    if state["obs_dim"] != env.obs_dim or state["act_dim"] != env.act_dim:
        raise StageError(
            f"{checkpoint}: trained with obs {state['obs_dim']} / actions {state['act_dim']}, "
            f"this environment has {env.obs_dim} / {env.act_dim}"
        )


def evaluate_run(store: Store, run_dir: Path, checkpoint: Path | None, env: BimanualEnv | None = None) -> Path:
    """Roll out `eval.episodes` episodes, score them, write the eval artifact; return its path. `env`: an
    environment of that many worlds to reuse (training's evaluation environment), else one is built."""
    cfg, ev = store.cfg, store.settings("eval")
    episodes = ev.episodes
    if env is None:
        env = make_env(store, episodes)
    elif env.num_envs != episodes:
        raise StageError(f"eval.episodes is {episodes}, but the evaluation environment given has {env.num_envs} worlds")
    else:
        log.info("evaluating in the environment of the in-training evaluations (%d worlds)", episodes)
    policy, state = None, {}
    if checkpoint is not None:
        policy, state = load_policy(checkpoint, cfg, episodes, env.device)
        check_fits(checkpoint, state, env)
    what = f"evaluate {checkpoint.name if checkpoint else 'replay'} ({episodes} episodes)"
    achieved, alive = rollout(env, policy, Progress(what, env.T - 1, unit="frame"))
    s = score(achieved, alive, env.task.obj, env.task.part_points, ev.tau_max, ev.thresholds)
    auc = s["add_auc"]
    mean, std = auc.mean().item(), auc.std(unbiased=False).item()
    name = checkpoint.stem if checkpoint is not None else "kinematic"
    arrays = {
        "achieved": achieved,
        "target": env.task.obj,
        "add": s["add"],
        "alive": alive,
        "thresholds": s["thresholds"],
        "success": s["success"],
        "add_auc": auc,
    }
    arrays = {k: v.detach().cpu().numpy() for k, v in arrays.items()}
    meta = {
        "hand": cfg.hand.name,
        "clip": cfg.clip.name,
        "method": cfg.method.name,
        "seed": int(cfg.seed),
        "checkpoint": str(checkpoint) if checkpoint else None,
        "iteration": state.get("iteration"),
        "env_steps": state.get("env_steps"),
        "train_wall_s": state.get("wall"),
        "run_dir": str(run_dir),
        "add_auc": mean,
        "add_auc_std": std,
        "episodes": episodes,
        "tau_max": ev.tau_max,
        "floor": static_floor(env.task.obj, env.task.part_points, ev.tau_max),
    }
    prov = Provenance("eval", {"run": plain(cfg), "checkpoint": meta["checkpoint"]})
    out = artifacts.save(run_dir / "eval" / f"{name}-eval.npz", "eval", arrays, prov, meta)
    with artifacts.atomic_file(run_dir / "eval" / f"{name}-eval.csv", newline="") as f:
        w = csv.writer(f)
        w.writerow(["episode", "add_auc", "frames_alive"])
        for i, (a, n) in enumerate(zip(auc.tolist(), alive.sum(1).tolist(), strict=True)):
            w.writerow([i, f"{a:.6f}", n])
    art = artifacts.load(out, "eval")
    summary.write(run_dir / "eval" / f"{name}-eval.json", summary.summarise(art, name, meta["floor"]))
    scored = f"checkpoint={name} epoch={meta['iteration']}" if checkpoint is not None else "checkpoint=replay"
    print(f"add_auc={mean:.4f} std={std:.4f} episodes={episodes} {scored}", flush=True)
    return out
