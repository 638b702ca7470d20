"""Each reward term on hand-made states, against values computed by hand from the reference's formulas."""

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
    hinge = torch.tensor([0.0, 0.0, 0.3])
    terms = rewards.task_terms(pos, q, hinge, pos_t, q_t, h_t, BETAS)
    assert terms["task"][0].item() == pytest.approx(1.0)
    assert terms["task"][1].item() == pytest.approx(math.exp(-0.5), rel=1e-5)  # exp(-10 * 0.05)
    assert terms["err_rot"][2].item() == pytest.approx(0.5, abs=1e-4)
    # the hinge term is squared and halved: exp(-5 * 0.3^2 / 2) = 0.7985, not exp(-5 * 0.3) = 0.22
    assert terms["task_hinge"][2].item() == pytest.approx(0.79852, abs=1e-4)
    assert terms["task"][2].item() == pytest.approx(math.exp(-0.5) * 0.79852, abs=1e-4)


def test_objdex_betas():
    z, q = torch.zeros(1, 3), torch.tensor([[1.0, 0, 0, 0]])
    turned = quat.about_axis(torch.tensor([1.0, 0, 0]), torch.tensor([0.1]))
    r = rewards.task_terms(torch.tensor([[0.1, 0, 0]]), turned, torch.zeros(1), z, q, torch.zeros(1), (1.0, 20.0, 5.0))
    assert r["task"].item() == pytest.approx(math.exp(-0.1) * math.exp(-2.0), rel=1e-4)


def test_rotation_distance_ignores_quaternion_sign():
    q = quat.about_axis(torch.tensor([1.0, 0, 0]), torch.tensor([0.3]))
    assert quat.angle_between(q, -q).item() == pytest.approx(0.0, abs=1e-3)


def test_imitation_is_half_wrist_half_keypoints():
    ref = torch.zeros(1, 4, 3)
    kp = ref.clone()
    kp[0, 0, 0] = 0.1  # one of four keypoints 10 cm off
    keypoints = (3 + math.exp(-2.0)) / 4  # exp(-20 * 0.1) = 0.1353 -> 0.7838
    assert rewards.keypoint_imitation(kp, ref, 20.0).item() == pytest.approx(keypoints, rel=1e-6)
    wrist_ref = torch.tensor([[[0.0, 0, 0, 1, 0, 0, 0], [0.0, 0, 0, 1, 0, 0, 0]]])
    wrist = wrist_ref.clone()
    wrist[0, 0, 0] = 0.02  # left wrist 2 cm off: (exp(0) + exp(-0.2)) / 2 = 0.9094
    wrist[0, 1, 3:] = quat.about_axis(torch.tensor([0.0, 0, 1]), torch.tensor(0.2))  # right turned 0.2 rad
    hand_l, hand_r = (1 + math.exp(-0.2)) / 2, (math.exp(-0.6) + 1) / 2  # 0.9094, 0.7744
    w = rewards.wrist_imitation(wrist, wrist_ref, 3.0, 10.0).item()
    assert w == pytest.approx((hand_l + hand_r) / 2, rel=1e-5)
    r = rewards.imitation(kp, ref, wrist, wrist_ref, 20.0, (3.0, 10.0), 0.5).item()
    assert r == pytest.approx(0.5 * (hand_l + hand_r) / 2 + 0.5 * keypoints, rel=1e-5)
    assert rewards.imitation(kp, ref, wrist, wrist_ref, 20.0, (3.0, 10.0), 0.0).item() == pytest.approx(keypoints)


def test_bc_is_on_the_pd_target_over_the_joint_range():
    target, ref = torch.tensor([[0.1, 0.0, 0.5]]), torch.zeros(1, 3)
    span = torch.tensor([2.0, 2.0, 1.0])
    # exp(-500 * 0.5 * 0.01 / 2) = exp(-1.25) = 0.2865; 1; exp(-500 * 0.5 * 0.25 / 1) = exp(-62.5) ~ 0
    expected = (math.exp(-1.25) + 1.0 + math.exp(-62.5)) / 3
    assert rewards.behaviour_cloning(target, ref, span, 500.0).item() == pytest.approx(expected, rel=1e-6)


def test_contact_reward_cases():
    # one hand, one part, four links: both valid 1 cm apart / policy only / demo only / neither
    pos = torch.zeros(1, 1, 1, 4, 3)
    demo = torch.zeros(1, 1, 1, 4, 3)
    demo[..., 0, 0] = 0.01
    valid = torch.tensor([True, True, False, False]).view(1, 1, 1, 4)
    demo_valid = torch.tensor([True, False, True, False]).view(1, 1, 1, 4)
    # the reference (mask_zero_contact): an empty slot costs d_max like a missed one
    r = rewards.contact(pos, valid, demo, demo_valid, beta=10.0, d_max=1.0)
    assert r.item() == pytest.approx((math.exp(-0.1) + 3 * math.exp(-10.0)) / 4, rel=1e-6)
    # the paper's text: an empty slot pays 1
    r = rewards.contact(pos, valid, demo, demo_valid, beta=10.0, d_max=1.0, mask_zero_contact=False)
    assert r.item() == pytest.approx((math.exp(-0.1) + 2 * math.exp(-10.0) + 1.0) / 4, rel=1e-6)


def test_a_hands_off_policy_earns_nothing_from_contact():
    # 74 % of the slots empty in the demo, the policy touching nothing: ~0 with the reference's mask
    valid = torch.zeros(1, 2, 2, 25, dtype=torch.bool)
    demo_valid = torch.rand(1, 2, 2, 25, generator=torch.Generator().manual_seed(0)) > 0.74
    pos = torch.zeros(1, 2, 2, 25, 3)
    assert rewards.contact(pos, valid, pos, demo_valid, 10.0, 1.0).item() == pytest.approx(math.exp(-10.0))
    assert rewards.contact(pos, valid, pos, demo_valid, 10.0, 1.0, False).item() > 0.6


def test_penalties():
    assert rewards.action_penalty(torch.tensor([[1.0, -1.0, 0.0, 0.0]])).item() == pytest.approx(0.5)
    f = torch.tensor([[100.0, 600.0, 900.0, 0.0]])
    assert rewards.force_penalty(f, 500.0).item() == pytest.approx(125.0)
