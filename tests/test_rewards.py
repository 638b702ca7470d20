"""Each reward term on hand-made states with known values."""

from __future__ import annotations

import math

import pytest
import torch

from src import quat
from src.rl import rewards

BETAS = (10.0, 1.0, 5.0)


def test_task_reward_known_values():
    pos_t, q_t, h_t = torch.zeros(3, 3), torch.tensor([[1.0, 0, 0, 0]] * 3), torch.zeros(3)
    pos = torch.tensor([[0.0, 0, 0], [0.05, 0, 0], [0.0, 0, 0]])
    q = torch.stack([q_t[0], q_t[0], quat.about_axis(torch.tensor([0.0, 0, 1]), torch.tensor(0.5))])
    hinge = torch.tensor([0.0, 0.0, 0.2])
    terms = rewards.task_terms(pos, q, hinge, pos_t, q_t, h_t, BETAS)
    assert terms["task"][0].item() == pytest.approx(1.0)
    assert terms["task"][1].item() == pytest.approx(math.exp(-0.5), rel=1e-5)
    assert terms["err_rot"][2].item() == pytest.approx(0.5, abs=1e-4)
    assert terms["task"][2].item() == pytest.approx(math.exp(-0.5) * math.exp(-1.0), rel=1e-4)


def test_rotation_distance_ignores_quaternion_sign():
    q = quat.about_axis(torch.tensor([1.0, 0, 0]), torch.tensor([0.3]))
    assert quat.angle_between(q, -q).item() == pytest.approx(0.0, abs=1e-3)


def test_imitation_and_bc():
    ref = torch.zeros(1, 4, 3)
    kp = ref.clone()
    kp[0, 0, 0] = 0.1  # one of four keypoints 10 cm off
    assert rewards.imitation(kp, ref, 20.0).item() == pytest.approx((3 + math.exp(-2.0)) / 4, rel=1e-6)
    q, qr = torch.tensor([[0.0, 0.1]]), torch.zeros(1, 2)
    assert rewards.behaviour_cloning(q, qr, 10.0).item() == pytest.approx((1 + math.exp(-1.0)) / 2, rel=1e-6)


def test_contact_reward_cases():
    # one hand, one part, four links: both valid 1 cm apart / policy only / demo only / neither
    pos = torch.zeros(1, 1, 1, 4, 3)
    demo = torch.zeros(1, 1, 1, 4, 3)
    demo[..., 0, 0] = 0.01
    valid = torch.tensor([True, True, False, False]).view(1, 1, 1, 4)
    demo_valid = torch.tensor([True, False, True, False]).view(1, 1, 1, 4)
    r = rewards.contact(pos, valid, demo, demo_valid, beta=10.0, d_max=1.0)
    assert r.item() == pytest.approx((math.exp(-0.1) + 2 * math.exp(-10.0) + 1.0) / 4, rel=1e-6)


def test_penalties():
    assert rewards.action_penalty(torch.tensor([[1.0, -1.0, 0.0, 0.0]])).item() == pytest.approx(0.5)
    f = torch.tensor([[100.0, 600.0, 900.0, 0.0]])
    assert rewards.force_penalty(f, 500.0).item() == pytest.approx(125.0)
