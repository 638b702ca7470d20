"""Results as they are kept: the clip's floor, the eval summary and `python -m src.eval.collect`."""

from __future__ import annotations

import csv
import gzip
import io
import json

import numpy as np
import pytest
import torch
from conftest import last_line

from src import artifacts
from src.artifacts import ArtifactError, Provenance
from src.errors import StageError
from src.eval import summary
from src.eval.collect import collect, thin
from src.eval.metrics import static_floor


@pytest.fixture(scope="module")
def demos(synthetic_cache):
    """The two synthetic clips' demo artifacts, prepared once for the session (a few seconds each)."""
    from hydra import compose, initialize_config_dir

    from src.app.store import Store
    from src.entry import CONF_DIR

    cache = synthetic_cache
    out = {}
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        for clip in ("lidbox-0-100", "lidbox-0-300"):
            cfg = compose(config_name="config", overrides=[f"clip={clip}", f"paths.cache={cache}"])
            out[clip] = artifacts.load(Store(cfg).demo().path, "demo")
    return cache, out


def trajectory(demo) -> np.ndarray:
    return np.concatenate((demo["obj_pos"], demo["obj_quat"], demo["obj_hinge"][:, None]), axis=-1)


def floor_of(demo) -> float:
    f = lambda a: torch.as_tensor(a, dtype=torch.float32)  # noqa: E731
    return static_floor(f(trajectory(demo)), f(demo["part_points"]))


def test_floor_of_the_synthetic_clips(demos):
    # the box sits on its support until the lift; a rollout that leaves it there scores 0.397 and 0.132
    # (it settles by a fraction of a millimetre), the floor slightly more
    _, d = demos
    assert 0.396 < floor_of(d["lidbox-0-100"]) < 0.399
    assert 0.131 < floor_of(d["lidbox-0-300"]) < 0.134
    assert floor_of(d["lidbox-0-300"]) < floor_of(d["lidbox-0-100"])  # the longer clip moves the box longer


def test_floor_of_a_still_and_of_a_shifted_object():
    points = torch.rand(2, 40, 3) * 0.1
    still = torch.zeros(10, 8)
    still[:, 3] = 1.0
    assert static_floor(still, points) == pytest.approx(1.0)
    moved = still.clone()
    moved[1:, 0] += 0.03  # from frame 1 on the object is 3 cm away from where it started
    assert static_floor(moved, points) == pytest.approx((1.0 + 9 * (1 - 0.03 / 0.1)) / 10, abs=1e-5)


def eval_artifact(path, target, auc=(0.5, 0.7), floor=None, method="ours", seed=0, tag=""):
    E, T = len(auc), target.shape[0]
    arrays = {
        "achieved": np.repeat(target[None], E, 0).astype(np.float32),
        "target": target.astype(np.float32),
        "add": np.zeros((E, T, 2), np.float32),
        "alive": np.ones((E, T), bool),
        "thresholds": np.linspace(0, 0.1, 11).astype(np.float32),
        "success": np.ones((E, 11), np.float32),
        "add_auc": np.asarray(auc, np.float32),
    }
    meta = {"method": method, "hand": "allegro", "clip": "lidbox-0-100", "seed": seed, "iteration": 7}
    meta |= {"env_steps": 640, "train_wall_s": 12.5, "tau_max": 0.1}
    if floor is not None:
        meta["floor"] = floor
    artifacts.save(path, "eval", arrays, Provenance("eval", {"run": {"run": {"tag": tag}}}), meta)


def fake_run(run, compose, clip="lidbox-0-100", seed=0, tag="", rows=3):
    """A run directory as training leaves it: resolved config, log, checkpoints."""
    from omegaconf import OmegaConf

    cfg = compose(f"clip={clip}", f"seed={seed}", f"run.tag={tag}")
    run.mkdir(parents=True)
    OmegaConf.save(cfg, run / "config.yaml")
    with (run / "log.csv").open("w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["iteration", "total_s", "add_auc"])
        w.writerows([[i, 2 * i, "0.5" if i % 100 == 0 else ""] for i in range(1, rows + 1)])
    for name in ("best.pt", "last.pt", "policy.npz"):
        (run / name).write_bytes(b"x")
    return cfg


def test_thin_keeps_every_evaluation_and_the_last_row():
    table = [["iteration", "add_auc"]] + [[str(i), "0.5" if i % 97 == 0 else ""] for i in range(1, 1201)]
    kept = thin(table, 100)
    assert kept[0] == table[0] and len(kept) <= 100 + 1 + 12 + 1
    assert {r[0] for r in table[1:] if r[1]} <= {r[0] for r in kept[1:]}  # every evaluated row
    assert kept[-1] == table[-1] and kept[1] == table[1]
    assert thin(table[:50], 100) == table[:50]  # short logs stay whole


def test_collect_keeps_config_summaries_and_a_gzipped_log(tmp_path, compose):
    run = tmp_path / "runs" / "a"
    cfg = fake_run(run, compose, rows=1200)
    target = np.zeros((5, 8), np.float32)
    target[:, 3] = 1.0
    eval_artifact(run / "eval" / "best-eval.npz", target, floor=0.41)
    eval_artifact(run / "eval" / "last-eval.npz", target, auc=(0.2, 0.2), floor=0.41)
    (out,) = collect(tmp_path / "runs", tmp_path / "kept", 500, cfg)
    assert out.name == "ours-allegro-lidbox-0-100-seed0"
    files = sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file())
    assert files == ["config.yaml", "eval/best-eval.json", "eval/last-eval.json", "log.csv.gz"]
    s = summary.load(out / "eval" / "best-eval.json")
    assert s["add_auc"] == pytest.approx(0.6) and s["add_auc_std"] == pytest.approx(0.1)
    assert s["floor"] == pytest.approx(0.41) and s["episode_frames_alive"] == [5, 5] and s["iteration"] == 7
    rows = list(csv.reader(io.StringIO(gzip.decompress((out / "log.csv.gz").read_bytes()).decode())))
    assert 400 < len(rows) - 1 <= 520 and [r[0] for r in rows[1:] if r[2]] == [str(i) for i in range(100, 1201, 100)]
    first = (out / "log.csv.gz").read_bytes()
    collect(out, out, 500, cfg)  # into itself: the same bytes (no time in the gzip header)
    assert (out / "log.csv.gz").read_bytes() == first


def test_collect_takes_the_floor_from_the_demo_when_the_artifact_lacks_it(tmp_path, compose, demos):
    cache, d = demos
    base = compose(f"paths.cache={cache}")
    run = tmp_path / "runs" / "a"
    fake_run(run, compose)
    eval_artifact(run / "eval" / "best-eval.npz", trajectory(d["lidbox-0-100"]))
    (out,) = collect(run, tmp_path / "kept", 500, base)
    assert summary.load(out / "eval" / "best-eval.json")["floor"] == pytest.approx(floor_of(d["lidbox-0-100"]), 1e-5)
    other = tmp_path / "runs" / "b"
    fake_run(other, compose, seed=1)
    eval_artifact(other / "eval" / "best-eval.npz", trajectory(d["lidbox-0-300"])[:100] + 0.01, seed=1)
    with pytest.raises(StageError, match="not the object trajectory"):
        collect(other, tmp_path / "kept", 500, base)


def test_collect_refuses_two_runs_of_one_name_and_a_folder_without_runs(tmp_path, compose, entry):
    fake_run(tmp_path / "runs" / "a", compose)
    fake_run(tmp_path / "runs" / "b", compose)
    with pytest.raises(StageError, match="same run"):
        collect(tmp_path / "runs", tmp_path / "kept", 500, compose())
    (tmp_path / "empty").mkdir()
    r = entry("src.eval.collect", str(tmp_path / "empty"), f"eval.collect_to={tmp_path / 'kept'}")
    assert r.returncode == 2 and "no run directory" in r.stderr
    r = entry("src.eval.collect", str(tmp_path / "runs" / "a"))
    assert r.returncode == 2 and "eval.collect_to" in r.stderr
    r = entry("src.eval.collect", str(tmp_path / "runs" / "a"), f"eval.collect_to={tmp_path / 'one'}")
    assert r.returncode == 0, r.stderr
    assert last_line(r.stdout) == str(tmp_path / "one")


def test_summary_errors_name_the_file_and_the_field(tmp_path):
    good = {"schema": summary.SCHEMA, "method": "ours", "tag": "", "hand": "allegro", "clip": "lidbox-0-100"}
    good |= {"seed": 0, "checkpoint": "best", "iteration": None, "env_steps": None, "train_wall_s": None}
    good |= {"episodes": 2, "tau_max": 0.1, "add_auc": 0.5, "add_auc_std": 0.0, "floor": None}
    good |= {"episode_add_auc": [0.5, 0.5], "episode_frames_alive": [3, 3]}
    path = summary.write(tmp_path / "best-eval.json", good)
    assert summary.load(path) == good
    cases = [
        ({k: v for k, v in good.items() if k != "hand"}, "missing field 'hand'"),
        (good | {"seed": "0"}, "field 'seed' is '0', expected int"),
        (good | {"add_auc": None}, "field 'add_auc' is None"),
        (good | {"episode_add_auc": [0.5]}, "'episode_add_auc' has 1 values, 'episodes' says 2"),
        (good | {"schema": "eval-summary/0"}, "field 'schema'"),
    ]
    for data, msg in cases:
        path.write_text(json.dumps(data))
        with pytest.raises(ArtifactError, match=f"best-eval.json: .*{msg}"):
            summary.load(path)
    path.write_text("{not json")
    with pytest.raises(ArtifactError, match="not valid JSON"):
        summary.load(path)
