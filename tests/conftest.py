"""Shared test helpers: run a stage entry as a subprocess, compose configs with Hydra's compose API."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def run_module(module: str, *args: str, cwd: Path = ROOT, timeout: float = 600, env: dict | None = None):
    """Run `python -m module args...` and return the CompletedProcess (text mode)."""
    e = dict(os.environ)
    e.update(env or {})
    e.setdefault("PYTHONUNBUFFERED", "1")
    return subprocess.run(
        [sys.executable, "-m", module, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout, env=e
    )


def last_line(text: str) -> str:
    lines = [ln for ln in text.strip().splitlines() if ln.strip()]
    return lines[-1] if lines else ""


@pytest.fixture
def compose():
    """compose(*overrides) -> DictConfig of conf/config.yaml, the run named as on the command line."""
    from src.entry import compose as entry_compose

    def _compose(*overrides: str):
        return entry_compose(list(overrides))

    return _compose
