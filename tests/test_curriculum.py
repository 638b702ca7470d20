"""The reference's curriculum: epoch-gated decays on reward deques and episode lengths, per-world sampling,
the dial-back and the hard stop; epoch counts scaling with the budget; the ManipTrans schedules."""

from __future__ import annotations

import dataclasses

import pytest
import torch

from src.app.config import section
from src.entry import compose
from src.rl.curriculum import VirtualControllerCurriculum, exp_schedule, make_curriculum, scaled


def configured(method: str, max_epochs: int = 5000):
    """The method's curriculum as training builds it from the composed config (conf/method/<method>.yaml), for
    the reference's 5000 epochs of the short clip (99 steps)."""
    return make_curriculum(section(compose([f"method={method}"]), "method").curriculum, max_epochs, 99)


REFERENCE = configured("ours")


def make(**kw) -> VirtualControllerCurriculum:
    return dataclasses.replace(REFERENCE, **kw)


def feed(c, task=0.9, aux=0.5, length=99, events=30):
    """`events` reset events whose episodes had these per-step rewards and lengths."""
    full = lambda v: torch.full((events,), float(v))  # noqa: E731
    c.record({"task": full(task), "imitation": full(aux), "bc": full(aux), "contact": full(aux)}, full(length))


def run(c, epochs, start=0, **episodes):
    changes = []
    for e in range(start, start + epochs):
        feed(c, **episodes)
        if c.update(e):
            changes.append(e)
    return changes


def test_decays_wait_100_epochs_then_come_every_40_when_every_gate_passes():
    c = make()
    changes = run(c, 300)
    assert changes == [100, 140, 180, 220, 260]
    assert c.upper == pytest.approx([80 * 0.9**5, 5 * 0.9**5, 50.0])  # the force limit does not fall
    assert c.lower_gains == pytest.approx([0.8 * 80 * 0.9**5, 0.8 * 5 * 0.9**5, 50.0])


@pytest.mark.parametrize(
    "episodes",
    [
        {"task": 0.59},  # task deque under 0.6
        {"aux": 0.009},  # imitation, BC and contact under 0.01
        {"length": 96},  # episodes end 3 steps early: under T - 2
    ],
)
def test_no_decay_when_a_gate_fails(episodes):
    c = make()
    assert run(c, 400, **episodes) == []
    assert c.upper == [80.0, 5.0, 50.0]


def test_deques_must_be_full_again_after_a_change():
    c = make(gap=1, wait=0)
    feed(c)
    assert c.update(1)  # a decay clears the deques
    feed(c, events=29)
    assert not c.update(2)  # 29 of 30 entries
    feed(c, events=1)
    assert c.update(3)


def test_zero_below_the_floor_and_zero_lower_bounds():
    c = make(kp_init=0.055, wait=0, gap=1)
    run(c, 2)
    assert c.decays == 1 and c.upper == [0.0, 0.0, 0.0] and not c.active  # 0.0495 < 0.05
    d = make(kp_init=0.12, wait=0, gap=1)
    run(d, 2)
    assert d.upper[0] == pytest.approx(0.108) and d.lower_gains == [0.0, 0.0, 0.0]  # lower 0.0864 < 0.1


def test_hard_stop_at_max_epochs_minus_zero_epochs():
    c = make()
    assert run(c, 11, start=3990, task=0.1) == [4000]
    assert not c.active and c.settled(4000)
    g = c.sample(4, torch.device("cpu"))
    assert (g.kp == 0).all() and (g.kv == 0).all() and (g.force == 0).all()


def test_dial_back_after_500_epochs_of_short_episodes():
    c = make()
    run(c, 101)  # the first decay at epoch 100
    assert c.decays == 1
    assert run(c, 499, start=101, length=50) == []  # 499 epochs since the change
    assert run(c, 2, start=600, length=50) == [601]  # more than 500
    assert c.dialbacks == 1 and c.upper == pytest.approx([80 * 0.98, 5.0, 50.0])
    long = make()
    run(long, 101)
    assert run(long, 600, start=101, length=85, task=0.1) == []  # long enough episodes: no dial-back


def test_epoch_counts_scale_with_the_budget():
    c = make(max_epochs=1000)
    assert (c.wait_epochs, c.gap_epochs, c.dialback_epochs, c.zero_epoch) == (20, 8, 100, 800)
    assert run(c, 40) == [20, 28, 36]
    assert scaled(1000, 5000, 0) == 1000


def test_sampled_gains_per_world_and_dof():
    c = make()
    g = c.sample(1000, torch.device("cpu"), torch.Generator().manual_seed(0))
    assert g.kp.shape == (1000, 7) and 64.0 <= g.kp.min() and g.kp.max() <= 80.0
    assert 4.0 <= g.kv.min() and g.kv.max() <= 5.0 and (g.force == 50.0).all()
    assert g.kp.std(0).min() > 3.0  # each DoF of each world draws its own
    assert torch.all(g.strength == 1.0)


def test_pace_decays_on_an_even_schedule_without_progress():
    # kp 80 -> 0.05 at 0.9 per decay needs 70 decays by the hard stop at epoch 4000: one per 57 epochs
    c = make(pace=True)
    run(c, 4000, task=0.1)
    assert 69 <= c.decays <= 70


def test_state_round_trip():
    c = make()
    run(c, 150)
    d = make()
    d.load_state_dict(c.state_dict())
    assert d.state_dict() == c.state_dict() and d.log() == c.log()


def test_log_reports_gains_and_gates():
    c = make()
    feed(c, task=0.7, aux=0.02, length=98)
    row = c.log()
    assert (row["kp"], row["kv"], row["force"], row["decays"]) == (80.0, 5.0, 50.0, 0.0)
    assert row["gate_task"] == pytest.approx(0.7) and row["gate_length"] == pytest.approx(98)


def test_maniptrans_schedule_in_epochs():
    s = configured("maniptrans")
    v0, v_end = s.values(0), s.values(5000)
    assert v0["gravity"] == pytest.approx(0.0) and v_end["gravity"] == pytest.approx(9.805)
    assert v0["friction"] == 4.0 and v_end["friction"] == pytest.approx(1.0)
    assert s.values(1999)["friction"] == pytest.approx(4.0 * 0.25 ** (3 / 8))  # step 3 of 8
    assert s.update(0) and not s.update(499) and s.update(500)
    assert not s.settled(3999) and s.settled(4000)
    short = configured("maniptrans", max_epochs=1000)
    assert (short.interval, short.final) == (100, 800)
    assert exp_schedule(1.0, 0.01, 1000, 100, 1000) == pytest.approx(0.01)
