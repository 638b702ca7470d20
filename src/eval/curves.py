"""Entry `python -m src.eval.curves [dir]`: learning curves of every run under `dir` (default outputs/):
mean task reward per step and ADD-AUC (when evaluated) against wall time, from each run's `log.csv`
(or `log.csv.gz`, as results folders keep it).
Wall time counts from the start of the training command, setup included (artifacts, kernel compiles;
the log's `total_s`). Also the time-to-solve table: per run, the last ADD-AUC evaluated by 2, 4 and 8
minutes and the first minute at which ADD-AUC reached 0.8 (`eval.solve_marks`, `eval.solve_bar`).
`eval.startup_s` adds a one-off cost that the runs shared but their logs do not hold (the first kernel
build on a fresh GPU machine, as a kernel build the runs shared before they started).
Writes `<dir>/figures/curves.png` and `<dir>/figures/time-to-solve.md`; prints the table, then the
figure's path last."""

from __future__ import annotations

import csv
import gzip
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from src.artifacts import write_text_atomic
from src.entry import stage_main
from src.errors import StageError
from src.eval.sweep import minutes, time_to_solve


def load_runs(root: Path) -> dict[str, list[dict]]:
    """Run label ('method hand clip seed') -> rows of its log.csv or log.csv.gz."""
    runs = {}
    for log in sorted(p for p in root.rglob("log.csv*") if p.name in ("log.csv", "log.csv.gz")):
        cfg_path = log.parent / "config.yaml"
        label = str(log.parent.relative_to(root))
        if cfg_path.is_file():
            c = OmegaConf.load(cfg_path)
            run = c.get("run", {})
            label = (
                f"{c.method.name} {c.hand.name} {c.clip.name} seed{c.seed}{run.get('tag', '')}{run.get('variant', '')}"
            )
        with gzip.open(log, "rt", newline="") if log.suffix == ".gz" else log.open(newline="") as f:
            rows = list(csv.DictReader(f))
        if rows:
            runs[label] = rows
    return runs


def solve_table(runs: dict[str, list[dict]], marks: tuple[float, ...], bar: float, startup_s: float = 0.0) -> str:
    head = "| run | " + " | ".join(f"ADD-AUC at {m:g} min" for m in marks) + f" | minutes to {bar:g} |"
    lines = [head, "|" + "---|" * (len(marks) + 2)]
    for label, rows in runs.items():
        cells, solved = time_to_solve(rows, marks, bar, startup_s)
        reached = "not reached" if solved is None else f"{solved:.1f}"
        lines.append(f"| {label} | " + " | ".join(cells) + f" | {reached} |")
    return "\n".join(lines) + "\n"


def draw(runs: dict[str, list[dict]], out: Path, startup_s: float = 0.0) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6))
    for label, rows in runs.items():
        t = [minutes(r, startup_s) for r in rows]
        a.plot(t, [float(r["task"]) for r in rows], label=label, lw=1.2)
        ev = [(minutes(r, startup_s), float(r["add_auc"])) for r in rows if r["add_auc"]]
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
    if OmegaConf.is_list(cfg.eval.sweep_dir):
        raise StageError("eval.sweep_dir: curves reads one folder; a list of folders is for the heatmap")
    root = Path(str(cfg.eval.sweep_dir)) if cfg.eval.sweep_dir else Path(cfg.paths.outputs)
    runs = load_runs(root)
    if not runs:
        raise StageError(f"{root}: no run with a log.csv or log.csv.gz below it")
    marks = tuple(float(m) for m in cfg.eval.solve_marks)
    startup = float(cfg.eval.get("startup_s") or 0.0)
    table = solve_table(runs, marks, float(cfg.eval.solve_bar), startup)
    if startup:
        table += f"\nWall time includes {startup:.0f} s of one-off startup (first kernel build) shared by the runs.\n"
    print(table, end="", flush=True)
    write_text_atomic(root / "figures" / "time-to-solve.md", table)
    return draw(runs, root / "figures" / "curves.png", startup)


if __name__ == "__main__":
    main()
