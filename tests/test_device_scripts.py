"""The device scripts' run naming (scripts/device/tags.sh), run through bash as train.sh sources it."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

TAGS = Path(__file__).resolve().parents[1] / "scripts" / "device" / "tags.sh"


def bash(call: str) -> str:
    r = subprocess.run(["bash", "-c", f'set -uo pipefail; source "{TAGS}"; {call}'], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout.strip()


@pytest.mark.parametrize(
    ("overrides", "run_tag"),
    [
        ("", ""),
        ("env.terminations.early_task=0.5", "-early_task_0.5"),
        ("env.terminations.early_task=0.5 rl.ppo.gamma=0.95", "-early_task_0.5_gamma_0.95"),
        ("seed=2", ""),  # a seed is no variant: its run directory is seed2 and the heatmap counts it as a seed
        ("seed=1 method.curriculum.hard_stop=0.5", "-hard_stop_0.5"),
    ],
)
def test_run_tag_names_variants_but_not_seeds(overrides, run_tag):
    assert bash(f'run_tag "{overrides}"') == run_tag


def test_log_tag_tells_seeds_and_variants_apart():
    assert bash('log_tag ours lidbox-0-100 allegro ""') == "ours-lidbox-0-100-allegro"
    assert bash('log_tag ours lidbox-0-100 allegro "seed=1"') == "ours-lidbox-0-100-allegro-seed1"
    tag = bash('log_tag ours lidbox-0-100 inspire "seed=2 method.curriculum.hard_stop=0.5"')
    assert tag == "ours-lidbox-0-100-inspire-seed2-hard_stop_0.5"
