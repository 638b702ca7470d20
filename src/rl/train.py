"""Entry `python -m src.rl.train`: learn a bimanual policy for one (hand, clip, method, seed).

The training itself is src/app/training.py, loaded once this process holds the run directory's lock. One
epoch, written out: collect `horizon` steps from every world -> PPO update (TorchRL GAE + clipped loss)
-> curriculum update -> log -> checkpoint -> (every `eval_every` epochs) ADD-AUC evaluation. The budget is
`rl.max_epochs`; `rl.max_minutes` is a safety net that stops the run early (re-run with a larger value to
go on). Then the best checkpoint is evaluated (src/app/evaluation.py). Re-running the same command continues
an interrupted run from its `last.pt` (same epoch, curriculum, optimiser, RNG and simulator state); a
finished run is not trained again. One process at a time works in a run directory (src/runlock.py);
SIGINT/SIGTERM stop at the end of an epoch with `last.pt` saved (src/rl/signals.py).
The last stdout line is the run directory.
"""

from __future__ import annotations

import logging
from pathlib import Path

from omegaconf import DictConfig

from src.entry import stage_main
from src.runlock import RunLock

log = logging.getLogger("train")


def job_line(cfg: DictConfig) -> str:
    return f"job hand={cfg.hand.name} clip={cfg.clip.name} method={cfg.method.name} seed={cfg.seed}"


@stage_main("train", "PPO with the virtual-object-controller curriculum (or a baseline method)")
def main(cfg: DictConfig) -> Path | None:
    if cfg.dry_run:
        log.info("run directory: %s", cfg.run.dir)
        print(job_line(cfg), flush=True)
        return None
    run_dir = Path(cfg.run.dir)
    fresh = not run_dir.exists()
    try:
        with RunLock(run_dir):  # taken before the training code loads, so a second process is refused at once
            from src.app.training import train

            train(cfg, run_dir)
    except BaseException:
        if fresh:
            _remove_if_empty(run_dir)
        raise
    print(
        f"checkpoints: {run_dir}/best.pt, {run_dir}/last.pt; log: {run_dir}/log.csv; eval: {run_dir}/eval/", flush=True
    )
    return run_dir


def _remove_if_empty(run_dir: Path) -> None:
    """A run that failed before it trained anything (a rejected clip, a crash while building) leaves no
    directory holding only its config."""
    if run_dir.is_dir() and {p.name for p in run_dir.iterdir()} <= {"config.yaml", "overrides.yaml"}:
        for p in run_dir.iterdir():
            p.unlink()
        run_dir.rmdir()
        log.info("%s removed: nothing was trained", run_dir)


if __name__ == "__main__":
    main()
