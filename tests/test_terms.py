"""`python -m src.eval.terms`: the kinematic replay's reward terms under a method's training conditions."""

from __future__ import annotations

import csv

from src.eval.terms import COLUMNS


def test_replay_terms_count_slots_and_compare_with_the_gates(entry, stage_outputs):
    r = entry("src.eval.terms", "method=ours", f"paths.outputs={stage_outputs}", "sim=cpu", "device=cpu")
    assert r.returncode == 0, r.stderr
    out = r.stdout.strip().splitlines()[-1]
    assert out.endswith("terms/allegro-lidbox-0-100-ours.csv")
    with open(out) as f:
        rows = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    assert list(rows[0]) == list(COLUMNS)
    assert [r["step"] for r in rows] == list(range(1, 100))  # the whole short clip: no early reset
    assert rows[0]["task"] > 0.95 and rows[0]["err_pos"] < 0.005  # the box starts at its demonstrated pose
    for row in rows:
        assert 0.0 <= row["contact"] <= 1.0 and 0.0 <= row["task"] <= 1.0
        assert row["slots_both"] <= min(row["slots_demo"], row["slots_replay"]) + 1e-6
        assert (row["gap_mm"] != row["gap_mm"]) == (row["slots_demo"] == 0)  # NaN exactly without demo contact
        assert row["bc"] > 0.999  # the replay's PD targets are the retargeted joints
    assert max(r["slots_demo"] for r in rows) > 0  # the demonstration touches the box
    gates = [ln for ln in r.stdout.splitlines() if ln.startswith("gate ")]
    assert [g.split(":")[0] for g in gates] == ["gate task", "gate imitation", "gate bc", "gate contact"]
