"""Runs that cannot corrupt each other and failures that are never silent: two trainings of one run,
restarts without a checkpoint, stop signals, sweeps over any key, bad values and typos, caches that heal,
`--help`, progress lines."""

from __future__ import annotations

import csv
import logging
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
from conftest import ROOT, run_in_process, run_module

from src.rl import checkpoint as ckpt

SMOKE = ("rl=smoke", "method=ours", "eval.episodes=2")


@pytest.fixture(scope="module")
def outputs(tmp_path_factory) -> Path:
    """An outputs folder whose stage artifacts (demo, retarget, contacts) are built once for the module."""
    out = tmp_path_factory.mktemp("outputs")
    r = run_in_process("src.contact", f"paths.outputs={out}")  # the stage, not its command line, is needed
    assert r.returncode == 0, r.stderr[-3000:]
    return out


def iterations(run: Path) -> list[int]:
    with (run / "log.csv").open() as f:
        return [int(r["iteration"]) for r in csv.DictReader(f)]


def start(outputs: Path, *args: str) -> subprocess.Popen:
    cmd = [sys.executable, "-m", "src.rl.train", *SMOKE, f"paths.outputs={outputs}", *args]
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    return subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)


def wait_for_checkpoint(run: Path, iteration: int, proc: subprocess.Popen, timeout: float = 240) -> None:
    deadline = time.time() + timeout
    while time.time() < deadline and proc.poll() is None:
        try:
            if torch.load(run / "last.pt", weights_only=False)["iteration"] >= iteration:
                return
        except Exception:  # noqa: BLE001 - not there yet, or being replaced
            pass
        time.sleep(0.3)
    raise AssertionError(f"no last.pt at iteration {iteration} in {run}: {proc.poll()=}")


# ------------------------------------------------------------------------------------ one run, one process
@pytest.mark.slow
def test_two_trainings_of_one_run(outputs):
    first = start(outputs, "run.tag=-twice", "rl.max_epochs=100000", "rl.checkpoint_every=1")
    run = outputs / "runs/smoke/allegro/lidbox-0-100/ours/seed0-twice-rl.max_epochs_100000"
    try:
        wait_for_checkpoint(run, 1, first)
        r = run_module("src.rl.train", *SMOKE, f"paths.outputs={outputs}", "run.tag=-twice", "rl.max_epochs=100000")
    finally:
        first.send_signal(signal.SIGINT)
        _, err = first.communicate(timeout=120)
    assert r.returncode == 2 and "\n" not in r.stderr.strip(), r.stderr[-2000:]
    assert f"is in use by PID {first.pid} on host" in r.stderr
    assert first.returncode == 130, err[-2000:]
    its = iterations(run)
    assert its == list(range(1, len(its) + 1))


@pytest.mark.slow
def test_restart_without_checkpoint_starts_a_fresh_log(outputs):
    # what an attempt killed before its first checkpoint (or whose corrupt last.pt was removed) leaves
    run = outputs / "runs/smoke/allegro/lidbox-0-100/ours/seed0-fresh"
    (run / "eval").mkdir(parents=True)
    (run / "log.csv").write_text("iteration,env_steps\n1,32\n2,64\n")
    ckpt.save(run / "best.pt", {"iteration": 2, "stale": True})
    (run / "eval" / "best-eval.npz").write_bytes(b"stale")
    r = run_module("src.rl.train", *SMOKE, f"paths.outputs={outputs}", "run.tag=-fresh")
    assert r.returncode == 0, r.stderr[-3000:]
    assert f"{run}: no last.pt, starting over; removing log.csv, best.pt, eval" in r.stderr
    assert iterations(run) == [1, 2, 3]
    assert "stale" not in torch.load(run / "best.pt", weights_only=False)
    assert (run / "eval" / "best-eval.npz").read_bytes() != b"stale"


def test_resumed_run_keeps_the_log_up_to_its_checkpoint(tmp_path):
    from omegaconf import OmegaConf

    from src.rl.logger import Logger

    cfg = OmegaConf.create({"name": "csv", "print_every": 1})
    with (tmp_path / "log.csv").open("w") as f:
        f.write("iteration,env_steps\n1,4\n2,8\n3,12\n4,1")  # a torn last row: killed while writing
    Logger(tmp_path, cfg, resume_from=2).close()
    assert iterations(tmp_path) == [1, 2]
    Logger(tmp_path, cfg, resume_from=None).close()  # a fresh start
    assert iterations(tmp_path) == []


def test_resume_drops_a_best_checkpoint_saved_after_last(tmp_path, caplog):
    from src.app.training import _drop_later_best

    ckpt.save(tmp_path / "best.pt", {"iteration": 7})
    _drop_later_best(tmp_path, 7)
    assert (tmp_path / "best.pt").exists()
    with caplog.at_level(logging.WARNING, logger="train"):
        _drop_later_best(tmp_path, 5)
    assert not (tmp_path / "best.pt").exists() and "from iteration 7, after last.pt's 5" in caplog.text


@pytest.mark.slow
@pytest.mark.parametrize(("sig", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_stop_signal_saves_and_exits_with_one_line(outputs, sig, code):
    tag = f"-{sig.name.lower()}"
    proc = start(outputs, f"run.tag={tag}", "rl.max_epochs=100000", "rl.checkpoint_every=1000")
    run = outputs / f"runs/smoke/allegro/lidbox-0-100/ours/seed0{tag}-rl.max_epochs_100000"  # no checkpoint
    deadline = time.time() + 240
    while time.time() < deadline and not ((run / "log.csv").exists() and len(iterations(run)) >= 2):
        time.sleep(0.3)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == code, err[-3000:]
    assert "Traceback" not in err
    last = err.strip().splitlines()[-1]
    state = torch.load(run / "last.pt", weights_only=False)
    n = state["iteration"]
    assert last == (
        f"train: interrupted ({sig.name}) at iteration {n}: saved {run}/last.pt; re-run the same command to continue"
    )
    assert not state["finished"] and iterations(run) == list(range(1, n + 1))
    assert not (run / "eval").exists()  # stopped: not evaluated
    assert "stopped by rl.max_minutes" not in err  # a signal stopped it, not the wall-clock cap
    assert not (run / ".lock").exists()


@pytest.mark.slow
def test_sweep_over_a_hyperparameter_runs_and_resumes_every_job(outputs):
    args = ("-m", *SMOKE, f"paths.outputs={outputs}", "rl.ppo.lr=1e-4,3e-4,1e-3")  # three jobs, no run.tag
    r = run_module("src.rl.train", *args)
    assert r.returncode == 0, r.stderr[-3000:]
    base = outputs / "runs/smoke/allegro/lidbox-0-100/ours"
    for lr in ("0.0001", "0.0003", "0.001"):
        run = base / f"seed0-rl.ppo.lr_{lr}"
        assert iterations(run) == [1, 2, 3] and (run / "eval" / "best-eval.npz").is_file()
        assert (run / "overrides.yaml").read_text().strip() == f"- rl.ppo.lr={lr}"
        assert torch.load(run / "last.pt", weights_only=False)["config"]["rl"]["ppo"]["lr"] == float(lr)
    again = run_module("src.rl.train", *args)
    assert again.returncode == 0, again.stderr[-3000:]
    assert again.stderr.count("resuming ") == 3


# ------------------------------------------------------------------------------- bad values, typos, help
@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("rl.num_envs=0", "rl.num_envs: expected a positive integer, got 0"),
        ("rl.num_envs=abc", "rl.num_envs: expected a positive integer, got 'abc'"),
        ("rl.horizon=2.5", "rl.horizon: expected a positive integer, got 2.5"),
        ("sim.timestep=-0.01", "sim.timestep: expected a number in (0, 0.05] seconds, got -0.01"),
        ("sim.timestep=10", "sim.timestep: expected a number in (0, 0.05] seconds, got 10"),
        ("env.rewards.weights.task=nan", "env.rewards.weights.task: expected a finite number, got nan"),
        ("env.rewards.weights.contact=nan", "env.rewards.weights.contact: expected a finite number, got nan"),
        ("env.rewards.task_betas=[1,inf,5]", "env.rewards.task_betas.1: expected a finite number, got inf"),
        (
            "method.curriculum.kp_init=0",
            "method.curriculum.kp_init: expected a positive finite number up to 1e6, got 0",
        ),
        ("method.curriculum.kp_init=1e15", "method.curriculum.kp_init: expected a positive finite number up to 1e6"),
        ("method.curriculum.decay=[0.9,1.5,1]", "method.curriculum.decay.1: expected a number in [0, 1], got 1.5"),
        ("rl.num_envz=4", "rl.num_envz: no such setting"),
        ("+rl.num_envz=4", "rl.num_envz is not a setting (expected one of best_by, "),
        ("+env.rewards.beta=3", "env.rewards.beta is not a setting"),
        (
            "+bench.foo=1",
            "bench.foo is not a setting (expected one of epochs, num_envs, profile, steps, warmup, warmup_epochs)",
        ),
        ("+foo=1", "foo is not a setting (expected one of bench, clip, contact, data,"),
        (
            "method.rewards.task_betas=[1,2,3]",
            "method.rewards: no such setting; a method's own rewards are env.rewards",
        ),
        ("sim.warp=null", "sim.warp must be a mapping of settings, got null"),
        ("env.actions.mode=absolut", "env.actions.mode: expected one of hybrid, absolute, residual, kinematic, got"),
        ("env.virtual_controller.kind=spring", "env.virtual_controller.kind: expected one of pd, weld, got 'spring'"),
        ("sim.backend=gpu", "sim.backend: expected one of auto, warp, cpu, got 'gpu'"),
        ("rl.best_by=add_auc", "rl.best_by: expected one of task, eval, got 'add_auc'"),
        ("rl.ppo.lr=[1", "no viable alternative at input '[1'"),
        # a value of the wrong kind is refused, not read as something else (any string used to count as true)
        ("sim.collision.hand_self=no", "sim.collision.hand_self: expected true or false, got 'no'"),
        ("rl.ppo.shared=off", "rl.ppo.shared: expected true or false, got 'off'"),
        ("rl.profile=maybe", "rl.profile: expected true or false, got 'maybe'"),
        ("rl.ppo.hidden=64", "rl.ppo.hidden: expected a list of integers, got 64"),
        ("sim.scene.support.size=[0.2,0.2]", "sim.scene.support.size: expected a list of 3 numbers, got [0.2, 0.2]"),
        ("sim.scene.hand_damping=stiff", "sim.scene.hand_damping: expected a number or null, got 'stiff'"),
        ("env.terminations.early_interval=5.5", "env.terminations.early_interval: expected an integer, got 5.5"),
        ("+method.curriculum.kp_inti=3", "method.curriculum.kp_inti is not a setting"),
        ("+env.rewards.weights.foo=1", "env.rewards.weights.foo is not a setting"),
        ("+logger.print_evry=2", "logger.print_evry is not a setting (expected one of name, print_every)"),
        ("logger.print_every=0", "logger.print_every: expected a positive integer, got 0"),
    ],
)
def test_bad_value_or_unknown_key_is_one_line_and_exit_2(override, message, entry):
    r = entry("src.rl.train", override, "dry_run=true")
    assert r.returncode == 2, r.stderr
    assert r.stderr.strip().count("\n") == 0 and message in r.stderr and r.stderr.startswith("train: ")


def test_checks_cover_method_settings_only_where_present(compose):
    from src.config_checks import ConfigValueError, check

    check(compose("method=objdex"))  # no curriculum gains: nothing to check there
    with pytest.raises(ConfigValueError, match=r"env.rewards.task_betas.0: expected a finite number"):
        check(compose("method=objdex", "env.rewards.task_betas=[.inf,20.0,5.0]"))


HELP = ["src.rl.train", "src.eval.evaluate", "src.retarget.show", "src.retarget.bench", "src.sim.hands"]


@pytest.mark.parametrize("module", HELP)
def test_help_shows_usage_settings_example(module, entry):
    r = entry(module, "--help")
    assert r.returncode == 0, r.stderr
    out = r.stdout
    assert out.startswith(f"usage: python -m {module} ")
    for part in ("positional arguments:", "main settings (current value):", "example:", "--cfg job"):
        assert part in out
    assert len(out.splitlines()) < 60 and "<unset>" not in out


def test_help_shows_the_values_of_this_command(entry):
    r = entry("src.rl.train", "rl=smoke", "--help")
    assert "rl.num_envs=4 " in r.stdout and "method=ours " in r.stdout
    assert "<run dir or checkpoint>" in entry("src.eval.evaluate", "--help").stdout


def test_every_stage_help_names_settings_that_exist(compose):
    from omegaconf import OmegaConf

    from src.entry import STAGES

    cfg = compose()
    for name, h in STAGES.items():
        assert 1 <= len(h.settings) <= 5, name
        for key, _ in h.settings:
            assert OmegaConf.select(cfg, key, default="<unset>") != "<unset>", f"{name}: {key}"


def test_whole_config_flag_is_not_taken_for_a_positional_argument(entry):
    r = entry("src.eval.evaluate", "--cfg", "job", "eval.episodes=3")
    assert r.returncode == 0, r.stderr
    assert "episodes: 3" in r.stdout and "target: null" in r.stdout


# ------------------------------------------------------------------------------------------ caches heal
def test_emptied_object_hull_is_reported_and_rebuilt(compose, outputs, tmp_path, caplog):
    import shutil

    from src.app.store import Store

    cache = tmp_path / "cache"
    shutil.copytree(outputs / "cache", cache)
    cfg = compose(f"paths.cache={cache}")
    (hull,) = cache.glob("objects/lidbox-*/top_hull0.obj")
    hull.write_text("")
    with caplog.at_level(logging.WARNING):
        Store(cfg).demo()
    assert f"{hull.parent} is unusable (top_hull0.obj is missing or empty)" in caplog.text
    assert hull.stat().st_size > 0


def test_corrupt_cached_artifact_is_reported(tmp_path, caplog):
    from src import artifacts

    path = tmp_path / "demo.npz"
    path.write_bytes(b"not an npz")
    with caplog.at_level(logging.WARNING, logger="artifacts"):
        assert artifacts.load_if_current(path, "demo", "abc") is None
    assert f"cached demo is unusable, rebuilding it: {path}: not a readable .npz" in caplog.text


def test_corrupt_coacd_cache_entry_is_reported_and_recomputed(tmp_path, caplog):
    import trimesh

    from src.app.config import section
    from src.data.meshes import Mesh
    from src.data.objects import convex_decomposition
    from src.entry import compose

    t = trimesh.creation.box(extents=(0.1, 0.05, 0.02))
    mesh = Mesh(t.vertices, t.faces)
    params = section(compose([]), "data").coacd
    first = convex_decomposition(mesh, params, tmp_path)
    (entry,) = (tmp_path / "coacd").glob("*.npz")
    entry.write_bytes(b"\0" * 10)
    with caplog.at_level(logging.WARNING, logger="data.objects"):
        again = convex_decomposition(mesh, params, tmp_path)
    assert f"cached CoACD hulls {entry} are unusable" in caplog.text and len(again) == len(first)
    assert entry.stat().st_size > 10


def test_data_root_is_said_to_be_ignored_for_synthetic_clips(compose, caplog, tmp_path):
    from src.app.config import section
    from src.data.pipeline import clip_of, resolve_format

    cfg = compose("clip=lidbox-0-100", f"data.root={tmp_path}")
    with caplog.at_level(logging.WARNING, logger="data.prepare"):
        assert resolve_format(section(cfg, "data"), clip_of(cfg.clip)) == "synthetic"
    assert f"data.root={tmp_path} is ignored" in caplog.text


def test_retarget_bench_reads_the_hands_source_variable(compose, tmp_path, monkeypatch):
    from src.app.config import plain as _plain
    from src.retarget.bench import _dex_config
    from src.sim.handmodel import load_hand

    cfg = compose("hand=inspire")
    hand, hand_cfg = load_hand(cfg.hand), _plain(cfg.hand)
    urdf = tmp_path / hand_cfg["source"]["dir"] / hand_cfg["left"]["urdf"]
    urdf.parent.mkdir(parents=True)
    urdf.write_text("<robot/>")
    monkeypatch.setenv("DEXMACHINA_HANDS_SRC", str(tmp_path))
    assert _dex_config(hand_cfg, hand.sides[0])["urdf_path"] == str(urdf.resolve())


# ----------------------------------------------------------------------------------------------- progress
def test_progress_lines_say_how_far_and_how_long(capsys):
    from src.progress import Progress, clock, eta

    assert (clock(7), clock(760), clock(3723)) == ("0:07", "12:40", "1:02:03")
    assert eta(10, 100, 20.0, 2.0) == 180.0 and eta(10, 100, 20.0, 2.0, budget_s=60.0) == 40.0
    p = Progress("evaluate", 4, unit="frame", every_s=3600)
    for i in range(5):
        p.update(i)
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 2  # the start and the end; between them at most one line per every_s
    assert lines[0].startswith("evaluate: frame 0/4 (0%)") and lines[-1].startswith("evaluate: frame 4/4 (100%)")


@pytest.mark.slow
def test_training_and_evaluation_show_progress(outputs):
    r = run_module("src.rl.train", *SMOKE, f"paths.outputs={outputs}", "run.tag=-progress")
    assert r.returncode == 0, r.stderr[-3000:]
    its = [ln for ln in r.stderr.splitlines() if ln.startswith("it ")]
    assert [ln.split(" | ")[0] for ln in its] == ["it 1/3", "it 2/3", "it 3/3"]
    assert all(" elapsed | ETA " in ln for ln in its)
    assert "evaluate best.pt (2 episodes): frame 99/99 (100%)" in r.stderr


def test_a_run_checkpointed_before_the_env_group_still_resumes(outputs):
    """A last.pt whose saved config has the layout from before method presets wrote env.* (no env.name; a
    method's own settings under method) is the same run: the command goes on instead of refusing it."""
    r = run_in_process("src.rl.train", *SMOKE, "method=objdex", f"paths.outputs={outputs}", "run.tag=-legacy")
    assert r.returncode == 0, r.stderr[-2000:]
    run = Path(r.stdout.strip().splitlines()[-1])
    state = ckpt.load(run / "last.pt")
    c = state["config"]
    del c["env"]["name"]
    c["method"]["rewards"] = {"weights": dict(c["env"]["rewards"]["weights"]), "task_betas": [1.0, 20.0, 5.0]}
    c["env"]["rewards"]["task_betas"] = [10.0, 1.0, 5.0]
    ckpt.save(run / "last.pt", state)
    again = run_in_process("src.rl.train", *SMOKE, "method=objdex", f"paths.outputs={outputs}", "run.tag=-legacy")
    assert again.returncode == 0, again.stderr[-2000:]
    assert "another config" not in again.stderr


# ------------------------------------------------------------------------ signals, disks and pipes: one line
@pytest.mark.slow
def test_sigterm_during_an_artifact_build_is_one_line_and_leaves_no_temporary_files(tmp_path):
    out = tmp_path / "outputs"
    cmd = [sys.executable, "-m", "src.contact", f"paths.outputs={out}", "clip=lidbox-0-300"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and not (out / "cache").exists():  # building has begun
        time.sleep(0.2)
    time.sleep(1.0)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143, err[-3000:]
    assert err.strip().splitlines()[-1] == "contact: terminated (SIGTERM); nothing half-written was kept"
    assert "Traceback" not in err
    leftovers = [p for p in out.rglob("*") if p.name.startswith(".") or p.suffix == ".tmp"]
    assert not leftovers, leftovers


def test_a_disk_that_refuses_writes_is_one_line_and_exit_2(tmp_path, monkeypatch):
    import errno

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device", str(args[-1]))

    monkeypatch.setattr(os, "replace", full)  # every atomic write ends in a rename
    r = run_in_process("src.data.prepare", f"paths.outputs={tmp_path}")
    assert r.returncode == 2, r.stderr[-3000:]
    last = r.stderr.strip().splitlines()[-1]
    assert last.startswith("prepare: cannot write ") and last.endswith(": No space left on device")
    assert "Traceback" not in r.stderr


def test_help_into_a_closed_pipe_is_quiet():
    r = subprocess.run(
        f"{sys.executable} -m src.rl.train --help | head -n 1", shell=True, cwd=ROOT, capture_output=True, text=True
    )
    assert r.returncode == 0 and r.stdout.strip() and "Traceback" not in r.stderr and "BrokenPipe" not in r.stderr


def test_a_rejected_clip_leaves_no_run_directory(tmp_path, entry):
    r = entry("src.rl.train", "rl=smoke", "clip=lidbox-0-5000", f"paths.outputs={tmp_path}")
    assert r.returncode == 2, r.stderr[-2000:]
    assert not (tmp_path / "runs").exists() or not any(p.is_file() for p in (tmp_path / "runs").rglob("*"))


def test_the_eta_says_when_rl_max_minutes_ends_the_run_first(tmp_path):
    from src.rl.logger import Logger
    from src.rl.settings import CsvLoggerSettings

    logger = Logger(tmp_path, CsvLoggerSettings("csv", 1))
    logger._times = [2.0]
    logger.budget(100, 60.0)  # 98 epochs left at 2 s need 196 s; the cap leaves 40
    assert logger._budget_part({"iteration": 2, "wall_s": 20.0}).endswith("ETA 0:40 (rl.max_minutes)")
    logger.budget(100, 10_000.0)
    assert logger._budget_part({"iteration": 2, "wall_s": 20.0}).endswith("ETA 3:16")
    logger.close()


def test_a_stop_for_non_finite_rewards_blames_the_rewards_not_the_physics(tmp_path):
    from types import SimpleNamespace

    from src.app.training import Trainer
    from src.errors import StageError

    def stops(unstable: int, nonfinite: int) -> str:
        t = SimpleNamespace(rl=SimpleNamespace(unstable_fraction=0.5, unstable_epochs=1), unstable_run=0, iteration=3)
        t.run_dir = tmp_path
        with pytest.raises(StageError) as e:
            Trainer._check_stability(t, unstable, nonfinite, 100)
        return str(e.value)

    rewards = stops(0, 80)
    assert "80 with non-finite rewards (check env.rewards" in rewards and "physics" not in rewards
    physics = stops(80, 0)
    assert "80 unstable (the physics diverges" in physics and "rewards" not in physics
    assert "40 unstable" in stops(40, 40) and "40 with non-finite rewards" in stops(40, 40)


def test_a_squeeze_of_the_wrong_kind_is_one_line(entry, tmp_path):
    r = entry("src.eval.squeeze", "eval.squeeze=abc", f"paths.outputs={tmp_path}")
    assert r.returncode == 2 and r.stderr.strip() == "squeeze: eval.squeeze: expected a list of numbers, got 'abc'"
