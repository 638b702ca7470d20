"""The device scripts (ops/device): run naming (tags.sh, run through bash as train.sh sources it), fitting
the carried parts (fit-carry.sh) and collecting a call's runs (collect.sh). Not in the default test run:
`python -m pytest ops/tests`."""

from __future__ import annotations

import gzip
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

TAGS = Path(__file__).resolve().parents[1] / "device" / "tags.sh"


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
        # a run's own minutes cap is a budget, no variant: a resumed run keeps its directory
        ("seed=2 rl.max_minutes=16", ""),
        ("rl.max_minutes=16 rl.ppo.gamma=0.95", "-gamma_0.95"),
        ("rl.max_minutes_x=1", "-max_minutes_x_1"),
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


def fake_checkout(root: Path, first_kib: int, last_kib: int, cache_kib: int) -> bytes:
    """A git checkout with the device script, two staged wheel parts and a devcache, sizes in KiB.

    Returns the wheels' bundle: the parts joined in the order the machine joins them."""
    (root / "ops" / "device").mkdir(parents=True)
    (root / "ops" / "device" / "fit-carry.sh").write_text(FIT.read_text())
    (root / ".gitignore").write_text(".devwhl/\noutputs/\n")
    bundle = b""
    for i, (folder, name, kib) in enumerate([("p1", "part.00", first_kib), ("p2", "part.01", last_kib)]):
        (root / ".devwhl" / folder).mkdir(parents=True)
        data = bytes((b + i) % 256 for b in range(256)) * 4 * kib  # distinct parts: order errors show
        (root / ".devwhl" / folder / name).write_bytes(data)
        bundle += data
    (root / ".devwhl" / "p2" / "install.sh").write_text("echo install\n")
    (root / "outputs" / "devcache").mkdir(parents=True)
    (root / "outputs" / "devcache" / "a.npz").write_bytes(b"\0" * 1024 * cache_kib)
    (root / "outputs" / "devkernels.tar.gz").write_bytes(b"\0" * 1024 * 10)
    subprocess.run(["git", "init", "-q", str(root)], check=True)
    return bundle


def fit_carry(root: Path, stdin: str = "", **extra: str) -> subprocess.CompletedProcess:
    env = {"PATH": "/usr/bin:/bin", "CARRY_LIMIT_MIB": "1", "CARRY_SLACK_KIB": "0", **extra}
    script = str(root / "ops/device/fit-carry.sh")
    return subprocess.run(["bash", script], input=stdin, capture_output=True, text=True, env=env)


def staged(root: Path) -> list[list[str]]:
    """The file names in .devwhl/p1, p2, ... in order."""
    folders = sorted((root / ".devwhl").glob("p*"), key=lambda p: int(p.name[1:]))
    return [sorted(f.name for f in folder.iterdir()) for folder in folders]


def joined(root: Path) -> bytes:
    """What install.sh's `cat /tmp/stage/part.*` gives once every call has copied its parts."""
    parts = sorted((root / ".devwhl").glob("p*/part.*"), key=lambda p: p.name)
    return b"".join(p.read_bytes() for p in parts)


def carried_kib(root: Path, folder: str, last: bool) -> float:
    """KiB one staging call carries: the checkout's tracked files, its folder, and for the last the artifacts."""
    files = [root / "ops/device/fit-carry.sh", root / ".gitignore", *(root / ".devwhl" / folder).iterdir()]
    if last:
        files += [root / "outputs/devcache/a.npz", root / "outputs/devkernels.tar.gz"]
    return sum(f.stat().st_size for f in files) / 1024


@pytest.mark.parametrize(
    ("first_kib", "last_kib", "cache_kib", "layout"),
    [
        # the last part (700) does not fit beside the artifacts (410): one copy call takes everything
        (100, 700, 400, [["part.000"], ["install.sh"]]),
        # the first part is larger than any call: cut at the copy room, the rest rides with install.sh
        (1100, 50, 100, [["part.000"], ["install.sh", "part.001"]]),
    ],
)
def test_fit_carry_cuts_the_parts_again_until_every_call_fits(tmp_path, first_kib, last_kib, cache_kib, layout):
    bundle = fake_checkout(tmp_path, first_kib, last_kib, cache_kib)
    r = fit_carry(tmp_path)
    assert r.returncode == 0, r.stderr
    assert staged(tmp_path) == layout
    assert joined(tmp_path) == bundle  # byte for byte, in the order the machine joins them
    folders = [f"p{i + 1}" for i in range(len(layout))]
    for i, folder in enumerate(folders):
        assert carried_kib(tmp_path, folder, last=i == len(folders) - 1) <= 1024
    calls = [line for line in r.stdout.splitlines() if "carry [" in line]
    assert len(calls) == len(layout) and f'".devwhl/{folders[-1]}","outputs/devcache"' in calls[-1]
    again = fit_carry(tmp_path)  # fits now: nothing is cut again
    assert again.returncode == 0 and "cut" not in again.stdout
    assert staged(tmp_path) == layout
    # more results make it cut again, from a layout it made itself (a last folder may hold no part)
    (tmp_path / "results.csv").write_bytes(b"r" * 400 * 1024)
    grown = fit_carry(tmp_path, stdin="not a part")
    assert grown.returncode == 0 and "cut" in grown.stdout, grown.stderr
    assert joined(tmp_path) == bundle  # nothing from stdin, nothing lost


def test_fit_carry_leaves_fitting_parts_alone_and_refuses_what_cannot_fit(tmp_path):
    fake_checkout(tmp_path / "fits", 100, 300, 100)
    r = fit_carry(tmp_path / "fits")
    assert r.returncode == 0 and "cut" not in r.stdout
    assert staged(tmp_path / "fits") == [["part.00"], ["install.sh", "part.01"]]
    bundle = joined(tmp_path / "fits")
    r = fit_carry(tmp_path / "fits", CARRY_RECUT="1")  # asked to: 400 KiB now ride in one call
    assert r.returncode == 0 and "cut" in r.stdout, r.stderr
    assert staged(tmp_path / "fits") == [["install.sh", "part.000"]]
    assert joined(tmp_path / "fits") == bundle
    assert "rm -rf /tmp/stage && mkdir -p /tmp/stage && bash .devwhl/p1/install.sh" in r.stdout
    fake_checkout(tmp_path / "full", 100, 300, 1100)  # the devcache alone is over the limit
    r = fit_carry(tmp_path / "full")
    assert r.returncode == 1 and "outputs/devcache" in r.stderr
    fake_checkout(tmp_path / "twice", 100, 300, 100)
    (tmp_path / "twice/.devwhl/p2/part.01").rename(tmp_path / "twice/.devwhl/p2/part.00")
    r = fit_carry(tmp_path / "twice")  # one name in two folders: one copy would overwrite the other
    assert r.returncode == 2 and "part.00" in r.stderr


COLLECT = TAGS.parent / "collect.sh"
ROOT = TAGS.parents[2]
LOG = "iteration,add_auc\n1,\n2,0.5\n"


def fake_run(run: Path, method: str, hand: str, clip: str, seed: int, tag: str = "") -> None:
    """A run directory as training leaves it: config, log, eval summaries and artifacts, checkpoints."""
    (run / "eval").mkdir(parents=True)
    config = {"method": {"name": method}, "hand": {"name": hand}, "clip": {"name": clip}, "seed": seed}
    (run / "config.yaml").write_text(json.dumps({**config, "run": {"tag": tag}}))  # JSON is YAML
    (run / "log.csv").write_text(LOG)
    auc = [0.5, 0.7]
    s = {"schema": "eval-summary/1", "method": method, "tag": tag, "hand": hand, "clip": clip, "seed": seed}
    s |= {"checkpoint": "best", "iteration": 2, "env_steps": 64, "train_wall_s": 1.0, "episodes": 2, "tau_max": 0.1}
    s |= {"add_auc": 0.6, "add_auc_std": 0.1, "floor": 0.4, "episode_add_auc": auc, "episode_frames_alive": [5, 5]}
    (run / "eval" / "best-eval.json").write_text(json.dumps(s))
    for name in ["best.pt", "eval/best-eval.npz", "eval/best-eval.csv"]:
        (run / name).write_text(name)


def collect(src: Path | str, dest: Path, cwd: Path | None = None) -> subprocess.CompletedProcess:
    # this Python first (it has the project's packages), and src.eval.collect wherever the call runs
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}:{os.environ['PATH']}", "PYTHONPATH": str(ROOT)}
    return subprocess.run(["bash", str(COLLECT), str(src), str(dest)], cwd=cwd, capture_output=True, text=True, env=env)


def collected(dest: Path) -> set[str]:
    return {str(p.relative_to(dest)) for p in dest.rglob("*") if p.is_file()}


def test_collect_takes_a_device_calls_archive_or_a_run_directory(tmp_path):
    call = tmp_path / "call"
    fake_run(call / "outputs/runs/default/allegro/lidbox-0-100/ours/seed1", "ours", "allegro", "lidbox-0-100", 1)
    subprocess.run(["tar", "czf", "runs.tar.gz", "outputs"], cwd=call, check=True)
    (call / "gpu.txt").write_text("NVIDIA H100\n")
    r = collect(call, tmp_path / "from-call")
    assert r.returncode == 0, r.stderr
    run = "ours-allegro-lidbox-0-100-seed1"
    kept = {f"{run}/config.yaml", f"{run}/log.csv.gz", f"{run}/eval/best-eval.json"}
    assert collected(tmp_path / "from-call") == kept | {"gpu.txt"}  # no checkpoint, no eval arrays
    assert gzip.decompress((tmp_path / "from-call" / run / "log.csv.gz").read_bytes()) == LOG.encode()
    local = tmp_path / "outputs/runs/default/inspire/lidbox-0-100/objdex/seed0-slow"
    fake_run(local, "objdex", "inspire", "lidbox-0-100", 0, tag="-slow")
    r = collect(f"{local}/", tmp_path / "from-run")
    assert r.returncode == 0, r.stderr
    run = "objdex-inspire-lidbox-0-100-seed0-slow"
    assert collected(tmp_path / "from-run") == {k.replace("ours-allegro-lidbox-0-100-seed1", run) for k in kept}
    r = collect(tmp_path / "nowhere", tmp_path / "none")
    assert r.returncode == 2 and "runs.tar.gz" in r.stderr and "config.yaml" in r.stderr


def test_collect_names_a_run_given_by_a_relative_path(tmp_path):
    method = tmp_path / "outputs/runs/default/schunk/lidbox-0-300/ours"
    fake_run(method / "seed1", "ours", "schunk", "lidbox-0-300", 1)
    r = collect("seed1//", tmp_path / "out", cwd=method)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "out/ours-schunk-lidbox-0-300-seed1/config.yaml").is_file()
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "elsewhere/config.yaml").write_text("x")  # a config, but not a run's
    r = collect(tmp_path / "elsewhere", tmp_path / "no")
    assert r.returncode != 0 and "not a run's config" in r.stderr
