"""Run directories: their names follow the overrides that can change the policy, and one process at a time
works in one (src/rundir.py, src/runlock.py)."""

from __future__ import annotations

import json
import logging
import os
import socket
import subprocess
import sys
import time

import pytest
from conftest import ROOT

from src.errors import StageError
from src.rundir import variant
from src.runlock import LOCK_NAME, STALE_S, RunDirBusy, RunLock

BASE = "outputs/runs/default/allegro/lidbox-0-100/ours/seed0"


# ----------------------------------------------------------------------------------------------- names
def test_overrides_that_change_the_policy_name_the_run():
    assert variant([]) == ""
    assert variant(["rl.ppo.lr=1e-3"]) == "-rl.ppo.lr_0.001"
    assert variant(["rl.ppo.lr=0.001"]) == variant(["rl.ppo.lr=1e-3"])  # one value, one directory
    assert (
        variant(["sim=cpu", "rl.ppo.lr=1e-3"]) == variant(["rl.ppo.lr=1e-3", "sim=cpu"]) == ("-rl.ppo.lr_0.001-sim_cpu")
    )
    assert variant(["rl.ppo.lr=1e-3", "rl.ppo.lr=3e-4"]) == "-rl.ppo.lr_0.0003"  # the last one counts
    assert variant(["rl.max_epochs=300"]) == "-rl.max_epochs_300"  # the budget changes the curriculum
    assert variant(["rl.max_minutes=30"]) == ""  # a safety net: more minutes continue the same run
    assert variant(["env.rewards.weights.contact=1.0", "+foo=true"]) == "-env.rewards.weights.contact_1.0-foo_true"


def test_keys_in_the_path_or_without_effect_do_not_split():
    same = [
        "hand=schunk",
        "clip=booklet-0-300",
        "method=objdex",
        "seed=3",
        "rl=smoke",
        "run.tag=-x",
        "device=cpu",
        "dry_run=true",
        "paths.outputs=/tmp/o",
        "paths.cache=/tmp/c",
        "data.root=/data/arctic",
        "eval.episodes=2",
        "logger=wandb",
        "logger.print_every=5",
        "rl.checkpoint_every=3",
        "rl.profile=true",
        "bench.steps=5",
        "hydra/launcher=joblib",
        "hydra.launcher.n_jobs=2",
    ]
    assert variant(same) == ""


def test_values_that_are_not_plain_words_are_hashed():
    v = variant(["rl.ppo.hidden=[64,64]"])
    assert v.startswith("-h") and len(v) == 12
    assert v != variant(["rl.ppo.hidden=[64,32]"])
    long = [f"env.rewards.weights.{k}=0.5" for k in ("task", "imitation", "bc", "contact", "action", "force")]
    assert variant(long).startswith("-h") and len(variant(long)) == 12


def test_compose_and_the_command_line_name_a_run_alike(compose, entry):
    assert compose().run.dir == BASE
    cfg = compose("rl.ppo.lr=1e-3", "eval.episodes=3")
    assert cfg.run.dir == BASE + "-rl.ppo.lr_0.001" and list(cfg.run.overrides) == ["rl.ppo.lr=1e-3"]
    assert compose("rl.ppo.lr=1e-3", "run.variant=-mine").run.dir == BASE + "-mine"  # given: kept
    r = entry("src.rl.train", "rl.ppo.lr=1e-3", "eval.episodes=3", "dry_run=true")
    assert r.returncode == 0, r.stderr
    assert f"run directory: {BASE}-rl.ppo.lr_0.001\n" in r.stderr


def test_each_sweep_job_gets_its_own_directory(entry):
    r = entry("src.rl.train", "-m", "rl.ppo.lr=3e-4,1e-3", "seed=0,1", "dry_run=true")
    assert r.returncode == 0, r.stderr
    dirs = [ln.split("run directory: ")[1] for ln in r.stderr.splitlines() if "run directory: " in ln]
    base = "outputs/runs/default/allegro/lidbox-0-100/ours/seed"
    assert sorted(dirs) == sorted(f"{base}{s}-rl.ppo.lr_{lr}" for s in (0, 1) for lr in ("0.0003", "0.001"))


# ------------------------------------------------------------------------------------------------ lock
HOLD = """
import sys, time
from src.runlock import RunLock
with RunLock(sys.argv[1]):
    print("locked", flush=True)
    time.sleep(120)
"""


def hold(run_dir) -> subprocess.Popen:
    """A real process holding the lock of `run_dir` (until killed)."""
    p = subprocess.Popen([sys.executable, "-c", HOLD, str(run_dir)], cwd=ROOT, stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "locked"
    return p


def test_training_in_a_locked_run_dir_is_refused_with_the_holder(tmp_path, entry):
    run = tmp_path / "run"
    holder = hold(run)
    try:
        r = entry("src.rl.train", "rl=smoke", f"run.dir={run}", f"paths.outputs={tmp_path}", timeout=120)
    finally:
        holder.kill()
        holder.wait()
    assert r.returncode == 2, r.stderr[-2000:]
    line = r.stderr.strip()
    assert "\n" not in line and "Traceback" not in line
    assert f"PID {holder.pid} on host {socket.gethostname()}" in line and "run.tag=" in line
    assert not (run / "config.yaml").exists()  # the refused process wrote nothing there


def test_lock_of_a_killed_process_is_taken_over(tmp_path, caplog):
    run = tmp_path / "run"
    holder = hold(run)
    holder.kill()  # SIGKILL: no clean-up, the lock file stays
    holder.wait()
    assert json.loads((run / LOCK_NAME).read_text())["pid"] == holder.pid
    with caplog.at_level(logging.WARNING, logger="lock"), RunLock(run):
        assert json.loads((run / LOCK_NAME).read_text())["pid"] == os.getpid()
    assert f"PID {holder.pid} is no longer running" in caplog.text
    assert not (run / LOCK_NAME).exists()  # released: removed


def test_second_lock_in_one_process_is_refused(tmp_path):
    with RunLock(tmp_path):
        with pytest.raises(RunDirBusy, match=rf"in use by PID {os.getpid()} on host"):
            RunLock(tmp_path).acquire()
    assert issubclass(RunDirBusy, StageError)  # one line and exit code 2 from stage_main
    RunLock(tmp_path).acquire().release()  # free again


def write_foreign(run, host: str, age_s: float) -> None:
    lock = run / LOCK_NAME
    run.mkdir(parents=True, exist_ok=True)
    lock.write_text(json.dumps({"pid": 4242, "host": host, "started": "then", "command": "python -m src.rl.train"}))
    os.utime(lock, (time.time() - age_s, time.time() - age_s))


def test_lock_from_another_host_with_a_heartbeat_is_refused(tmp_path):
    # the kernel lock is free (some network file systems keep flock per host): the heartbeat decides
    write_foreign(tmp_path, "other-host", age_s=10)
    with pytest.raises(RunDirBusy, match=r"PID 4242 on host other-host .*heartbeat 10 s ago"):
        RunLock(tmp_path).acquire()


def test_lock_from_another_host_without_a_heartbeat_is_taken_over(tmp_path, caplog):
    write_foreign(tmp_path, "other-host", age_s=STALE_S + 60)
    with caplog.at_level(logging.WARNING, logger="lock"), RunLock(tmp_path):
        pass
    assert "no heartbeat from host other-host" in caplog.text and str(tmp_path / LOCK_NAME) in caplog.text
