"""A video of the kinematic baseline renders on the CPU machine (offscreen EGL or OSMesa)."""

from __future__ import annotations

from pathlib import Path

import imageio.v2 as imageio
import numpy as np
import pytest
from conftest import last_line, run_module


@pytest.mark.slow
def test_kinematic_rollout_video(tmp_path):
    r = run_module(
        "src.rl.train",
        "rl=smoke",
        "method=kinematic",
        "clip=lidbox-0-100",
        f"paths.outputs={tmp_path}",
        "eval.episodes=1",
    )
    assert r.returncode == 0, r.stderr[-2000:]
    run = Path(last_line(r.stdout))
    r = run_module("src.eval.render", str(run), f"paths.outputs={tmp_path}")
    assert r.returncode == 0, r.stderr[-2000:]
    mp4 = Path(last_line(r.stdout))
    strip = Path(r.stdout.strip().splitlines()[-2])
    assert mp4.suffix == ".mp4" and mp4.stat().st_size > 10_000
    frames = imageio.mimread(mp4, memtest=False)
    assert len(frames) == 100  # one frame per demo frame of lidbox-0-100
    image = imageio.imread(strip)
    assert image.shape[1] == 5 * frames[0].shape[1]
    assert np.std(image.astype(float)) > 10  # a scene, not a blank image
