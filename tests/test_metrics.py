"""ADD-AUC: exact replay, monotonic in a known offset, a hand-computed case, terminations."""

from __future__ import annotations

import math

import pytest
import torch

from src import quat
from src.data.demo import pose_parts
from src.eval import metrics


def states(T: int, offset=(0.0, 0.0, 0.0), hinge: float = 0.3) -> torch.Tensor:
    s = torch.zeros(T, 8)
    s[:, :3] = torch.tensor([0.0, -0.08, 1.0]) + torch.tensor(offset)
    s[:, 3] = 1.0
    s[:, 7] = hinge
    return s


@pytest.fixture
def points():
    g = torch.Generator().manual_seed(0)
    return torch.rand(2, 50, 3, generator=g) * 0.1 - 0.05


def test_exact_replay_scores_one(points):
    target = states(30)
    add = metrics.add_per_part(target, target, points)
    frame = metrics.frame_add(add, torch.ones(30, dtype=torch.bool))
    assert metrics.add_auc(frame).item() == pytest.approx(1.0)
    assert metrics.success_curve(frame, metrics.thresholds())[0].item() == 1.0


def test_auc_falls_monotonically_with_offset(points):
    target = states(10)
    aucs = []
    for d in [0.0, 0.01, 0.02, 0.05, 0.09, 0.12]:
        add = metrics.add_per_part(states(10, (d, 0, 0)), target, points)
        aucs.append(metrics.add_auc(metrics.frame_add(add, torch.ones(10, dtype=torch.bool))).item())
    assert all(a > b for a, b in zip(aucs[:-1], aucs[1:-1], strict=False))
    # a pure translation by d gives ADD = d on both parts, so AUC = 1 - d / 0.1
    assert aucs[2] == pytest.approx(0.8, abs=1e-5) and aucs[-1] == 0.0


def test_hand_computed_case():
    """Two points on the top part; hinge error of 90 deg about -z moves (0.1,0,0) to (0,-0.1,0)."""
    pts = torch.tensor([[[0.0, 0.0, 0.0], [0.0, 0.0, 0.02]], [[0.1, 0.0, 0.0], [0.0, 0.0, 0.0]]])
    target, achieved = states(4, hinge=0.0), states(4, hinge=math.pi / 2)
    add = metrics.add_per_part(achieved, target, pts)  # bottom 0; top: mean(0.1*sqrt2, 0) = 0.0707
    assert add[0, 0].item() == pytest.approx(0.0, abs=1e-6)
    assert add[0, 1].item() == pytest.approx(0.1 * math.sqrt(2) / 2, abs=1e-5)
    frame = metrics.frame_add(add, torch.ones(4, dtype=torch.bool))  # 0.03536 per frame
    assert metrics.add_auc(frame).item() == pytest.approx(1 - 0.1 * math.sqrt(2) / 4 / 0.1, abs=1e-5)


def test_top_part_rotates_about_minus_z():
    pts = torch.tensor([[[0.0, 0.0, 0.0]], [[1.0, 0.0, 0.0]]])
    posed = pose_parts(torch.zeros(3), torch.tensor([1.0, 0, 0, 0]), torch.tensor(math.pi / 2), pts)
    torch.testing.assert_close(posed[1, 0], torch.tensor([0.0, -1.0, 0.0]), atol=1e-6, rtol=0)
    q = quat.about_axis(torch.tensor([0.0, 0.0, 1.0]), torch.tensor(math.pi / 2))  # base yaw +90
    posed = pose_parts(torch.tensor([1.0, 2, 3]), q, torch.tensor(0.0), pts)
    torch.testing.assert_close(posed[1, 0], torch.tensor([1.0, 3.0, 3.0]), atol=1e-6, rtol=0)


def test_terminated_frames_fail_at_every_threshold(points):
    target = states(10)
    add = metrics.add_per_part(target, target, points)
    alive = torch.arange(10) < 6  # terminated after 6 frames
    frame = metrics.frame_add(add, alive)
    assert metrics.add_auc(frame).item() == pytest.approx(0.6)
    curve = metrics.success_curve(frame, metrics.thresholds())
    assert torch.allclose(curve, torch.full_like(curve, 0.6))


def test_closed_form_matches_integral_of_curve(points):
    g = torch.Generator().manual_seed(1)
    frame = torch.rand(200, generator=g) * 0.15
    th = metrics.thresholds(10001)
    curve = metrics.success_curve(frame, th)
    integral = torch.trapezoid(curve, th) / metrics.TAU_MAX
    assert metrics.add_auc(frame).item() == pytest.approx(integral.item(), abs=1e-3)
