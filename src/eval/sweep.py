"""What a sweep left behind, read for the heatmap, the curves and the report (src/eval/report_tables.py).

Eval records: one per run directory (its preferred eval, `PREFERENCE`), a run found twice counted once, and
mean and std per (method, hand, clip). Training logs: a log.csv or log.csv.gz, minutes since the command
started and the time to solve.
"""

from __future__ import annotations

import csv
import gzip
import logging
from collections import defaultdict
from pathlib import Path

import numpy as np

from src import artifacts
from src.artifacts import ArtifactError
from src.eval import summary

log = logging.getLogger("heatmap")  # the heatmap's words, wherever the records are read
PREFERENCE = ("best", "kinematic", "last")  # which eval of a run counts, in order
GRID = ("methods", "hands", "clips")  # the keys of eval.grid


def collect(root: Path) -> list[dict]:
    """One record per run directory: method (with its run.tag), hand, clip, seed and the ADD-AUC of its
    preferred eval, read from the eval summaries (`*-eval.json`, as results folders keep them) or the eval
    artifacts (`*-eval.npz`) below `root`."""
    per_run: dict[str, dict] = {}
    paths = sorted([*root.rglob("*-eval.json"), *root.rglob("*-eval.npz")], key=lambda p: (str(p.parent), p.name))
    for path in paths:
        name = path.name.removesuffix(".json").removesuffix(".npz").removesuffix("-eval")
        try:
            if path.suffix == ".json":
                s = summary.load(path)
            else:
                art = artifacts.load(path, "eval")
                s = summary.summarise(art, name, art.meta.get("floor"))
        except ArtifactError as e:
            log.warning("skipping %s", e)
            continue
        rank = PREFERENCE.index(name) if name in PREFERENCE else len(PREFERENCE)
        key = str(path.parent.parent.resolve())  # evaluate writes into <run dir>/eval/
        if key not in per_run or rank < per_run[key]["rank"]:
            per_run[key] = {
                "method": f"{s['method']}{s['tag']}",
                "hand": s["hand"],
                "clip": s["clip"],
                "seed": s["seed"],
                "add_auc": s["add_auc"],
                "rank": rank,
                "path": str(path),
                "train_wall_s": s["train_wall_s"],
            }
    return list(per_run.values())


def once_per_seed(records: list[dict]) -> list[dict]:
    """The records with one run per (method, tag, hand, clip, seed): a second one (a folder given twice, a
    copied run) would pass for another seed, so it is left out with a warning naming both."""
    seen: dict[tuple, str] = {}
    kept = []
    for r in records:
        key = (r["method"], r["hand"], r["clip"], r["seed"])
        if key in seen:
            log.warning(
                "left out %s: %s seed %s again, as in %s (a copy? runs of other settings need their own run.tag)",
                r["path"],
                " ".join(map(str, key[:3])),
                key[3],
                seen[key],
            )
            continue
        seen[key] = r["path"]
        kept.append(r)
    return kept


def summarise(
    records: list[dict], expected: dict[str, list[str]] | None = None
) -> tuple[list[str], list[str], list[str], dict]:
    """Sorted methods, hands, clips and {(method, hand, clip): (mean, std, n_seeds, train_minutes)}.

    train_minutes is the mean wall time of training behind the evaluated checkpoints (None unless every
    run recorded it; `kinematic` does not train).

    `expected` {"methods"|"hands"|"clips": names} adds rows and columns that no run filled (shown as not run).
    """
    groups: dict[tuple, list[tuple[float, float | None]]] = defaultdict(list)  # (ADD-AUC, training minutes)
    for r in records:
        wall = r.get("train_wall_s")
        groups[(r["method"], r["hand"], r["clip"])].append((r["add_auc"], None if wall is None else wall / 60))
    expected = expected or {}
    found = [{k[i] for k in groups} | set(expected.get(name) or ()) for i, name in enumerate(GRID)]
    order = ["ours", "task_aux", "objdex", "maniptrans", "kinematic"]
    rank = {m: i for i, m in enumerate(order)}
    methods = sorted(found[0], key=lambda m: (rank.get(m.split("-", 1)[0], 99), m))  # variants after their method
    hands, clips = sorted(found[1]), sorted(found[2])
    cells = {}
    for k, runs in groups.items():
        aucs, minutes = zip(*runs, strict=True)
        mean_minutes = None if None in minutes else float(np.mean(minutes))
        cells[k] = (float(np.mean(aucs)), float(np.std(aucs)), len(aucs), mean_minutes)
    return methods, hands, clips, cells


def read_log(path: Path) -> list[list[str]]:
    """Header and rows of a log.csv or log.csv.gz."""
    with gzip.open(path, "rt", newline="") if path.suffix == ".gz" else path.open(newline="") as f:
        return list(csv.reader(f))


def minutes(row: dict, startup_s: float = 0.0) -> float:
    """Wall minutes of a log row since the training command started (older logs: since training started),
    plus `startup_s` seconds of shared one-off cost."""
    return (float(row.get("total_s") or row["wall_s"]) + startup_s) / 60


def time_to_solve(
    rows: list[dict], marks: tuple[float, ...], bar: float, startup_s: float = 0.0
) -> tuple[list[str], float | None]:
    """-> per mark (min) the last ADD-AUC evaluated by then, or why there is none; and the first minute
    with ADD-AUC >= bar (None if never)."""
    evals = [(minutes(r, startup_s), float(r["add_auc"])) for r in rows if r.get("add_auc")]
    end = minutes(rows[-1], startup_s)
    cells = []
    for m in marks:
        done = [v for t, v in evals if t <= m]
        if not done:
            cells.append("no evaluation yet")
        else:  # a run that ended before the mark keeps its last value, and says when it ended
            cells.append(f"{done[-1]:.3f}" + (f" (ended at {end:.1f} min)" if m > end + 1e-9 else ""))
    return cells, next((t for t, v in evals if v >= bar), None)
