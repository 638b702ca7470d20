"""The reference's simulation details as the defaults, each pinned by its behaviour and each switchable
back for ablations: the hybrid wrist clamp, the hands' joint dynamics, the scene's collisions, the support
per object, the objects' masses, inertias and hinge range from DexMachina's decomp URDF, the synthetic
objects' ARCTIC-like masses. (The observation of every keypoint's distance is pinned in tests/test_env.py,
the horizon and minibatches in tests/test_ppo.py.)"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import torch
from data_fixtures import BOXY_HINGE, BOXY_URDF, make_dexmachina
from fabricate import BOX_XML

from src.app.config import section
from src.app.store import Store
from src.data.demo import load_demo, object_xml
from src.data.rotations import quat_to_mat, rpy_to_mat
from src.rl.actions import ActionMap
from src.sim.handmodel import load_hand
from src.sim.world import compile_scene


def test_the_defaults_are_the_reference(compose):
    cfg = compose()
    a, s, o = cfg.env.actions, cfg.sim, cfg.data.object
    assert a.wrist_limits == "clip" and list(a.wide_margin) == [0.2, 0.5]
    assert cfg.env.observations.distance_links == "keypoints"
    assert (s.scene.hand_armature, s.scene.hand_damping) == (0.1, 1.0)
    assert s.collision.hand_self and s.collision.hand_hand and s.collision.hand_world
    assert list(s.scene.support.size) == [0.2, 0.2, 0.1] and list(s.scene.support.sizes.notebook) == [0.15, 0.15, 0.1]
    assert (o.masses, o.hinge_limits, o.hinge_damping) == ("source", "source", 0.1)


def test_hybrid_wrist_targets_stay_within_the_clips_range(compose):
    """The reference clamps the wrist's residual target to the clip's range +- (0.2 m, 0.5 rad); here with a
    margin of (0.05 m, 0.2 rad) so that a full action (0.1 m, 1 rad) crosses it. `joint`: the joints' range."""
    hand = load_hand(compose().hand)
    sm = hand.sides[0]
    trans = [sm.actuated.index(j) for j in sm.wrist_trans]
    rot = [sm.actuated.index(j) for j in sm.wrist_rot]
    q_ref = torch.zeros(5, 2, sm.num_actions)
    for limits, (t, r) in (("clip", (0.05, 0.2)), ("joint", (0.1, 1.0))):
        m = ActionMap.build(hand, q_ref, "hybrid", 0.1, 1.0, (0.05, 0.2), limits)
        for sign in (1.0, -1.0):
            out = m.targets(torch.full((1, 2, sm.num_actions), sign), q_ref[:1])
            torch.testing.assert_close(out[0, :, trans], torch.full((2, 3), sign * t))
            torch.testing.assert_close(out[0, :, rot], torch.full((2, 3), sign * r))
    with pytest.raises(ValueError, match="env.actions.wrist_limits 'wide' is not one of clip, joint"):
        ActionMap.build(hand, q_ref, "hybrid", 0.1, 1.0, (0.05, 0.2), "wide")


def test_every_hand_dof_gets_the_reference_dynamics(compose):
    """Armature 0.1 and damping 1.0 on every hand DoF, the wrist's included; null keeps the hand model's."""
    cfg = compose()
    hand = load_hand(cfg.hand)
    model, _ = compile_scene(hand, None, section(cfg, "sim"))
    assert model.nv == sum(len(sm.joints) for sm in hand.sides)  # no object: every DoF is a hand's
    np.testing.assert_array_equal(model.dof_armature, 0.1)
    np.testing.assert_array_equal(model.dof_damping, 1.0)
    own, _ = compile_scene(
        hand, None, section(compose("sim.scene.hand_armature=null", "sim.scene.hand_damping=null"), "sim")
    )
    mjcf = mujoco.MjModel.from_xml_path(str(hand.sides[0].mjcf))
    np.testing.assert_array_equal(own.dof_armature[: mjcf.nv], mjcf.dof_armature)
    np.testing.assert_array_equal(own.dof_damping[: mjcf.nv], mjcf.dof_damping)
    assert not np.allclose(mjcf.dof_damping, 1.0)


def _touch(model: mujoco.MjModel, a: int, b: int) -> bool:
    """MuJoCo's contact filter for geoms a and b."""
    return bool(model.geom_contype[a] & model.geom_conaffinity[b] or model.geom_contype[b] & model.geom_conaffinity[a])


def _pairs(model: mujoco.MjModel) -> dict[str, bool]:
    names = [model.geom(i).name for i in range(model.ngeom)]
    hand = {
        s: [i for i, n in enumerate(names) if n.startswith(f"{s}/") and model.geom_contype[i]]
        for s in ("left", "right")
    }
    floor, support = names.index("floor"), names.index("support")
    return {
        "hands": all(_touch(model, a, b) for a in hand["left"] for b in hand["right"]),
        "support": all(_touch(model, g, support) for g in hand["left"] + hand["right"]),
        "floor": all(_touch(model, g, floor) for g in hand["left"] + hand["right"]),
        "none": not any(_touch(model, a, b) for a in hand["left"] for b in hand["right"] + [floor, support]),
    }


def test_the_hands_touch_each_other_the_support_and_the_floor(compose):
    hand = load_hand(compose().hand)
    model, _ = compile_scene(hand, None, section(compose(), "sim"))
    got = _pairs(model)
    assert got["hands"] and got["support"] and got["floor"]
    off = compose("sim.collision.hand_hand=false", "sim.collision.hand_world=false")
    assert _pairs(compile_scene(hand, None, section(off, "sim"))[0])["none"]


def test_the_support_is_sized_for_its_object(compose, tmp_path):
    """0.2 x 0.2 m for every object but the notebook's 0.15 x 0.15 m (the object model's name decides)."""
    cfg = compose()
    hand, sim = load_hand(cfg.hand), section(cfg, "sim")
    sizes = {}
    for name in ("testbox", "notebook"):
        xml = tmp_path / name / "object.xml"
        xml.parent.mkdir()
        xml.write_text(BOX_XML.replace('model="testbox"', f'model="{name}"'))
        model, _ = compile_scene(hand, xml, sim)
        sizes[name] = (2 * model.geom("support").size).round(6).tolist()
    assert sizes == {"testbox": [0.2, 0.2, 0.1], "notebook": [0.15, 0.15, 0.1]}


def _parts(model: mujoco.MjModel) -> dict[str, tuple[float, np.ndarray, np.ndarray]]:
    """Each part's mass, centre of mass and inertia tensor (canonical axes) in a compiled object model."""
    out = {}
    for part in ("bottom", "top"):
        b = model.body(part)
        rot = quat_to_mat(np.asarray(b.iquat))
        out[part] = (float(b.mass[0]), np.asarray(b.ipos), rot @ np.diag(b.inertia) @ rot.T)
    return out


def test_a_dexmachina_objects_physics_is_its_decomp_urdfs(compose, tmp_path):
    root = make_dexmachina(tmp_path / "arctic", urdf=True)
    base = ("clip=boxy-5-35", f"data.root={root}", f"paths.cache={tmp_path / 'cache'}")
    demo = load_demo(Store(compose(*base)).demo().path)
    model = mujoco.MjModel.from_xml_path(str(object_xml(demo)))
    for part, (mass, com, inertia) in _parts(model).items():
        m, xyz, rpy, (ixx, ixy, ixz, iyy, iyz, izz) = BOXY_URDF[part]
        local = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        assert mass == pytest.approx(m, rel=1e-6)
        np.testing.assert_allclose(com, xyz, atol=1e-9)
        np.testing.assert_allclose(inertia, rpy_to_mat(rpy) @ local @ rpy_to_mat(rpy).T, rtol=1e-4, atol=1e-10)
    hinge = model.joint("hinge")
    np.testing.assert_allclose(hinge.range, BOXY_HINGE)
    assert demo.meta["masses"] == pytest.approx([BOXY_URDF["bottom"][0], BOXY_URDF["top"][0]])
    assert model.dof_damping[hinge.dofadr[0]] == pytest.approx(0.1)
    # switched back: masses from the density, the hinge's range from the clip
    cfg = compose(*base, "data.object.masses=density", "data.object.hinge_limits=clip")
    back = load_demo(Store(cfg).demo().path)
    model = mujoco.MjModel.from_xml_path(str(object_xml(back)))
    assert abs(_parts(model)["bottom"][0] - BOXY_URDF["bottom"][0]) > 0.05
    h = demo["obj_hinge"]
    full = np.asarray(back.meta["hinge_range"])
    assert full[0] <= h.min() and full[1] < BOXY_HINGE[1] and full[1] >= h.max()


def test_the_synthetic_lidbox_weighs_as_arcitcs_box(compose, synthetic_cache):
    demo = load_demo(Store(compose("clip=lidbox-0-100", f"paths.cache={synthetic_cache}")).demo().path)
    assert demo.meta["masses"] == pytest.approx([0.96, 0.13])
    model = mujoco.MjModel.from_xml_path(str(object_xml(demo)))
    assert float(model.body("bottom").mass[0]) == pytest.approx(0.96, rel=1e-6)


def test_a_broken_decomp_urdf_is_named(compose, tmp_path):
    root = make_dexmachina(tmp_path / "arctic", urdf=True)
    urdf = root / "boxy" / "decomp" / "boxy_decomp.urdf"
    urdf.write_text(urdf.read_text().replace('<mass value="0.57"/>', '<mass value="heavy"/>'))
    from src.errors import StageError

    with pytest.raises(StageError, match=r"boxy_decomp.urdf: link 'bottom' mass value='heavy' is not 1 finite"):
        Store(compose("clip=boxy-5-35", f"data.root={root}", f"paths.cache={tmp_path / 'cache'}")).demo()


def test_the_new_options_refuse_other_names(compose):
    from src.app.config import CHOICES
    from src.config_checks import ConfigValueError, check

    for override, names in (
        ("data.object.masses=urdf", "source, density"),
        ("data.object.hinge_limits=demo", "source, clip"),
        ("env.actions.wrist_limits=wide", "clip, joint"),
        ("env.observations.distance_links=all", "keypoints, tips"),
    ):
        key = override.split("=")[0]
        with pytest.raises(ConfigValueError, match=rf"^{key}: expected one of {names}, got"):
            check(compose(override), choices=CHOICES)
