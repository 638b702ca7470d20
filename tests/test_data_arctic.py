"""ARCTIC raw and processed layouts, and the numpy MANO layer: loaded demos match known poses."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from data_fixtures import (
    TOP_MM,
    T,
    boxy_joints,
    boxy_state,
    fake_mano,
    make_arctic_raw,
    write_arctic_template,
    write_mano_npy,
    write_mano_pkl,
    write_object_npy,
    write_processed,
)

from src.app.store import Store
from src.data.demo import load_demo, object_xml, part_poses
from src.data.mano import load_mano_model, mano_forward


def rot_z(a: float) -> np.ndarray:
    return np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])


@pytest.fixture
def demo_of(compose, tmp_path):
    def _demo(root, clip="boxy-0-40", *overrides):
        cfg = compose(f"clip={clip}", f"data.root={root}", f"paths.cache={tmp_path / 'cache'}", *overrides)
        return load_demo(Store(cfg).demo().path)

    return _demo


def test_raw_layout_units_quaternions_and_part_poses(tmp_path, demo_of):
    root = make_arctic_raw(tmp_path / "arctic")
    demo = demo_of(root, "boxy-0-40", "data.format=arctic_raw")
    s = boxy_state()
    assert demo.meta["source"] == "arctic_raw" and demo.meta["fps"] == 30.0 and demo.meta["playback"] == "demo"
    np.testing.assert_allclose(demo["obj_pos"], s["trans_mm"] / 1000.0, atol=1e-6)  # mm -> m
    np.testing.assert_allclose(demo["obj_hinge"], s["hinge"], atol=1e-6)
    # axis-angle (0, 0, a) about z is the quaternion (cos a/2, 0, 0, sin a/2) in w, x, y, z order
    a = s["aa"][:, 2]
    want = np.stack([np.cos(a / 2), 0 * a, 0 * a, np.sin(a / 2)], -1)
    np.testing.assert_allclose(demo["obj_quat"], want, atol=1e-6)
    # The top part's corner, rotated by the hinge about canonical -z, then by the object pose.
    corner = np.array([TOP_MM[0][0], TOP_MM[1][1], TOP_MM[1][2]]) / 1000.0
    pos, quat = part_poses(demo["obj_pos"], demo["obj_quat"], demo["obj_hinge"])
    from src.data.rotations import quat_to_mat

    for t in (0, 17, T - 1):
        expected = rot_z(a[t]) @ rot_z(-s["hinge"][t]) @ corner + s["trans_mm"][t] / 1000.0
        np.testing.assert_allclose(quat_to_mat(quat[t, 1]) @ corner + pos[t, 1], expected, atol=1e-6)
        np.testing.assert_allclose(quat_to_mat(quat[t, 0]) @ corner + pos[t, 0], rot_z(a[t]) @ corner + pos[t, 0])
    # Hands come from the processed sequence, in ARCTIC joint order.
    np.testing.assert_allclose(demo["left/joints"], boxy_joints("left"))
    np.testing.assert_allclose(demo["right/wrist_quat"][0], [np.cos(-0.15), 0, 0, np.sin(-0.15)], atol=1e-6)
    assert demo.meta["hinge_range"] == pytest.approx([0.0, 1.3], abs=1e-5)
    assert demo.meta["part_names"] == ["bottom", "top"]
    assert demo["part_points"].shape == (2, 800, 3)


def test_part_points_follow_the_mujoco_model(tmp_path, demo_of):
    """The object model's hinge is the demo's convention: MuJoCo's top body pose equals part_poses."""
    demo = demo_of(make_arctic_raw(tmp_path / "arctic"), "boxy-0-40", "data.format=arctic_raw")
    model = mujoco.MjModel.from_xml_path(str(object_xml(demo)))
    data = mujoco.MjData(model)
    pos, quat = part_poses(demo["obj_pos"], demo["obj_quat"], demo["obj_hinge"])
    for t in (5, 30):
        data.qpos[:3], data.qpos[3:7], data.qpos[7] = demo["obj_pos"][t], demo["obj_quat"][t], demo["obj_hinge"][t]
        mujoco.mj_kinematics(model, data)
        top = model.body("top").id
        np.testing.assert_allclose(data.xpos[top], pos[t, 1], atol=1e-6)
        np.testing.assert_allclose(np.abs(data.xquat[top] @ quat[t, 1]), 1.0, atol=1e-6)


def test_clip_slicing(tmp_path, demo_of):
    root = make_arctic_raw(tmp_path / "arctic")
    demo = demo_of(root, "boxy-10-25", "data.format=arctic_raw")
    assert len(demo["obj_hinge"]) == 15 and demo.meta["frames"] == [10, 25]
    np.testing.assert_allclose(demo["obj_pos"], boxy_state()["trans_mm"][10:25] / 1000.0, atol=1e-6)
    np.testing.assert_allclose(demo["right/joints"], boxy_joints("right")[10:25])
    # the joint limits come from the whole sequence, not the slice
    assert demo.meta["hinge_range"][1] == pytest.approx(1.3, abs=1e-5)


def test_processed_layout_with_verts_and_auto_detection(tmp_path, demo_of):
    root = tmp_path / "arctic"
    write_arctic_template(root)
    write_processed(root, with_verts=True)
    demo = demo_of(root, "boxy-0-40")  # data.format=auto
    assert demo.meta["source"] == "arctic_processed"
    assert demo["left/verts"].shape == (T, 778, 3)
    np.testing.assert_allclose(demo["obj_pos"], boxy_state()["trans_mm"] / 1000.0, atol=1e-6)
    np.testing.assert_allclose(demo["left/joints"], boxy_joints("left"))


def test_realtime_playback_resamples_to_the_control_rate(tmp_path, demo_of):
    root = make_arctic_raw(tmp_path / "arctic")
    demo = demo_of(root, "boxy-0-40", "data.format=arctic_raw", "data.playback=realtime")
    assert demo.meta["fps"] == pytest.approx(60.0, rel=1e-5) and demo.meta["source_fps"] == 30.0
    assert len(demo["obj_hinge"]) == 79  # 39 intervals of 1/30 s at 1/60 s
    s = boxy_state(np.arange(79) / 2.0)  # the fixture is linear in time
    np.testing.assert_allclose(demo["obj_pos"], s["trans_mm"] / 1000.0, atol=1e-5)
    a = s["aa"][:, 2]  # slerp of a rotation about a fixed axis interpolates its angle
    np.testing.assert_allclose(demo["obj_quat"], np.stack([np.cos(a / 2), 0 * a, 0 * a, np.sin(a / 2)], -1), atol=1e-5)


# ------------------------------------------------------------------------------------------------ MANO
@pytest.fixture
def mano_model(tmp_path):
    raw = fake_mano()
    return raw, load_mano_model(write_mano_pkl(tmp_path / "MANO_RIGHT.pkl", raw))


def test_mano_pkl_with_chumpy_objects_loads_without_chumpy(mano_model):
    raw, model = mano_model
    np.testing.assert_allclose(model.v_template, raw["v_template"])
    np.testing.assert_allclose(model.j_regressor, raw["J_regressor"])
    assert model.parents[0] == -1 and list(model.parents[1:4]) == [0, 1, 2]


def test_mano_rest_pose_gives_regressed_template_joints(mano_model):
    raw, model = mano_model
    zero = np.zeros((1, 3))
    joints, verts = mano_forward(model, zero, -model.hands_mean[None], zero, np.zeros(10))
    np.testing.assert_allclose(verts[0], raw["v_template"], atol=1e-12)
    np.testing.assert_allclose(joints[0, :16], raw["J_regressor"] @ raw["v_template"], atol=1e-12)
    np.testing.assert_allclose(joints[0, 16:], raw["v_template"][[744, 320, 443, 554, 671]], atol=1e-12)


def test_mano_global_rotation_pivots_about_j0_and_adds_trans(mano_model):
    raw, model = mano_model
    rot, trans = np.array([[0.0, 0.0, 0.7]]), np.array([[0.1, -0.2, 0.9]])
    joints, verts = mano_forward(model, rot, -model.hands_mean[None], trans, np.zeros(10))
    j0 = raw["J_regressor"][0] @ raw["v_template"]
    want = (raw["v_template"] - j0) @ rot_z(0.7).T + j0 + trans
    np.testing.assert_allclose(verts[0], want, atol=1e-12)
    np.testing.assert_allclose(joints[0, 0], j0 + trans[0], atol=1e-12)


def test_mano_finger_rotation_moves_only_its_children(mano_model):
    raw, model = mano_model
    pose = -model.hands_mean[None].copy()
    pose[0, 2] += 0.5  # index1 (joint 1) about z
    joints, _ = mano_forward(model, np.zeros((1, 3)), pose, np.zeros((1, 3)), np.zeros(10))
    rest = raw["J_regressor"] @ raw["v_template"]
    np.testing.assert_allclose(joints[0, [0, 1, 4, 7, 10, 13]], rest[[0, 1, 4, 7, 10, 13]], atol=1e-12)
    np.testing.assert_allclose(joints[0, 2], rot_z(0.5) @ (rest[2] - rest[1]) + rest[1], atol=1e-12)


def test_raw_hands_from_mano_npy(tmp_path, demo_of):
    root = tmp_path / "arctic"
    write_arctic_template(root)
    write_object_npy(root)
    mano_p = write_mano_npy(root)
    mano_dir = tmp_path / "mano"
    for side in ("LEFT", "RIGHT"):
        write_mano_pkl(mano_dir / f"MANO_{side}.pkl", fake_mano())
    demo = demo_of(root, "boxy-0-40", f"data.mano_dir={mano_dir}")
    assert demo.meta["source"] == "arctic_raw"
    p = np.load(mano_p, allow_pickle=True).item()["right"]
    model = load_mano_model(mano_dir / "MANO_RIGHT.pkl")
    joints, verts = mano_forward(model, p["rot"], p["pose"], p["trans"], p["shape"])
    np.testing.assert_allclose(demo["right/joints"], joints, atol=1e-5)
    assert demo["right/verts"].shape == (T, 778, 3)
    from src.data.rotations import aa_to_quat

    q = aa_to_quat(p["rot"])
    assert np.allclose(np.abs(np.sum(demo["right/wrist_quat"] * q, axis=1)), 1.0, atol=1e-5)
