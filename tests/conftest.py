"""Shared test helpers: run a stage entry as a subprocess or in this process, compose configs with Hydra's
compose API, one outputs folder for the session's stage artifacts."""

from __future__ import annotations

import contextlib
import io
import logging
import os
import runpy
import subprocess
import sys
import traceback
import warnings
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

if "OMP_NUM_THREADS" not in os.environ:
    # The tests' tensors are small: a second intra-op thread only waits, and on a busy 2-core machine it makes
    # them many times slower (tests/test_ppo.py: 50 s with 2 threads, 4 s with 1). Subprocesses are left as run.
    import torch

    torch.set_num_threads(1)


def run_module(module: str, *args: str, cwd: Path = ROOT, timeout: float = 600, env: dict | None = None):
    """Run `python -m module args...` and return the CompletedProcess (text mode)."""
    e = dict(os.environ)
    e.update(env or {})
    e.setdefault("PYTHONUNBUFFERED", "1")
    return subprocess.run(
        [sys.executable, "-m", module, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout, env=e
    )


def run_in_process(module: str, *args: str, cwd: Path = ROOT, timeout: float = 600, env: dict | None = None):
    """`python -m module args...` run in this process (no interpreter start, no imports: about 0.2 s instead of
    6 s), answered as `run_module` answers: a CompletedProcess with the exit code, stdout and stderr. `timeout`
    is not enforced here (kept for `run_module`'s signature)."""
    out, err = io.StringIO(), io.StringIO()
    root = logging.getLogger()
    handlers, level = list(root.handlers), root.level  # entries reconfigure logging (basicConfig(force=True))
    argv, before_env, before_cwd = list(sys.argv), dict(os.environ), os.getcwd()
    os.environ.setdefault("PYTHONUNBUFFERED", "1")
    os.environ.update(env or {})
    sys.argv = [module, *args]
    os.chdir(cwd)
    code = 0
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                with warnings.catch_warnings():  # runpy: "found in sys.modules ... prior to execution": so it is here
                    warnings.filterwarnings("ignore", "'.*' found in sys.modules", RuntimeWarning)
                    runpy.run_module(module, run_name="__main__", alter_sys=True)
            except SystemExit as e:
                if e.code is None or isinstance(e.code, int):
                    code = e.code or 0
                else:
                    print(e.code, file=sys.stderr)
                    code = 1
            except Exception:  # noqa: BLE001 - as the interpreter reports an uncaught exception
                traceback.print_exc()
                code = 1
    finally:
        sys.argv = argv
        os.chdir(before_cwd)
        os.environ.clear()
        os.environ.update(before_env)
        for h in list(root.handlers):
            root.removeHandler(h)
        for h in handlers:
            root.addHandler(h)
        root.setLevel(level)
    return subprocess.CompletedProcess([sys.executable, "-m", module, *args], code, out.getvalue(), err.getvalue())


@pytest.fixture(
    params=["in_process", pytest.param("subprocess", marks=pytest.mark.slow)],
)
def entry(request):
    """run(module, *args) -> CompletedProcess: a stage entry run in this process (the fast lane) and, marked
    slow, as its own `python -m` process, as users run it (CI runs both)."""
    return run_in_process if request.param == "in_process" else run_module


def last_line(text: str) -> str:
    lines = [ln for ln in text.strip().splitlines() if ln.strip()]
    return lines[-1] if lines else ""


@pytest.fixture(scope="session")
def stage_outputs(tmp_path_factory) -> Path:
    """One `paths.outputs` for the whole session: the stage artifacts (demo, retarget, contacts) of a hand and
    clip are built by the first test that needs them and reused (they are cached by provenance) by the rest."""
    return tmp_path_factory.mktemp("stage-outputs")


@pytest.fixture(scope="session")
def synthetic_cache(stage_outputs) -> Path:
    """`paths.cache` of `stage_outputs`: the synthetic clips' demos (and their object models) are prepared once
    for the session by whichever test asks first."""
    return stage_outputs / "cache"


@pytest.fixture
def compose():
    """compose(*overrides) -> DictConfig of conf/config.yaml, the run named as on the command line."""
    from src.entry import compose as entry_compose

    def _compose(*overrides: str):
        return entry_compose(list(overrides))

    return _compose
