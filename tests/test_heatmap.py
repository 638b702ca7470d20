"""The heatmap and tables from a fabricated sweep directory of eval artifacts."""

from __future__ import annotations

import csv

import numpy as np
from conftest import last_line

from src import artifacts
from src.artifacts import Provenance


def write_eval(path, method, hand, clip, seed, auc, train_wall_s=None, tag="", run_dir=None):
    E, T, S = 2, 5, 11
    arrays = {
        "achieved": np.zeros((E, T, 8), np.float32),
        "target": np.zeros((T, 8), np.float32),
        "add": np.zeros((E, T, 2), np.float32),
        "alive": np.ones((E, T), bool),
        "thresholds": np.linspace(0, 0.1, S).astype(np.float32),
        "success": np.ones((E, S), np.float32),
        "add_auc": np.full(E, auc, np.float32),
    }
    run_dir = run_dir or str(path.parent.parent)
    meta = {"method": method, "hand": hand, "clip": clip, "seed": seed, "run_dir": run_dir}
    if train_wall_s is not None:
        meta["train_wall_s"] = train_wall_s
    config = {"run": {"run": {"tag": tag}, "m": method, "h": hand, "c": clip, "s": seed}}
    artifacts.save(path, "eval", arrays, Provenance("eval", config), meta)


def test_heatmap_from_fabricated_sweep(tmp_path, entry):
    values = {}
    for m in ("ours", "objdex"):
        for h in ("allegro", "schunk", "inspire"):
            for c in ("lidbox-0-100", "lidbox-0-300"):
                if (m, h, c) == ("objdex", "inspire", "lidbox-0-300"):
                    continue  # a cell the budget did not allow
                for s in (0, 1):
                    auc = 0.5 + 0.1 * s + (0.2 if m == "ours" else 0.0)
                    values.setdefault((m, h, c), []).append(auc)
                    path = tmp_path / m / h / c / f"seed{s}" / "eval" / "best-eval.npz"
                    write_eval(path, m, h, c, s, auc, train_wall_s=120.0 + 120 * s if m == "ours" else None)
    # a last-checkpoint eval of the same run must not count twice
    write_eval(
        tmp_path / "ours" / "allegro" / "lidbox-0-100" / "seed0" / "eval" / "last-eval.npz",
        "ours",
        "allegro",
        "lidbox-0-100",
        0,
        0.0,
    )
    r = entry("src.eval.heatmap", str(tmp_path))
    assert r.returncode == 0, r.stderr
    png = last_line(r.stdout)
    assert png.endswith("heatmap.png") and (tmp_path / "figures" / "bars.png").exists()
    with (tmp_path / "figures" / "results.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2 * 3 * 2
    got = {(r["method"], r["hand"], r["clip"]): r for r in rows}
    assert float(got[("ours", "allegro", "lidbox-0-100")]["add_auc_mean"]) == np.float32(np.mean([0.7, 0.8]))
    assert got[("ours", "allegro", "lidbox-0-100")]["seeds"] == "2"
    assert got[("objdex", "inspire", "lidbox-0-300")]["seeds"] == "0"
    assert got[("ours", "allegro", "lidbox-0-100")]["train_minutes"] == "3.00"  # mean of 2 and 4 minutes
    assert got[("objdex", "allegro", "lidbox-0-100")]["train_minutes"] == ""  # not recorded
    md = (tmp_path / "figures" / "results.md").read_text()
    assert "not run" in md and "| ours | schunk |" in md
    assert "| ours | allegro | 0.750 +- 0.050 (n=2, 3.0 min) |" in md


def test_heatmap_grid_lists_cells_no_run_filled(tmp_path, entry):
    write_eval(tmp_path / "a" / "eval" / "best-eval.npz", "ours", "allegro", "lidbox-0-100", 0, 0.6)
    r = entry("src.eval.heatmap", str(tmp_path), "eval.grid={methods:[ours,objdex],hands:[allegro,schunk]}")
    assert r.returncode == 0, r.stderr
    md = (tmp_path / "figures" / "results.md").read_text()
    assert "| ours | allegro | 0.600 +- 0.000 (n=1) |" in md
    assert "| objdex | schunk | not run |" in md and "| ours | schunk | not run |" in md
    default = entry("src.eval.heatmap", f"paths.outputs={tmp_path}")  # no folder given: paths.outputs
    assert default.returncode == 0, default.stderr
    assert last_line(default.stdout) == str(tmp_path / "figures" / "heatmap.png")
    bad = entry("src.eval.heatmap", str(tmp_path), "eval.grid={hand:[allegro]}")
    assert bad.returncode != 0 and "eval.grid" in bad.stderr


def test_heatmap_joins_several_results_folders(tmp_path, entry):
    write_eval(tmp_path / "gpu" / "a" / "eval" / "best-eval.npz", "ours", "allegro", "lidbox-0-100", 0, 0.8)
    write_eval(tmp_path / "cpu" / "b" / "eval" / "kinematic-eval.npz", "kinematic", "schunk", "lidbox-0-100", 0, 0.4)
    figures = tmp_path / "joined"
    both = f"eval.sweep_dir=[{tmp_path / 'gpu'},{tmp_path / 'cpu'}]"
    r = entry("src.eval.heatmap", both, f"eval.figures_dir={figures}")
    assert r.returncode == 0, r.stderr
    assert not (tmp_path / "gpu" / "figures").exists()  # joined figures never land in one of the folders
    md = (figures / "results.md").read_text()
    assert "| ours | allegro | 0.800 +- 0.000 (n=1) |" in md
    assert "| kinematic | schunk | 0.400 +- 0.000 (n=1) |" in md
    assert "| ours | schunk | not run |" in md
    twice = entry(
        "src.eval.heatmap", f"eval.sweep_dir=[{tmp_path / 'gpu'},{tmp_path / 'gpu'}]", f"eval.figures_dir={figures}"
    )
    assert twice.returncode == 0, twice.stderr
    assert "left out" in twice.stderr and "ours allegro lidbox-0-100 seed 0 again" in twice.stderr
    assert "| ours | allegro | 0.800 +- 0.000 (n=1) |" in (figures / "results.md").read_text()  # counted once
    missing = entry("src.eval.heatmap", f"eval.sweep_dir=[{tmp_path / 'gpu'},{tmp_path / 'nope'}]")
    assert missing.returncode != 0 and "eval.sweep_dir" in missing.stderr and "nope" in missing.stderr


def test_heatmap_keeps_variants_apart_and_one_run_once(tmp_path, entry):
    # two variants of one seed (run.tag) are two methods, not two seeds
    write_eval(tmp_path / "a" / "eval" / "best-eval.npz", "ours", "allegro", "lidbox-0-100", 0, 0.8, tag="-pace_true")
    write_eval(tmp_path / "b" / "eval" / "best-eval.npz", "ours", "allegro", "lidbox-0-100", 0, 0.4)
    # one run evaluated twice, its stored run_dir spelled differently (relative, then absolute)
    write_eval(tmp_path / "c" / "eval" / "best-eval.npz", "objdex", "allegro", "lidbox-0-100", 0, 0.5, run_dir="rel/c")
    write_eval(tmp_path / "c" / "eval" / "last-eval.npz", "objdex", "allegro", "lidbox-0-100", 0, 0.1, run_dir="/abs/c")
    r = entry("src.eval.heatmap", str(tmp_path))
    assert r.returncode == 0, r.stderr
    md = (tmp_path / "figures" / "results.md").read_text()
    assert "| ours | allegro | 0.400 +- 0.000 (n=1) |" in md
    assert "| ours-pace_true | allegro | 0.800 +- 0.000 (n=1) |" in md
    assert "| objdex | allegro | 0.500 +- 0.000 (n=1) |" in md  # the best checkpoint's eval, once
    rows = [line.split(" | ")[0] for line in md.splitlines() if line.startswith("| ") and "---" not in line]
    assert rows[1:] == ["| ours", "| ours-pace_true", "| objdex"]  # a variant sorts after its method


def test_curves_refuses_a_list_of_folders(tmp_path, entry):
    r = entry("src.eval.curves", f"eval.sweep_dir=[{tmp_path},{tmp_path}]")
    assert r.returncode != 0 and "eval.sweep_dir" in r.stderr and "one folder" in r.stderr


def test_heatmap_reads_the_eval_summaries_results_folders_keep(tmp_path, entry):
    from src.eval import summary

    def write_summary(run, seed, auc, tag=""):
        s = {"schema": summary.SCHEMA, "method": "ours", "tag": tag, "hand": "schunk", "clip": "lidbox-0-300"}
        s |= {"seed": seed, "checkpoint": "best", "iteration": 3, "env_steps": 30, "train_wall_s": 60.0 * (seed + 1)}
        s |= {"episodes": 2, "tau_max": 0.1, "add_auc": auc, "add_auc_std": 0.0, "floor": 0.13}
        s |= {"episode_add_auc": [auc, auc], "episode_frames_alive": [5, 5]}
        summary.write(tmp_path / run / "eval" / "best-eval.json", s)

    write_summary("a", 0, 0.3)
    write_summary("b", 1, 0.5)
    # a run with both its summary and its artifact counts once
    write_eval(tmp_path / "b" / "eval" / "best-eval.npz", "ours", "schunk", "lidbox-0-300", 1, 0.5)
    (tmp_path / "c" / "eval").mkdir(parents=True)
    (tmp_path / "c" / "eval" / "best-eval.json").write_text('{"schema": "eval-summary/1"}')  # broken: skipped
    r = entry("src.eval.heatmap", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert "skipping" in r.stderr and "missing field" in r.stderr
    md = (tmp_path / "figures" / "results.md").read_text()
    assert "| ours | schunk | 0.400 +- 0.100 (n=2, 1.5 min) |" in md
