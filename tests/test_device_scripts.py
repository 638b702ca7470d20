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


FIT = TAGS.parent / "fit-carry.sh"


def fake_checkout(root: Path, part_kib: int, cache_kib: int) -> None:
    """A git checkout with the device script, staged wheel parts and a devcache, sizes in KiB."""
    (root / "scripts" / "device").mkdir(parents=True)
    (root / "scripts" / "device" / "fit-carry.sh").write_text(FIT.read_text())
    (root / ".gitignore").write_text(".devwhl/\noutputs/\n")
    for folder, name, kib in [("p1", "part.00", 100), ("p2", "part.01", part_kib)]:
        (root / ".devwhl" / folder).mkdir(parents=True)
        (root / ".devwhl" / folder / name).write_bytes(bytes(range(256)) * 4 * kib)
    (root / ".devwhl" / "p2" / "install.sh").write_text("echo install\n")
    (root / "outputs" / "devcache").mkdir(parents=True)
    (root / "outputs" / "devcache" / "a.npz").write_bytes(b"\0" * 1024 * cache_kib)
    (root / "outputs" / "devkernels.tar.gz").write_bytes(b"\0" * 1024 * 10)
    subprocess.run(["git", "init", "-q", str(root)], check=True)


def fit_carry(root: Path) -> subprocess.CompletedProcess:
    env = {"PATH": "/usr/bin:/bin", "CARRY_LIMIT_MIB": "1"}
    return subprocess.run(["bash", str(root / "scripts/device/fit-carry.sh")], capture_output=True, text=True, env=env)


def test_fit_carry_halves_the_last_part_when_the_last_call_would_not_fit(tmp_path):
    fake_checkout(tmp_path, part_kib=700, cache_kib=400)  # 700 + 410 KiB > 1 MiB; 350 + 410 fits
    whole = (tmp_path / ".devwhl/p2/part.01").read_bytes()
    r = fit_carry(tmp_path)
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in (tmp_path / ".devwhl/p2").iterdir()) == ["part.01a"]
    assert sorted(p.name for p in (tmp_path / ".devwhl/p3").iterdir()) == ["install.sh", "part.01b"]
    # the machine joins /tmp/stage/part.* in sorted order: the halves must give back the part
    assert (tmp_path / ".devwhl/p2/part.01a").read_bytes() + (tmp_path / ".devwhl/p3/part.01b").read_bytes() == whole
    calls = [line for line in r.stdout.splitlines() if "carry [" in line]
    assert len(calls) == 3 and '".devwhl/p3","outputs/devcache"' in calls[-1]
    again = fit_carry(tmp_path)  # fits now: nothing more is split
    assert again.returncode == 0 and "halved" not in again.stdout
    assert not (tmp_path / ".devwhl/p4").exists()


def test_fit_carry_leaves_a_fitting_part_alone_and_refuses_what_cannot_fit(tmp_path):
    fake_checkout(tmp_path / "fits", part_kib=300, cache_kib=100)
    r = fit_carry(tmp_path / "fits")
    assert r.returncode == 0 and "halved" not in r.stdout
    assert (tmp_path / "fits/.devwhl/p2/part.01").exists()
    fake_checkout(tmp_path / "full", part_kib=300, cache_kib=900)  # the devcache alone nearly fills it
    r = fit_carry(tmp_path / "full")
    assert r.returncode == 1 and "outputs/devcache" in r.stderr
