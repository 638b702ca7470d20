"""Sweeps through Hydra's parallel launchers: joblib (one job per device) and submitit's local executor.

On this CPU-only machine every job takes the CPU; on a host with several GPUs job n takes GPU n mod count
(src/rl/env.py resolve_device), so `hydra/launcher=joblib hydra.launcher.n_jobs=<gpus>` runs one job per GPU.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import run_module


@pytest.mark.slow
def test_joblib_runs_jobs_in_parallel_and_reports_failures(tmp_path):
    r = run_module(
        "src.rl.train",
        "-m",
        "hydra/launcher=joblib",
        "hydra.launcher.n_jobs=2",
        "rl=smoke",
        "method=kinematic",
        "clip=lidbox-0-100,nosuchobject-0-10",
        f"paths.outputs={tmp_path}",
        "eval.episodes=1",
    )
    assert r.returncode == 1, r.stderr[-2000:]
    assert "1 job(s) failed:" in r.stderr and "clip=nosuchobject-0-10" in r.stderr
    run = tmp_path / "runs/smoke/allegro/lidbox-0-100/kinematic/seed0"
    assert (run / "eval" / "kinematic-eval.npz").is_file()


@pytest.mark.slow
def test_submitit_local_launcher(tmp_path):
    r = run_module(
        "src.rl.train",
        "-m",
        "hydra/launcher=submitit_local",
        "hydra.launcher.timeout_min=10",
        "rl=smoke",
        "method=kinematic",
        "seed=0,1",
        f"paths.outputs={tmp_path}",
        "eval.episodes=1",
    )
    assert r.returncode == 0, r.stderr[-2000:]
    for seed in (0, 1):
        run = Path(tmp_path) / f"runs/smoke/allegro/lidbox-0-100/kinematic/seed{seed}"
        assert (run / "eval" / "kinematic-eval.npz").is_file()
