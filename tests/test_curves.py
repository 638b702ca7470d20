"""Learning curves and the time-to-solve table, on hand-made logs with known answers."""

from __future__ import annotations

import csv
import gzip
from pathlib import Path

from src.eval.sweep import time_to_solve
from src.rl.logger import COLUMNS


def rows(points: list[tuple[float, str]]) -> list[dict]:
    """(minutes since the command started, add_auc or '') -> log rows."""
    return [{"wall_s": str(60 * m - 30), "total_s": str(60 * m), "task": "0.5", "add_auc": a} for m, a in points]


def write_log(path: Path, log: list[dict]) -> None:
    """A log as training writes it (gzipped when `path` ends in .gz, as results folders keep it)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with gzip.open(path, "wt", newline="") if path.suffix == ".gz" else path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows({k: r.get(k, "") for k in COLUMNS} for r in log)


def test_time_to_solve_reads_the_last_evaluation_by_each_mark():
    log = rows([(0.5, ""), (1.0, "0.40"), (1.5, ""), (3.0, "0.70"), (3.5, "0.85"), (5.0, "0.90")])
    cells, solved = time_to_solve(log, (0.5, 2, 4, 8), 0.8)
    assert cells == ["no evaluation yet", "0.400", "0.850", "0.900 (ended at 5.0 min)"]
    assert solved == 3.5
    assert time_to_solve(log[:4], (2,), 0.8)[1] is None
    # a shared one-off startup of 1.5 min shifts every reading: by 4 min only the 0.40 evaluation is done
    cells, solved = time_to_solve(log, (2, 4), 0.8, startup_s=90.0)
    assert cells == ["no evaluation yet", "0.400"]
    assert solved == 5.0


def test_curves_entry_writes_the_table_and_the_figure(tmp_path, entry):
    write_log(tmp_path / "runs" / "a" / "log.csv", rows([(1.0, "0.40"), (2.5, "0.82")]))
    r = entry("src.eval.curves", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1].endswith("figures/curves.png")
    table = (tmp_path / "figures" / "time-to-solve.md").read_text()
    assert "| 0.400 | 0.820 (ended at 2.5 min) | 0.820 (ended at 2.5 min) | 2.5 |" in table
    assert (tmp_path / "figures" / "curves.png").stat().st_size > 0


def test_runs_that_differ_only_in_their_tag_keep_apart(tmp_path):
    from omegaconf import OmegaConf

    from src.eval.curves import load_runs

    for tag in ("", "-early_task_0.5"):
        run = tmp_path / f"seed0{tag}"
        run.mkdir()
        cfg = {"method": {"name": "ours"}, "hand": {"name": "allegro"}, "clip": {"name": "c"}, "seed": 0}
        OmegaConf.save(OmegaConf.create({**cfg, "run": {"tag": tag}}), run / "config.yaml")
        write_log(run / "log.csv", rows([(1.0, "0.5")]))
    assert sorted(load_runs(tmp_path)) == ["ours allegro c seed0", "ours allegro c seed0-early_task_0.5"]


def test_gzipped_logs_of_results_folders_load_like_plain_ones(tmp_path):
    from src.eval.curves import load_runs

    for name in ("plain/log.csv", "packed/log.csv.gz"):
        write_log(tmp_path / name, rows([(1.0, "0.40"), (2.5, "0.82")]))
    runs = load_runs(tmp_path)
    assert sorted(runs) == ["packed", "plain"]
    assert runs["packed"] == runs["plain"] and runs["packed"][-1]["add_auc"] == "0.82"
