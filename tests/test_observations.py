"""Observation terms on hand-made states with known values."""

from __future__ import annotations

import math

import torch

from src import quat
from src.data.demo import HINGE_AXIS
from src.rl import observations as O


def test_surface_distances_known_values_with_the_lid_open():
    # bottom probes: one point at the base origin; top probes: one point 0.1 m along +x of the top frame
    probes = torch.tensor([[[0.0, 0.0, 0.0]], [[0.1, 0.0, 0.0]]])
    obj = torch.zeros(1, 8)
    obj[0, :3] = torch.tensor([1.0, 2.0, 3.0])
    obj[0, 3:7] = quat.about_axis(torch.tensor([0.0, 0.0, 1.0]), torch.tensor(math.pi / 2))  # base yawed 90 deg
    obj[0, 7] = math.pi / 2  # lid opened 90 deg about the canonical -z axis
    # where the top probe ends up in the world: base pose * hinge rotation * (0.1, 0, 0)
    q_top = quat.mul(obj[0, 3:7], quat.about_axis(torch.tensor(HINGE_AXIS), obj[0, 7]))
    top_world = obj[0, :3] + quat.rotate(q_top, torch.tensor([0.1, 0.0, 0.0]))
    tips = torch.stack([obj[0, :3] + torch.tensor([0.0, 0.0, 0.05]), top_world + torch.tensor([0.02, 0.0, 0.0])])
    d = O.surface_distances(tips.view(1, 2, 1, 3), obj, probes)  # (1, 2 sides * 1 tip * 2 parts)
    expected_bottom = torch.stack([torch.tensor(0.05), (tips[1] - obj[0, :3]).norm()])
    expected_top = torch.stack([(tips[0] - top_world).norm(), torch.tensor(0.02)])
    want = torch.stack([expected_bottom, expected_top], dim=-1).flatten()  # per tip: bottom, top
    assert torch.allclose(d[0], want, atol=1e-5), (d, want)


def test_surface_distances_match_brute_force():
    g = torch.Generator().manual_seed(0)
    B, nt, P = 64, 4, 200
    obj = torch.zeros(B, 8)
    obj[:, :3] = torch.randn(B, 3, generator=g) * 0.1 + torch.tensor([0.0, 0.0, 1.0])
    obj[:, 3:7] = torch.nn.functional.normalize(torch.randn(B, 4, generator=g), dim=-1)
    obj[:, 7] = torch.rand(B, generator=g)
    probes = torch.randn(2, P, 3, generator=g) * 0.1
    tips = obj[:, None, None, :3] + 0.1 * torch.randn(B, 2, nt, 3, generator=g)
    q_top = quat.mul(obj[:, 3:7], quat.about_axis(torch.tensor(HINGE_AXIS), obj[:, 7]))
    world = [obj[:, None, :3] + quat.rotate(q[:, None], probes[i]) for i, q in enumerate((obj[:, 3:7], q_top))]
    brute = torch.stack([(tips.flatten(1, 2)[:, :, None] - w[:, None]).norm(dim=-1).amin(-1) for w in world], -1)
    assert torch.allclose(O.surface_distances(tips, obj, probes), brute.flatten(1), atol=1e-5)
