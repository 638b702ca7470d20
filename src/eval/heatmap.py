"""Entry `python -m src.eval.heatmap [dir]`: every eval summary or artifact under `dir` (default: outputs/), or under
each folder of `eval.sweep_dir=[a,b]`, summarised as the hand x clip ADD-AUC heatmap (one panel per
method), a grouped bar chart of methods per clip, and the same numbers as Markdown and CSV tables (mean
and std over seeds, and the minutes of training behind them). Cells without a run say so. A run trained
with a `run.tag` or with overrides that name its directory (`run.variant`) counts as its own method,
`<method><tag><variant>` (e.g. `ours-pace_true`, `ours-rl.ppo.lr_0.001`), so variants stay apart instead of
passing for extra seeds; one run found twice counts once. The last line printed is the
heatmap PNG.
"""

from __future__ import annotations

import csv
import io
import itertools
import logging
import math
from pathlib import Path

import numpy as np
from omegaconf import DictConfig, OmegaConf

from src.artifacts import write_text_atomic
from src.entry import stage_main
from src.errors import StageError
from src.eval.sweep import GRID, collect, once_per_seed, summarise

log = logging.getLogger("heatmap")


def cell_text(v: tuple[float, float, int, float | None]) -> str:
    """`0.849 +- 0.000 (n=1, 5.7 min)`: the minutes only where the runs recorded their training time."""
    minutes = "" if v[3] is None else f", {v[3]:.1f} min"
    return f"{v[0]:.3f} +- {v[1]:.3f} (n={v[2]}{minutes})"


def write_tables(out: Path, methods, hands, clips, cells) -> tuple[Path, Path]:
    md, cs = out / "results.md", out / "results.csv"
    lines = ["| method | hand | " + " | ".join(clips) + " |", "|---|---|" + "---|" * len(clips)]
    for m, h in itertools.product(methods, hands):
        row = []
        for c in clips:
            v = cells.get((m, h, c))
            row.append(cell_text(v) if v else "not run")
        lines.append(f"| {m} | {h} | " + " | ".join(row) + " |")
    head = "ADD-AUC, mean +- std over seeds (n = seeds; min = minutes of training behind the evaluated checkpoint).\n\n"
    write_text_atomic(md, head + "\n".join(lines) + "\n")
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["method", "hand", "clip", "add_auc_mean", "add_auc_std", "seeds", "train_minutes"])
    for m, h, c in itertools.product(methods, hands, clips):
        v = cells.get((m, h, c))
        minutes = "" if not v or v[3] is None else f"{v[3]:.2f}"
        w.writerow([m, h, c, *(f"{x:.4f}" for x in v[:2]), v[2], minutes] if v else [m, h, c, "", "", 0, ""])
    write_text_atomic(cs, buf.getvalue())
    return md, cs


def draw(out: Path, methods, hands, clips, cells) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(
        1, len(methods), figsize=(1.6 + 1.3 * len(clips) * len(methods), 1.2 + 0.55 * len(hands)), squeeze=False
    )
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad("lightgrey")
    for ax, m in zip(axes[0], methods, strict=True):
        grid = np.array([[cells.get((m, h, c), (math.nan,))[0] for c in clips] for h in hands])
        im = ax.imshow(np.ma.masked_invalid(grid), vmin=0, vmax=1, cmap=cmap, aspect="auto")
        for (i, j), v in np.ndenumerate(grid):
            ax.text(
                j,
                i,
                "not run" if math.isnan(v) else f"{v:.2f}",
                ha="center",
                va="center",
                fontsize=8,
                color="black" if math.isnan(v) or v > 0.6 else "white",
            )
        ax.set_xticks(range(len(clips)), clips, rotation=30, ha="right", fontsize=8)
        ax.set_yticks(range(len(hands)), hands if ax is axes[0][0] else [""] * len(hands), fontsize=8)
        ax.set_title(m, fontsize=10)
    fig.colorbar(im, ax=axes[0].tolist(), label="ADD-AUC", shrink=0.8)
    heat = out / "heatmap.png"
    fig.savefig(heat, dpi=130, bbox_inches="tight")
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(1.5 + 1.2 * len(clips), 3.2))
    width = 0.8 / max(1, len(methods))
    for k, m in enumerate(methods):
        means, stds = [], []
        for c in clips:
            vals = [cells[(m, h, c)][0] for h in hands if (m, h, c) in cells]
            means.append(np.mean(vals) if vals else 0.0)
            stds.append(np.std(vals) if vals else 0.0)
        ax.bar(np.arange(len(clips)) + k * width, means, width, yerr=stds, label=m, capsize=2)
    ax.set_xticks(np.arange(len(clips)) + width * (len(methods) - 1) / 2, clips, rotation=20, ha="right")
    ax.set_ylim(0, 1)
    ax.set_ylabel("ADD-AUC (mean over hands)")
    ax.legend(fontsize=7, ncol=min(5, len(methods)))
    fig.savefig(out / "bars.png", dpi=130, bbox_inches="tight")
    plt.close(fig)
    return heat


def heatmap(roots: list[Path], out: Path, expected: dict[str, list[str]] | None = None) -> Path:
    """The eval artifacts under `roots` -> tables and figures in `out`; returns the heatmap PNG."""
    records = [r for root in roots for r in collect(root)]
    if not records:
        where = ", ".join(map(str, roots))
        raise StageError(
            f"{where}: no eval summaries or artifacts found (*-eval.json, *-eval.npz); "
            "run python -m src.eval.evaluate first"
        )
    records = once_per_seed(records)
    out.mkdir(parents=True, exist_ok=True)
    methods, hands, clips, cells = summarise(records, expected)
    md, cs = write_tables(out, methods, hands, clips, cells)
    log.info(
        "%d runs, %d methods x %d hands x %d clips; tables %s %s",
        len(records),
        len(methods),
        len(hands),
        len(clips),
        md,
        cs,
    )
    return draw(out, methods, hands, clips, cells)


@stage_main("heatmap", "collect eval results and draw the hand x clip ADD-AUC heatmap and tables", "eval.sweep_dir")
def main(cfg: DictConfig) -> Path:
    dirs, option = cfg.eval.sweep_dir, "eval.sweep_dir"
    if dirs is None:
        dirs, option = cfg.paths.outputs, "paths.outputs"
    roots = [Path(str(d)) for d in dirs] if OmegaConf.is_list(dirs) else [Path(str(dirs))]
    if not roots:
        raise StageError("eval.sweep_dir: an empty list; expected a folder or a list of folders")
    for root in roots:
        if not root.is_dir():
            raise StageError(f"{option}: {root} is not a folder")
    # several folders: their joined figures belong to none of them
    default = roots[0] / "figures" if len(roots) == 1 else Path(cfg.paths.outputs) / "figures"
    out = Path(cfg.eval.figures_dir) if cfg.eval.get("figures_dir") else default
    grid = OmegaConf.to_container(cfg.eval.grid, resolve=True) if cfg.eval.get("grid") else None
    if grid and set(grid) - set(GRID):
        raise StageError(f"eval.grid: unknown keys {sorted(set(grid) - set(GRID))}; expected some of {list(GRID)}")
    return heatmap(roots, out, grid)


if __name__ == "__main__":
    main()
