"""The virtual-controller curriculum decays on progress, holds without it; the ManipTrans schedules."""

from __future__ import annotations

import pytest
import torch

from src.rl.curriculum import ManipTransSchedule, VirtualControllerCurriculum, exp_schedule


def make(**kw) -> VirtualControllerCurriculum:
    base = dict(
        kp_init=400.0,
        kv_init=40.0,
        decay_kp=0.5,
        decay_kv=0.8,
        window=4,
        wait=2,
        gap=3,
        thresholds={"task": 0.6, "contact": 0.1},
        hard_stop=1.0,
    )
    base.update(kw)
    return VirtualControllerCurriculum(**base)


def feed(c, task, contact=0.5, length=100, n=4, clip_len=100):
    c.record({"task": torch.full((n,), task), "contact": torch.full((n,), contact)}, torch.full((n,), length), clip_len)


def test_decays_when_thresholds_pass():
    c = make()
    changes, gains = [], []
    for it in range(20):
        feed(c, task=0.9)
        changes.append(c.update(it))
        gains.append((c.kp, c.kv))
    assert changes[:2] == [False, False]  # wait
    assert changes[2] is True and gains[2] == (200.0, 32.0)
    assert changes[3:5] == [False, False]  # gap and refilled window
    assert c.decays >= 4


def test_holds_when_a_threshold_fails():
    c = make()
    for it in range(30):
        feed(c, task=0.5)  # task below 0.6
        assert not c.update(it)
    c2 = make()
    for it in range(30):
        feed(c2, task=0.9, contact=0.05)  # contact below its threshold
        assert not c2.update(it)
    c3 = make()
    for it in range(30):
        feed(c3, task=0.9, length=50)  # episodes terminate half way
        assert not c3.update(it)
    assert c.kp == c2.kp == c3.kp == 400.0


def test_floor_and_hard_stop_zero_the_gains():
    c = make(floor=0.2)
    it = 0
    while c.active and it < 200:
        feed(c, task=0.9)
        c.update(it)
        it += 1
    assert c.kp == 0.0 and c.kv == 0.0 and c.decays == 3  # 400 -> 200 -> 100 -> 50 < 80
    h = make(hard_stop=0.5)
    for it in range(5):
        feed(h, task=0.1)
        h.update(it, progress=it / 10)
    assert h.kp == 400.0
    h.update(7, progress=0.5)
    assert h.kp == 0.0


def test_pace_keeps_decays_on_schedule_without_progress():
    # floor 0.12 with decay 0.5: 3.06 decays to the floor, one due every 0.327 of hard_stop
    c = make(floor=0.12, hard_stop=1.0, pace=True)
    kps = []
    for it in range(10):
        feed(c, task=0.1)  # never good enough for a gated decay
        c.update(it, progress=it / 10)
        kps.append(c.kp)
    assert kps[:4] == [400.0] * 4  # progress up to 0.3: on pace with no decay
    assert kps[4:7] == [200.0] * 3 and kps[7:] == [100.0] * 3
    assert c.decays == 2 and c.active
    c.update(10, progress=1.0)
    assert c.kp == 0.0
    slow = make(floor=0.12, hard_stop=1.0)  # without pace the same run holds, then drops at the hard stop
    for it in range(10):
        feed(slow, task=0.1)
        slow.update(it, progress=it / 10)
    assert slow.kp == 400.0


def test_sampled_gains_and_state_round_trip():
    c = make(lower_ratio=0.8)
    g = c.sample(1000, torch.device("cpu"), torch.Generator().manual_seed(0))
    assert g.kp.shape == (1000, 7) and g.kp.min() >= 320.0 and g.kp.max() <= 400.0
    assert torch.all(g.strength == 1.0)
    feed(c, task=0.9)
    d = make()
    d.load_state_dict(c.state_dict())
    assert d.state_dict() == c.state_dict()


def test_maniptrans_schedule():
    s = ManipTransSchedule(final=0.8, interval=0.2)
    v0, v_end = s.values(0.0), s.values(1.0)
    assert v0["gravity"] == pytest.approx(0.0) and v_end["gravity"] == pytest.approx(9.805)
    assert v0["friction"] == 4.0 and v_end["friction"] == pytest.approx(1.0)
    assert s.values(0.39)["friction"] == pytest.approx(4.0 * 0.25**0.25)
    assert s.update(0, 0.0) and not s.update(1, 0.1) and s.update(2, 0.2)
    assert exp_schedule(1.0, 0.01, 1.0, 0.1, 1.0) == pytest.approx(0.01)


def test_settled_only_on_the_final_task():
    # best checkpoints are tracked only then: episodes under ManipTrans's easier physics score higher
    # (a CPU run kept a best.pt from friction 1.8, which scored 0.40 ADD-AUC at friction 1, its last 0.8)
    s = ManipTransSchedule(final=0.7, interval=0.1)
    assert not s.settled(0.0) and not s.settled(0.69) and s.settled(0.7) and s.settled(1.0)
    c = make(hard_stop=0.5)
    assert not c.settled(0.0)
    c.update(0, 0.6)  # past the hard stop: gains zero
    assert not c.active and c.settled(0.6)
