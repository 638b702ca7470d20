"""Entry `python -m src.eval.evaluate <run dir or checkpoint>`: ADD-AUC of a trained policy (or of the
kinematic replay), written as an `eval` artifact in `<run dir>/eval/`, with a per-episode CSV and the small
JSON summary that results folders keep (`src/eval/summary.py`, with the clip's floor). The protocol is
`src.app.evaluation`.

The run's own `config.yaml` decides the hand, clip and method; command-line overrides choose the
evaluation settings (`eval.episodes=...`, `eval.checkpoint=last`). The last two lines printed are
`add_auc=<mean> std=<std> episodes=<n> checkpoint=<name> epoch=<e>` (`checkpoint=replay` for the
kinematic replay) and the artifact path.
"""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from src.app.config import upgrade_run_config
from src.app.evaluation import evaluate_run
from src.app.store import Store
from src.entry import stage_main
from src.errors import StageError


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
    run_cfg = upgrade_run_config(OmegaConf.load(config))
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
    return evaluate_run(Store(run_cfg), run_dir, checkpoint)


if __name__ == "__main__":
    main()
