"""python -m src.eval.touch: the static report of where the retargeted hands touch the pinned object."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from conftest import last_line

from src.app.env import scene_model
from src.app.store import Store
from src.artifacts import SIDES
from src.eval.touch import touch_figures
from src.sim.layout import initial_qpos, object_states


def test_the_report_reads_both_motions_and_its_bars(entry, stage_outputs):
    r = entry("src.eval.touch", f"paths.outputs={stage_outputs}", "sim=cpu", "device=cpu")
    assert r.returncode == 0, r.stderr[-3000:]
    figures = json.loads(Path(last_line(r.stdout)).read_text())
    lines = r.stdout.strip().splitlines()
    assert lines[0].startswith("kinematic solve: ") and lines[1].startswith("after the replay: ")
    for key in ("qpos_kin", "qpos"):
        f = figures[key]
        assert f["frames"] == 100 and f["slots_per_frame"] > 0  # the demonstration grasps the lidbox
        assert 0 <= f["touching_per_frame"] <= f["slots_per_frame"] and math.isfinite(f["median_gap_mm"])
        assert 0.0 <= f["within_-5_2_mm"] <= 1.0 and 0.0 <= f["beyond_10_mm"] <= 1.0
        assert f["penetration_p95_mm"] >= 0.0
    # the synthetic hands are made to touch: the kinematic solve is close where the demonstration touches
    assert abs(figures["qpos_kin"]["median_gap_mm"]) < 10.0


def test_hands_away_from_the_object_touch_nothing(compose, stage_outputs):
    store = Store(compose(f"paths.outputs={stage_outputs}", "sim=cpu", "device=cpu"))
    demo, retarget, contacts, hand = store.demo(), store.retarget(), store.contacts(), store.hand()
    model, layout = scene_model(store)
    q = np.stack([np.asarray(retarget[f"{s}/qpos"]) for s in SIDES], axis=1)  # (T, 2, J)
    for i, sm in enumerate(hand.sides):  # both wrists 1 m to the side
        q[:, i, sm.joints.index(sm.wrist_trans[0])] += 1.0 if i else -1.0
    valid = {s: np.asarray(contacts[f"{s}/valid"]) for s in SIDES}
    links = {sm.side: [f"{sm.side}/{b}" for b in sm.collision_bodies] for sm in hand.sides}
    f = touch_figures(model, initial_qpos(model, layout, q, object_states(demo)), valid, links)
    assert f["slots_per_frame"] > 0 and f["touching_per_frame"] == 0.0 and f["beyond_10_mm"] == 1.0
    assert f["penetration_p95_mm"] == 0.0 and f["median_gap_mm"] == 200.0  # every gap at the distance cap
