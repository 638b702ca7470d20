"""Contact approximation: a hand-made case with a known answer, sampling, source contacts, frames, errors."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from src.contact import approx as A


def test_hand_made_case_known_answer():
    # each part: 4 points on a line at x = 0..3 cm, the top one 0.5 m above in y
    line = np.array([[0.0, 0, 0], [0.01, 0, 0], [0.02, 0, 0], [0.03, 0, 0]])
    parts = np.stack([line, line + [0, 0.5, 0]])  # (2, 4, 3)
    # the hand is 5 mm from bottom points 0, 1 and top point 1; gamma 8 mm (the next points are 11 mm away)
    hand = np.array([[0.0, 0.005, 0], [0.01, 0.005, 0], [0.01, 0.505, 0]])
    pts, prt = A.frame_contacts_from_verts(parts, hand, gamma=0.008, max_points=50)
    got = {(tuple(np.round(p, 3).tolist()), int(q)) for p, q in zip(pts, prt, strict=True)}
    assert got == {((0.0, 0.0, 0.0), 0), ((0.01, 0.0, 0.0), 0), ((0.01, 0.5, 0.0), 1)}
    # two links: link 0 near the bottom points, link 1 near the top: means per (part, link)
    links = np.array([[0.005, -0.01, 0], [0.0, 0.6, 0]])
    pos, valid = A.aggregate(pts, prt, links)
    assert valid.tolist() == [[True, False], [False, True]]
    np.testing.assert_allclose(pos[0, 0], [0.005, 0, 0], atol=1e-12)
    np.testing.assert_allclose(pos[1, 1], [0.01, 0.5, 0], atol=1e-12)
    assert np.all(pos[~valid] == 0)


def test_farthest_point_sampling_spreads_and_caps():
    line = np.stack([np.linspace(0, 1, 101), np.zeros(101), np.zeros(101)], -1)
    idx = A.farthest_points(line, 3)
    assert sorted(line[idx, 0].tolist()) == [0.0, 0.5, 1.0]
    assert len(A.farthest_points(line, 500)) == 101


def test_source_contacts_cap_and_none_marker():
    rng = np.random.default_rng(0)
    pts = rng.uniform(size=(80, 3))
    part = np.where(np.arange(80) < 10, -1, np.arange(80) % 2).astype(np.int8)
    p, q = A.frame_contacts_given(pts, part, max_points=50)
    assert len(p) == 50 and set(q.tolist()) <= {0, 1}
    assert not any((pts[:10, None] == p[None]).all(-1).any(1))  # the -1 points are never used


def test_contact_tensor_in_object_base_frame():
    canon = np.array([[0.02, 0.0, 0.01]])  # a contact point in canonical coordinates
    pos, quat = np.array([0.1, -0.2, 1.0]), Rotation.from_euler("z", 0.7).as_quat(scalar_first=True)
    world = canon @ Rotation.from_quat(quat, scalar_first=True).as_matrix().T + pos
    links = np.array([[[0.1, -0.2, 1.0], [5.0, 5.0, 5.0]]])  # (T=1, K=2, 3)
    C, M, counts = A.contact_tensor([(world, np.array([0]))], links, pos[None], quat[None])
    assert C.shape == (1, 2, 2, 3) and M.shape == (1, 2, 2)
    assert M[0].tolist() == [[True, False], [False, False]]
    np.testing.assert_allclose(C[0, 0, 0], canon[0], atol=1e-12)
    assert counts.tolist() == [[1, 0]]


def test_missing_hand_surface_and_contacts_is_an_error(tmp_path):
    from fabricate import demo_artifact, write_box_object

    from src.artifacts import load
    from src.contact.pipeline import raw_contacts
    from src.errors import StageError

    demo = load(demo_artifact(tmp_path / "demo.npz", write_box_object(tmp_path / "obj").parent, T=3), "demo")
    with pytest.raises(StageError, match="verts"):
        raw_contacts(demo, "left", 0.01, 50)
