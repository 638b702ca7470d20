"""The built-in synthetic demonstrations: they load, their objects compile, the hands touch the object
without deep penetration, the motion is smooth and realistic in size, and the PNG is drawn."""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import last_line
from scipy.spatial import ConvexHull, cKDTree

from src.app.store import Store
from src.data.demo import load_demo, object_xml, part_poses
from src.data.meshes import read_obj
from src.data.rotations import hinge_quat, quat_mul, quat_to_mat
from src.data.show import show_demo
from src.data.synthetic.hand import MIRROR
from src.data.synthetic.motions import generate, sample_params
from src.data.synthetic.objects import MASSES, OBJECTS

CLIPS = ("lidbox-0-100", "lidbox-0-300", "booklet-0-100", "booklet-0-300", "clamshell-0-300")
TABLE_Z, TABLE_XY, TABLE_HALF = 0.95, (0.0, -0.08), 0.1


@pytest.fixture(scope="module")
def cache(synthetic_cache):
    return synthetic_cache  # shared with the other tests of the session that prepare synthetic clips


@pytest.fixture(scope="module")
def demos(cache):
    from hydra import compose, initialize_config_dir

    from src.entry import CONF_DIR

    out = {}
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        for clip in CLIPS:
            cfg = compose(config_name="config", overrides=[f"clip={clip}", f"paths.cache={cache}"])
            out[clip] = load_demo(Store(cfg).demo().path)
    return out


def penetration_and_distance(demo, side: str) -> tuple[np.ndarray, np.ndarray]:
    """Per frame: deepest hand-point penetration into either part (m) and closest hand-point distance.

    The synthetic parts are convex, so the depth inside is exactly -max over the hull's face planes; the
    distance outside is taken to the dense surface points (an upper bound, a few mm coarse)."""
    folder = object_xml(demo).parent
    pos, quat = part_poses(demo["obj_pos"], demo["obj_quat"], demo["obj_hinge"])
    verts = demo[f"{side}/verts"]  # (T, V, 3)
    depth = np.zeros(len(verts))
    dist = np.full(len(verts), np.inf)
    for i, part in enumerate(("bottom", "top")):
        planes = ConvexHull(read_obj(folder / f"{part}_visual.obj").vertices).equations  # (F, 4) outward
        tree = cKDTree(demo["part_points"][i])
        local = np.einsum("tji,tvj->tvi", quat_to_mat(quat[:, i]), verts - pos[:, i, None])
        signed = (local @ planes[:, :3].T + planes[:, 3]).max(axis=-1)  # (T, V), < 0 inside
        depth = np.maximum(depth, np.maximum(-signed, 0).max(axis=1))
        d, _ = tree.query(local.reshape(-1, 3))
        dist = np.minimum(dist, np.where(signed < 0, 0.0, d.reshape(signed.shape)).min(axis=1))
    return depth, dist


def held_frames(demo, side: str) -> np.ndarray:
    mask = np.zeros(len(demo["obj_hinge"]), bool)
    for a, b, _ in demo.meta["synthetic"]["held"][side]:
        mask[a:b] = True
    return mask


def test_clips_load_with_the_documented_meta(demos):
    for clip, demo in demos.items():
        n = int(clip.split("-")[2])
        assert len(demo["obj_hinge"]) == n and demo["left/joints"].shape == (n, 21, 3)
        m = demo.meta
        assert (m["clip"], m["object"], m["source"], m["fps"], m["playback"]) == (
            clip + "-s01-u01",
            clip.split("-")[0],
            "synthetic",
            60.0,
            "demo",
        )
        assert m["part_names"] == ["bottom", "top"] and m["sequence_frames"] >= 320
        assert 0.0 == m["hinge_range"][0] < np.radians(60) < m["hinge_range"][1] < np.radians(100)
        assert object_xml(demo).is_file()
        assert demo["left/verts"].shape[1] == demo["right/verts"].shape[1] and 300 <= demo["left/verts"].shape[1] <= 800


def test_object_models_compile_with_plausible_mass(demos):
    for demo in demos.values():
        model = mujoco.MjModel.from_xml_path(str(object_xml(demo)))
        masses = [float(model.body_mass[model.body(p).id]) for p in ("bottom", "top")]
        own = MASSES[demo.meta["object"]]  # ARCTIC-like part masses, else the density's
        assert masses == pytest.approx(own, rel=1e-6) if own else 0.1 <= sum(masses) <= 0.6
        assert model.nq == 8 and model.njnt == 2


def test_objects_rest_on_the_support_box_at_frame_0(demos):
    for clip, demo in demos.items():
        pos, quat = part_poses(demo["obj_pos"][:1], demo["obj_quat"][:1], demo["obj_hinge"][:1])
        pts = np.concatenate([demo["part_points"][i] @ quat_to_mat(quat[0, i]).T + pos[0, i] for i in range(2)])
        assert pts[:, 2].min() == pytest.approx(TABLE_Z, abs=2e-3), clip
        assert (np.abs(pts[:, :2] - TABLE_XY) <= TABLE_HALF).all(), clip
        size = pts.max(0) - pts.min(0)
        assert 0.08 <= size.max() <= 0.16, clip


def test_hands_touch_but_do_not_penetrate_during_grasps(demos):
    for clip, demo in demos.items():
        for side in ("left", "right"):
            held = held_frames(demo, side)
            assert held.sum() > 0.5 * len(held) or clip.endswith("-300"), (clip, side)
            depth, dist = penetration_and_distance(demo, side)
            assert depth.max() < 0.005, (clip, side, depth.max())  # nowhere deeper than 5 mm
            assert dist[held].max() < 0.006, (clip, side, dist[held].max())  # touching in every held frame
            assert dist[:3].min() > 0.02  # the hands start a few cm away (pre-grasp)


def test_first_100_frames_are_a_complete_manipulation(demos):
    demo = demos["lidbox-0-100"]
    for side in ("left", "right"):
        assert demo.meta["synthetic"]["held"][side][0][0] <= 15  # grasped within 15 frames
    z = demo["obj_pos"][:, 2]
    assert 0.08 <= z[60:].mean() - z[0] <= 0.12
    q0, q1 = demo["obj_quat"][0], demo["obj_quat"][99]
    angle = 2 * np.degrees(np.arccos(min(1.0, abs(float(q0 @ q1)))))
    assert 20 <= angle <= 45
    assert np.abs(demo["obj_hinge"]).max() < 1e-6
    long = demos["lidbox-0-300"]
    assert np.radians(60) <= long["obj_hinge"].max() <= np.radians(90)  # the lid opens ...
    assert long["obj_hinge"][-1] < 1e-3  # ... and closes again within 300 frames


def test_motion_is_smooth_at_playback_rate(demos):
    """Played one frame per 1/60 s: human speeds (wrists about 1 m/s, fingertips up to 2), no jumps."""
    dt = 1 / 60
    for demo in demos.values():
        for key, v_max in (("obj_pos", 1.0), ("left/joints", 2.2), ("right/joints", 2.2)):
            x = demo[key].reshape(len(demo[key]), -1, 3)
            v = np.linalg.norm(np.diff(x, axis=0), axis=-1) / dt
            a = np.linalg.norm(np.diff(x, 2, axis=0), axis=-1) / dt**2
            assert v.max() < v_max and a.max() < 40, (key, v.max(), a.max())
        for side in ("left", "right"):
            assert np.linalg.norm(np.diff(demo[f"{side}/joints"][:, 0], axis=0), axis=-1).max() / dt < 1.6
        assert np.abs(np.diff(demo["obj_hinge"])).max() / dt < 5.0


def test_hand_frames_are_mano_and_mirror(demos):
    demo = demos["lidbox-0-300"]
    local = {}
    for side in ("left", "right"):
        j = demo[f"{side}/joints"].astype(np.float64)
        r = quat_to_mat(demo[f"{side}/wrist_quat"])
        local[side] = np.einsum("tji,tkj->tki", r, j - j[:, :1])  # joints in the hand frame
    for t in (0, 50, 90):  # both hands hold (or approach) the two ends here
        right = local["right"][t]
        mid = right[4] / np.linalg.norm(right[4])
        assert mid[0] < -0.95  # fingers along -x
        assert right[1, 2] > right[7, 2]  # index on the +z (thumb) side of the pinky
        # the left hand is the mirror image where both hold the mirrored end grasp
        np.testing.assert_allclose(local["left"][t], local["right"][t] * MIRROR, atol=2e-5)
    palm = np.linalg.norm(local["right"][0, 4])
    finger = sum(np.linalg.norm(local["right"][0, b] - local["right"][0, a]) for a, b in ((4, 5), (5, 6), (6, 18)))
    assert 0.09 <= palm <= 0.10 and 0.085 <= finger <= 0.105


def test_deterministic_for_a_seed():
    obj = OBJECTS["booklet"]
    cfg = {"lift": [0.08, 0.12], "rotate_deg": [20, 40], "tilt_deg": [5, 12], "lid_deg": [60, 85], "pregrasp": 0.04}
    from src.data.synthetic.hand import HandModel

    a = generate(obj, sample_params(cfg, 3, 1), HandModel(), 0.0015)
    b = generate(obj, sample_params(cfg, 3, 1), HandModel(), 0.0015)
    np.testing.assert_array_equal(a.joints["left"], b.joints["left"])
    np.testing.assert_array_equal(a.obj_pos, b.obj_pos)
    assert sample_params(cfg, 4, 1) != sample_params(cfg, 3, 1)


def test_lid_follows_the_right_hand(demos):
    """While the right hand holds the lid, it moves rigidly with the top part."""
    demo = demos["lidbox-0-300"]
    a, b, part = next(r for r in demo.meta["synthetic"]["held"]["right"] if r[2] == "top")
    top_q = quat_mul(demo["obj_quat"], hinge_quat(demo["obj_hinge"]))
    rel = np.einsum("tji,tj->ti", quat_to_mat(top_q), demo["right/joints"][:, 17] - demo["obj_pos"])
    assert np.ptp(rel[a:b], axis=0).max() < 1e-4
    assert demo["obj_hinge"][a:b].max() > np.radians(55)


def test_reuse_and_rebuild(demos, cache, compose):
    cfg = compose("clip=lidbox-0-100", f"paths.cache={cache}")
    path = Store(cfg).demo().path
    assert path == demos["lidbox-0-100"].path
    stamp = path.stat().st_mtime_ns
    assert Store(cfg).demo().path == path and path.stat().st_mtime_ns == stamp
    other = Store(compose("clip=lidbox-0-100", f"paths.cache={cache}", "data.surface_points=500")).demo().path
    assert other != path and load_demo(other)["part_points"].shape == (2, 500, 3)


def test_entries_print_the_path_last(demos, cache, tmp_path, entry):
    r = entry("src.data.prepare", "clip=lidbox-0-100", f"paths.cache={cache}")
    assert r.returncode == 0, r.stderr
    assert Path(last_line(r.stdout)) == demos["lidbox-0-100"].path.resolve() or last_line(r.stdout) == str(
        demos["lidbox-0-100"].path
    )


def test_show_draws_the_hands_on_the_object(demos, cache, compose, tmp_path):
    cfg = compose("clip=lidbox-0-100", f"paths.cache={cache}", f"paths.outputs={tmp_path}")
    png = show_demo(cfg)
    assert png == tmp_path / "figures" / "demo-lidbox-0-100.png"
    import matplotlib.image

    img = matplotlib.image.imread(png)
    assert img.shape[0] > 400 and img.shape[1] > 1200
    colours = img[..., :3].reshape(-1, 3)
    red = (colours[:, 0] > 0.7) & (colours[:, 1] < 0.3) & (colours[:, 2] < 0.3)
    blue = (colours[:, 2] > 0.6) & (colours[:, 0] < 0.3) & (colours[:, 1] < 0.4)
    assert red.sum() > 500 and blue.sum() > 500
    json.dumps(demos["lidbox-0-100"].meta)  # meta stays plain JSON


def test_a_truncated_generated_clip_is_reported_and_rebuilt(tmp_path, caplog):
    import logging

    from src.data.synthetic import check_synthetic, ensure_synthetic

    cfg = {"hand_scale": 1.0, "clearance": 0.0015, "pregrasp": 0.04, "lift": [0.08, 0.12], "rotate_deg": [20, 40]}
    cfg |= {"tilt_deg": [5, 12], "lid_deg": [60, 85]}
    folder = ensure_synthetic("lidbox", 0, cfg, tmp_path)
    seq = folder / "processed" / "seqs" / "s01" / "lidbox_use_01.npy"
    whole = seq.read_bytes()
    seq.write_bytes(whole[: len(whole) // 3])  # killed while copying, a full disk
    assert check_synthetic(folder, "lidbox") is not None
    with caplog.at_level(logging.WARNING, logger="data.synthetic"):
        again = ensure_synthetic("lidbox", 0, cfg, tmp_path)
    assert again == folder and "is unusable (processed/seqs/s01/lidbox_use_01.npy" in caplog.text
    assert seq.read_bytes() == whole and check_synthetic(folder, "lidbox") is None
