"""`python -m src.eval.terms`: the kinematic replay's reward terms under a method's training conditions."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest
import torch
from conftest import last_line, run_in_process, run_module
from omegaconf import OmegaConf

from src.app.store import Store
from src.eval.terms import COLUMNS, replay_terms


def test_replay_terms_count_slots_and_compare_with_the_gates(entry, stage_outputs):
    r = entry("src.eval.terms", "method=ours", f"paths.outputs={stage_outputs}", "sim=cpu", "device=cpu")
    assert r.returncode == 0, r.stderr
    out = r.stdout.strip().splitlines()[-1]
    assert out.endswith("terms/allegro-lidbox-0-100-ours.csv")
    with open(out) as f:
        rows = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    assert list(rows[0]) == list(COLUMNS)
    assert [r["step"] for r in rows] == list(range(1, 100))  # the whole short clip: no early reset
    assert rows[0]["task"] > 0.95 and rows[0]["err_pos"] < 0.005  # the box starts at its demonstrated pose
    for row in rows:
        assert 0.0 <= row["contact"] <= 1.0 and 0.0 <= row["task"] <= 1.0
        assert row["slots_both"] <= min(row["slots_demo"], row["slots_replay"]) + 1e-6
        assert (row["gap_mm"] != row["gap_mm"]) == (row["slots_demo"] == 0)  # NaN exactly without demo contact
        assert row["bc"] > 0.999  # the replay's PD targets are the retargeted joints
    assert max(row["slots_demo"] for row in rows) > 0  # the demonstration touches the box
    assert max(row["slots_both"] for row in rows) > 0  # and so, somewhere, does the replay: the sensors read
    gaps = [row["gap_mm"] for row in rows if row["gap_mm"] == row["gap_mm"]]
    # mm; 200: the distance cap. The closest approach of the replay: under 5 mm in the former scene, 9.2 mm
    # in the reference's (its armature 0.1 and damping 1.0 slow the wrists' tracking; the hands touch the support)
    assert gaps and all(-50.0 < g < 200.0 for g in gaps) and min(gaps) < 10.0
    gates = {ln.split(":")[0][5:]: ln for ln in r.stdout.splitlines() if ln.startswith("gate ")}
    assert list(gates) == ["task", "imitation", "bc", "contact", "length"]
    # the gates read the episodes as the curriculum's deques do: weighted per-step means over the whole clip,
    # which for episodes that all reach the clip's end are the weights times the steps' means
    weights = {"task": 1.0, "imitation": 0.3, "bc": 0.3, "contact": 3.0}  # conf/env/default.yaml
    for k, w in weights.items():
        got = float(gates[k].split("weighted mean a step ")[1].split()[0])
        assert got == pytest.approx(w * sum(row[k] for row in rows) / len(rows), abs=2e-4), gates[k]
    assert "mean episode length 99.0000" in gates["length"] and "passes" in gates["length"]
    # the lift: the demonstration lifts the box (8-12 cm, data.synthetic.lift); the line reads the columns
    demo_rise, rise = max(row["demo_rise_mm"] for row in rows), max(row["rise_mm"] for row in rows)
    assert 80.0 - 1.0 <= demo_rise <= 120.0 + 1.0 and abs(rows[0]["rise_mm"]) < 5.0
    lift = next(ln for ln in r.stdout.splitlines() if ln.startswith("lift: "))
    share = f"{100 * rise / demo_rise:.0f} % of the demonstration's {demo_rise:.1f} mm"
    assert lift == f"lift: the object rose at most {rise:.1f} mm, {share}"
    # the grasp window: 60 steps from the demonstration's first 2 cm of rise
    start = next(i for i, row in enumerate(rows) if row["demo_rise_mm"] >= 20.0)
    window = rows[start : start + 60]
    grasp = next(ln for ln in r.stdout.splitlines() if ln.startswith("grasp "))
    assert grasp.startswith(f"grasp (steps {start + 1}-{start + len(window)}): median gap ")
    shared = sum(w["slots_both"] for w in window) / sum(w["slots_demo"] for w in window)
    assert f"shared slots {100 * shared:.0f} % of the demonstration's" in grasp and "0 of 4 episodes ended" in grasp


def test_a_saved_curriculum_sets_the_replays_conditions(compose, stage_outputs):
    """eval.terms_gains=checkpoint: the checkpoint's curriculum state (here, gains already at zero at epoch 900)
    replaces training's first epoch: the controller no longer holds the box."""
    over = ("method=ours", f"paths.outputs={stage_outputs}", "sim=cpu", "device=cpu", "env.actions.mode=kinematic")
    store = Store(compose(*over))
    first = replay_terms(store)
    c = first.curriculum
    assert c is not None and c.upper[0] == 80.0 and c.decays == 0  # conf/method/ours.yaml's kp_init
    state = c.state_dict()
    state.update(upper=[0.0, 0.0, state["upper"][2]], decays=30)
    saved = replay_terms(store, saved={"curriculum": state, "iteration": 900})
    assert saved.curriculum.decays == 30
    kp = first.conditions.gains.kp  # (worlds, 7) drawn per world and DoF in [0.8, 1] x 80
    assert kp.min() >= 64.0 - 1e-4 and kp.max() <= 80.0 + 1e-4 and kp.std() > 0
    assert saved.conditions.gains.kp.abs().max() == 0.0
    # without the controller the box stays lower and further from the demonstration: at kp 80 it carries part
    # of the 1.09 kg lidbox (it sags about m g / kp, 13 cm, so it lifts the box a little, the hands not at all)
    err = [sum(row["err_pos"] for row in r.rows) / len(r.rows) for r in (first, saved)]
    rise = [sum(row["rise_mm"] for row in r.rows) / len(r.rows) for r in (first, saved)]
    assert err[1] > err[0] and rise[0] > rise[1] + 1.0, (err, rise)


def test_a_saved_maniptrans_schedule_is_read_at_its_epoch(compose, stage_outputs):
    over = (
        "method=maniptrans",
        f"paths.outputs={stage_outputs}",
        "sim=cpu",
        "device=cpu",
        "env.actions.mode=kinematic",
    )
    store = Store(compose(*over))
    first = replay_terms(store)
    final = replay_terms(store, saved={"curriculum": {"last": {}}, "iteration": int(store.cfg.rl.max_epochs)})
    # conf/method/maniptrans.yaml: gravity 0 -> 9.81 - 0.005, friction 4 -> 1, object limit 0.1 -> 0.03 m
    assert first.conditions.gravity[2] == pytest.approx(0.0) and first.conditions.friction == pytest.approx(4.0)
    assert final.conditions.gravity[2] == pytest.approx(-9.805) and final.conditions.friction == pytest.approx(1.0)
    assert final.conditions.limits[1] == pytest.approx(0.03) and first.conditions.limits[1] == pytest.approx(0.1)


@pytest.mark.parametrize(
    "args, message",
    [
        (("eval.terms_gains=latest",), "eval.terms_gains=latest: expected first or checkpoint"),
        (("eval.terms_gains=checkpoint",), "eval.terms_gains=checkpoint needs a trained run"),
    ],
)
def test_terms_gains_are_checked_by_name(args, message, stage_outputs):
    r = run_in_process("src.eval.terms", *args, f"paths.outputs={stage_outputs}", "sim=cpu", "device=cpu")
    assert r.returncode == 2 and message in r.stderr, r.stderr


@pytest.mark.slow
def test_a_trained_policy_gets_its_terms_for_its_mean_and_its_sampled_actions(stage_outputs):
    args = ("rl=smoke", "method=ours", f"paths.outputs={stage_outputs}", "eval.episodes=2", "run.tag=-terms")
    r = run_module("src.rl.train", *args)
    assert r.returncode == 0, r.stderr[-3000:]
    run = Path(last_line(r.stdout))
    r = run_module("src.eval.terms", str(run), f"paths.outputs={stage_outputs}")
    assert r.returncode == 0, r.stderr[-3000:]
    stem = stage_outputs / "terms" / "smoke-allegro-lidbox-0-100-ours-seed0-terms-best"
    lines = r.stdout.strip().splitlines()
    assert lines[-2:] == [f"{stem}-mean.csv", f"{stem}-sampled.csv"]
    runs = {}
    for mode in ("mean", "sampled"):
        assert f"== best.pt's {mode} actions" in r.stdout
        runs[mode] = read_rows(Path(f"{stem}-{mode}.csv"))
        assert [row["step"] for row in runs[mode]] == list(range(1, 100))  # early reset off: the whole clip
        assert all(0.0 <= row["bc"] <= 1.0 and 0.0 <= row["contact"] <= 1.0 for row in runs[mode])
    gates = [ln for ln in r.stdout.splitlines() if ln.startswith("gate ")]
    assert len(gates) == 10 and all("best.pt's" in ln for ln in gates)  # 5 gates for each of the two
    assert any(abs(a["bc"] - b["bc"]) > 1e-3 for a, b in zip(runs["mean"], runs["sampled"], strict=True))
    # the checkpoint's own actions: neither the replay's targets nor zero (mid-range) hybrid actions
    cfg = OmegaConf.load(run / "config.yaml")
    cfg.sim.backend, cfg.device = "cpu", "cpu"
    zeros = replay_terms(Store(cfg), act=lambda obs: torch.zeros(obs.shape[0], 44)).rows
    assert max(row["bc"] for row in runs["mean"]) < 0.99
    assert any(abs(a["bc"] - z["bc"]) > 1e-3 for a, z in zip(runs["mean"], zeros, strict=True))
    sampled = Path(f"{stem}-sampled.csv").read_text()
    again = run_module("src.eval.terms", f"eval.target={run}", f"paths.outputs={stage_outputs}")
    assert again.returncode == 0 and Path(f"{stem}-sampled.csv").read_text() == sampled  # seeded
    # under the conditions its checkpoint saved: its own CSVs, the epoch named
    own = run_in_process("src.eval.terms", str(run), f"paths.outputs={stage_outputs}", "eval.terms_gains=checkpoint")
    assert own.returncode == 0, own.stderr[-3000:]
    assert last_line(own.stdout) == f"{stem}-saved-sampled.csv" and "(its saved curriculum)" in own.stderr


@pytest.mark.slow
def test_a_target_that_does_not_learn_is_refused_with_the_replay_command(stage_outputs):
    args = ("rl=smoke", "method=kinematic", f"paths.outputs={stage_outputs}", "eval.episodes=1", "run.tag=-terms")
    r = run_module("src.rl.train", *args)
    assert r.returncode == 0, r.stderr[-3000:]
    r = run_in_process("src.eval.terms", last_line(r.stdout), f"paths.outputs={stage_outputs}")
    assert r.returncode == 2 and "kinematic does not learn" in r.stderr
    assert "its replay: python -m src.eval.terms hand=allegro clip=lidbox-0-100 method=kinematic" in r.stderr


@pytest.mark.slow
def test_checkpoint_conditions_are_refused_for_a_method_without_a_curriculum(stage_outputs):
    args = ("rl=smoke", "method=task_aux", f"paths.outputs={stage_outputs}", "eval.episodes=1", "run.tag=-terms")
    r = run_module("src.rl.train", *args)
    assert r.returncode == 0, r.stderr[-3000:]
    r = run_in_process(
        "src.eval.terms", last_line(r.stdout), f"paths.outputs={stage_outputs}", "eval.terms_gains=checkpoint"
    )
    assert r.returncode == 2 and "eval.terms_gains=checkpoint: task_aux has no curriculum" in r.stderr, r.stderr


def read_rows(path: Path) -> list[dict[str, float]]:
    with path.open() as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
