"""Entry `python -m src.eval.curves [dir]`: learning curves of every run under `dir` (default outputs/):
mean task reward per step and ADD-AUC (when evaluated) against wall time, from each run's `log.csv`.
Writes `<dir>/figures/curves.png` (printed last)."""

from __future__ import annotations

import csv
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from src.entry import StageError, stage_main


def load_runs(root: Path) -> dict[str, list[dict]]:
    """Run label ('method hand clip seed') -> rows of its log.csv."""
    runs = {}
    for log in sorted(root.rglob("log.csv")):
        cfg_path = log.parent / "config.yaml"
        label = str(log.parent.relative_to(root))
        if cfg_path.is_file():
            c = OmegaConf.load(cfg_path)
            label = f"{c.method.name} {c.hand.name} {c.clip.name} seed{c.seed}"
        with log.open(newline="") as f:
            rows = list(csv.DictReader(f))
        if rows:
            runs[label] = rows
    return runs


def draw(runs: dict[str, list[dict]], out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6))
    for label, rows in runs.items():
        t = [float(r["wall_s"]) / 60 for r in rows]
        a.plot(t, [float(r["task"]) for r in rows], label=label, lw=1.2)
        ev = [(float(r["wall_s"]) / 60, float(r["add_auc"])) for r in rows if r["add_auc"]]
        if ev:
            b.plot(*zip(*ev, strict=True), marker="o", ms=3, label=label, lw=1.2)
    a.set(xlabel="wall time (min)", ylabel="task reward per step", ylim=(0, 1))
    b.set(xlabel="wall time (min)", ylabel="ADD-AUC (controllers off)", ylim=(0, 1))
    a.legend(fontsize=7)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130, bbox_inches="tight")
    plt.close(fig)
    return out


@stage_main(
    "curves", "learning curves (task reward, ADD-AUC vs wall time) of the runs under a folder", "eval.sweep_dir"
)
def main(cfg: DictConfig) -> Path:
    root = Path(cfg.eval.sweep_dir) if cfg.eval.sweep_dir else Path(cfg.paths.outputs)
    runs = load_runs(root)
    if not runs:
        raise StageError(f"{root}: no run with a log.csv below it")
    return draw(runs, root / "figures" / "curves.png")


if __name__ == "__main__":
    main()
