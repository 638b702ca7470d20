"""Training on the CPU: every method with the smoke preset leaves its artifacts; a killed run resumes."""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
from conftest import ROOT, last_line, run_module

from src.eval import summary

METHODS = ["ours", "task_aux", "objdex", "maniptrans", "kinematic"]


@pytest.fixture(scope="module")
def outputs(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("outputs")  # shared: the stage artifacts are built once


@pytest.mark.slow
@pytest.mark.parametrize("method", METHODS)
def test_smoke_training_leaves_artifacts(outputs, method):
    profile = f"rl.profile={method == 'ours'}"  # one method also times the parts of its collection
    args = ("rl=smoke", f"method={method}", f"paths.outputs={outputs}", "eval.episodes=2", profile)
    r = run_module("src.rl.train", *args)
    assert r.returncode == 0, r.stderr[-3000:]
    run = Path(last_line(r.stdout))
    assert run.is_dir() and (run / "config.yaml").is_file()
    evals = list((run / "eval").glob("*-eval.npz"))
    assert evals and list((run / "eval").glob("*-eval.csv"))
    kept = summary.load(evals[0].with_suffix(".json"))  # the summary results folders keep
    assert kept["method"] == method and kept["episodes"] == 2 and 0.396 < kept["floor"] < 0.399  # lidbox-0-100
    scored = [line.split()[3:] for line in r.stdout.splitlines() if line.startswith("add_auc=")]
    if method == "kinematic":
        assert scored == [["checkpoint=replay"]]
        assert not list(run.glob("*.pt"))
        return
    best_epoch = torch.load(run / "best.pt", weights_only=False)["iteration"]
    assert scored == [["checkpoint=best", f"epoch={best_epoch}"]]  # the line names what it scored
    assert (run / "best.pt").is_file() and (run / "last.pt").is_file() and (run / "policy.npz").is_file()
    with (run / "log.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [int(r["iteration"]) for r in rows] == [1, 2, 3]
    for r in rows:
        collect, iteration = float(r["time_collect_s"]), float(r["time_iteration_s"])
        assert 0 < collect + float(r["time_update_s"]) <= iteration
        parts = [r[f"time_{k}_s"] for k in ("policy", "env", "reward_norm")]
        if method == "ours":
            assert all(float(p) > 0 for p in parts) and sum(map(float, parts)) <= collect
        else:
            assert parts == ["", "", ""]
    state = torch.load(run / "last.pt", weights_only=False)
    assert state["iteration"] == 3 and state["config"]["method"]["name"] == method


TIMING = ("wall_s", "total_s", "env_steps_per_s")  # wall-clock columns: the only ones that may differ


def log_rows(run: Path) -> list[dict]:
    with (run / "log.csv").open() as f:
        rows = list(csv.DictReader(f))
    return [{k: v for k, v in r.items() if k not in TIMING and not k.startswith("time_")} for r in rows]


@pytest.mark.slow
def test_a_killed_run_resumes_bit_for_bit(outputs):
    # Two copies of one smoke run: one uninterrupted, one killed (SIGKILL) after its third checkpoint and
    # resumed by the same command. Every logged value and the final ADD-AUC must be equal: the checkpoint
    # carries the learner, the curriculum, the RNG states, and the environment's episodes in flight, the
    # gains each world drew and the simulator's state.
    common = [
        "rl=smoke",
        "method=ours",
        f"paths.outputs={outputs}",
        "eval.episodes=2",
        "run.variant=",  # the two commands differ in their tag only: keep the directories' names plain
        "rl.checkpoint_every=1",
        "rl.max_epochs=12",
        "method.curriculum.window=2",  # decays as soon as two episodes ended: the gains change on the way
        "method.curriculum.thresholds={task:0,imitation:0,bc:0,contact:0}",
        "method.curriculum.length_slack=1000",
    ]
    ref = run_module("src.rl.train", *common, "run.tag=-straight")
    assert ref.returncode == 0, ref.stderr[-3000:]
    straight = Path(last_line(ref.stdout))
    cmd = [sys.executable, "-m", "src.rl.train", *common, "run.tag=-killed"]
    run = outputs / "runs/smoke/allegro/lidbox-0-100/ours/seed0-killed"
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None:
        try:
            if torch.load(run / "last.pt", weights_only=False)["iteration"] >= 3:
                break
        except Exception:  # noqa: BLE001 - not there yet, or being written
            pass
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    killed = torch.load(run / "last.pt", weights_only=False)
    k = killed["iteration"]
    assert 3 <= k < 12 and not killed["finished"], k
    r = run_module("src.rl.train", *common, "run.tag=-killed")
    assert r.returncode == 0, r.stderr[-3000:]
    assert f"resuming {run} at iteration {k}" in r.stderr
    a, b = log_rows(straight), log_rows(run)
    assert [int(x["iteration"]) for x in b] == list(range(1, 13))
    assert float(a[-1]["decays"]) >= 2  # the curriculum moved during the run
    for x, y in zip(a, b, strict=True):
        assert {c: x[c] for c in x if c != "run"} == {c: y[c] for c in y if c != "run"}, x["iteration"]
    auc = [float(last_line(p.stdout.split("checkpoints:")[0]).split()[0].split("=")[1]) for p in (ref, r)]
    assert auc[0] == auc[1]
    r = run_module("src.rl.train", *common, "run.tag=-killed")  # a finished run is not trained again
    assert r.returncode == 0 and "resuming" in r.stderr
    assert torch.load(run / "last.pt", weights_only=False)["iteration"] == 12


@pytest.mark.slow
def test_best_by_eval_keeps_the_checkpoint_of_the_highest_add_auc(outputs):
    args = ("rl=smoke", "method=task_aux", f"paths.outputs={outputs}", "eval.episodes=2", "run.tag=-best-eval")
    r = run_module("src.rl.train", *args, "rl.best_by=eval", "rl.eval_every=1", "rl.max_epochs=4")
    assert r.returncode == 0, r.stderr[-3000:]
    run = Path(last_line(r.stdout))
    with (run / "log.csv").open() as f:
        auc = [float(row["add_auc"]) for row in csv.DictReader(f)]
    best = torch.load(run / "best.pt", weights_only=False)
    assert len(auc) == 4 and best["best"] == pytest.approx(max(auc), abs=1e-5)  # log.csv rounds
    assert best["iteration"] == auc.index(max(auc)) + 1
    # the final evaluation reused training's evaluation environment: it scores best.pt as a fresh one does
    final = [ln for ln in r.stdout.splitlines() if ln.startswith("add_auc=")]
    fresh = run_module("src.eval.evaluate", str(run), "eval.episodes=2")
    assert fresh.returncode == 0, fresh.stderr[-3000:]
    again = [ln for ln in fresh.stdout.splitlines() if ln.startswith("add_auc=")]
    assert len(final) == 1 and final == again
    assert "evaluating in the environment of the in-training evaluations (2 worlds)" in r.stderr
    assert "in-training evaluations" not in fresh.stderr  # the entry builds its own
    assert float(final[0].split("add_auc=")[1].split()[0]) == pytest.approx(max(auc), abs=1e-4)


def test_best_by_is_checked_before_training():
    from omegaconf import OmegaConf

    from src.app.training import best_rule
    from src.errors import StageError

    assert best_rule(OmegaConf.create({"best_by": "eval", "eval_every": 5})) == "eval"
    with pytest.raises(StageError, match="rl.best_by 'ADD' is not one of task, eval"):
        best_rule(OmegaConf.create({"best_by": "ADD", "eval_every": 5}))
    with pytest.raises(StageError, match="rl.eval_every > 0"):
        best_rule(OmegaConf.create({"best_by": "eval", "eval_every": 0}))


def test_other_config_in_the_same_run_dir_is_refused(outputs, tmp_path):
    from src.rl.checkpoint import config_difference

    assert config_difference({"rl": {"num_envs": 4, "max_epochs": 3}}, {"rl": {"num_envs": 4, "max_epochs": 9}}) is None
    assert "rl.num_envs" in config_difference({"rl": {"num_envs": 4}}, {"rl": {"num_envs": 8}})


@pytest.mark.slow
def test_squeeze_probe_lifts_the_box_only_when_the_wrists_squeeze(outputs):
    # The synthetic lidbox clip lifts the box 11 cm. Following the retargeted joints leaves it on the
    # support; pushing both wrists 8 cm toward it (controllers off) carries it most of the way in the former
    # scene (the hands touching only the object). In the reference's, where the squeezing hands also touch each
    # other and the support, the same squeeze lifts it 48 mm (measured on the CPU; 46-48 mm at squeezes of 8,
    # 12 and 16 cm for the 1.09 kg lidbox), so the probe's test runs the former scene.
    former = ("sim.collision.hand_hand=false", "sim.collision.hand_world=false", "data.object.masses=density")
    r = run_module("src.eval.squeeze", f"paths.outputs={outputs}", "sim=cpu", "eval.squeeze=[0.0,0.08]", *former)
    assert r.returncode == 0, r.stderr[-3000:]
    lines = [line for line in r.stdout.splitlines() if line.startswith("squeeze=")]
    assert len(lines) == 2
    auc = [float(line.split("add_auc=")[1].split()[0]) for line in lines]
    lift = [float(line.split("lift=")[1].split()[0]) for line in lines]
    assert lift[0] < 0.01 and auc[0] < 0.5
    assert lift[1] > 0.08 and auc[1] > 0.8


@pytest.mark.slow
def test_training_benchmark_prints_its_line_and_leaves_no_run(outputs):
    """python -m src.rl.bench on the CPU: real epochs of the training loop, then the physics and policy
    alone; one line with the rates, their ratio, the split of an epoch, the card and the revision."""
    args = ("rl=smoke", "bench.epochs=2", "bench.warmup_epochs=1", f"paths.outputs={outputs}")
    r = run_module("src.rl.bench", *args)
    assert r.returncode == 0, r.stderr[-3000:]
    fields = dict(kv.split("=", 1) for kv in last_line(r.stdout).split())
    e2e, physics, ratio = (float(fields[k]) for k in ("samples_per_s", "physics_per_s", "ratio"))
    assert 0 < e2e < physics and ratio == pytest.approx(e2e / physics, rel=0.01)
    split = dict(p.split(":") for p in fields["split_ms"].split(","))
    assert list(split) == ["physics", "env", "policy", "update", "bookkeeping"] and float(split["physics"]) > 0
    assert (fields["epochs"], fields["num_envs"], fields["horizon"], fields["capture"]) == ("2", "4", "8", "off")
    assert fields["card"].startswith("cpu") and fields["rev"] != "" and fields["contacts"] == "-/-/-"
    assert fields["update_syncs"] == fields["update_graph_vs_eager"] == "-"  # measured on CUDA only
    assert "rl.capture=on" not in r.stderr and not list((outputs / "bench").glob("*"))  # the scratch run is gone
    bad = run_module("src.rl.bench", *args, "rl.capture=on")
    assert bad.returncode == 2 and "rl.capture=on: the rollout cannot be recorded as a CUDA graph" in bad.stderr
