"""Entry `python -m src.eval.evaluate <run dir or checkpoint>`: ADD-AUC of a trained policy (or of the
kinematic replay), written as an `eval` artifact in `<run dir>/eval/`, with a per-episode CSV and the small
JSON summary that results folders keep (`src/eval/summary.py`, with the clip's floor).

The run's own `config.yaml` decides the hand, clip and method; command-line overrides choose the
evaluation settings (`eval.episodes=...`, `eval.checkpoint=last`). The last two lines printed are
`add_auc=<mean> std=<std> episodes=<n>` and the artifact path.
"""

from __future__ import annotations

import csv
import logging
from pathlib import Path

import torch
from omegaconf import DictConfig, OmegaConf

from src import artifacts
from src.artifacts import Provenance
from src.entry import stage_main
from src.errors import StageError
from src.eval import summary
from src.eval.metrics import static_floor
from src.eval.rollout import rollout, score
from src.progress import Progress
from src.rl import checkpoint as ckpt
from src.rl.ppo import PPO
from src.rl.setup import make_env, ppo_config

log = logging.getLogger("evaluate")


def load_policy(checkpoint: Path, cfg: DictConfig, num_envs: int, device: torch.device):
    """The deterministic policy of a checkpoint: obs (E, O) -> action (E, A)."""
    state = ckpt.load(checkpoint, device)
    ppo = PPO(state["obs_dim"], state["act_dim"], num_envs, ppo_config(cfg.rl), device)
    ppo.load_state_dict(state["ppo"])
    return (lambda obs: ppo.act(obs, deterministic=True)[0]), state


def evaluate_run(cfg: DictConfig, run_dir: Path, checkpoint: Path | None) -> Path:
    """Roll out `cfg.eval.episodes` episodes, score them, write the eval artifact; return its path."""
    episodes = int(cfg.eval.episodes)
    env = make_env(cfg, episodes)
    policy, state = None, {}
    if checkpoint is not None:
        policy, state = load_policy(checkpoint, cfg, episodes, env.device)
        if state["obs_dim"] != env.obs_dim or state["act_dim"] != env.act_dim:
            raise StageError(
                f"{checkpoint}: trained with obs {state['obs_dim']} / actions {state['act_dim']}, "
                f"this environment has {env.obs_dim} / {env.act_dim}"
            )
    what = f"evaluate {checkpoint.name if checkpoint else 'replay'} ({episodes} episodes)"
    achieved, alive = rollout(env, policy, Progress(what, env.T - 1, unit="frame"))
    s = score(achieved, alive, env.task.obj, env.task.part_points, float(cfg.eval.tau_max), int(cfg.eval.thresholds))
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
        "tau_max": float(cfg.eval.tau_max),
        "floor": static_floor(env.task.obj, env.task.part_points, float(cfg.eval.tau_max)),
    }
    prov = Provenance("eval", {"run": OmegaConf.to_container(cfg, resolve=True), "checkpoint": meta["checkpoint"]})
    out = artifacts.save(run_dir / "eval" / f"{name}-eval.npz", "eval", arrays, prov, meta)
    with (run_dir / "eval" / f"{name}-eval.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["episode", "add_auc", "frames_alive"])
        for i, (a, n) in enumerate(zip(auc.tolist(), alive.sum(1).tolist(), strict=True)):
            w.writerow([i, f"{a:.6f}", n])
    art = artifacts.load(out, "eval")
    summary.write(run_dir / "eval" / f"{name}-eval.json", summary.summarise(art, name, meta["floor"]))
    print(f"add_auc={mean:.4f} std={std:.4f} episodes={episodes}", flush=True)
    return out


def resolve_target(cfg: DictConfig) -> tuple[DictConfig, Path, Path | None]:
    """The run's config (with this command's eval settings), its directory and the checkpoint to load."""
    target = Path(cfg.eval.target) if cfg.eval.target else Path(cfg.run.dir)
    if target.suffix == ".pt":
        run_dir, checkpoint = target.parent, target
    else:
        run_dir, checkpoint = target, None
    config = run_dir / "config.yaml"
    if not config.is_file():
        raise StageError(f"{run_dir}: not a run directory (no config.yaml); train first with python -m src.rl.train")
    run_cfg = OmegaConf.load(config)
    run_cfg.eval = cfg.eval
    run_cfg.device = cfg.device
    if run_cfg.method.learn and checkpoint is None:
        checkpoint = run_dir / f"{cfg.eval.checkpoint}.pt"
        if not checkpoint.is_file():
            raise StageError(f"{run_dir}: no {checkpoint.name}; the run has not saved a checkpoint yet")
    return run_cfg, run_dir, checkpoint


@stage_main("evaluate", "roll a policy out with the virtual controllers off and score it by ADD-AUC", "eval.target")
def main(cfg: DictConfig) -> Path:
    run_cfg, run_dir, checkpoint = resolve_target(cfg)
    return evaluate_run(run_cfg, run_dir, checkpoint)


if __name__ == "__main__":
    main()
