"""Two hands + a stand-in articulated object + the support box as one scene: names, contacts, stability."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from conftest import ROOT
from omegaconf import OmegaConf

from src.app.config import section
from src.sim.handmodel import load_hand
from src.sim.scene import Scene, build_scene

HANDS = ("allegro", "schunk", "inspire", "xhand", "ability", "dexrobot")
HALF = 0.03  # half height of the stand-in object's base box (m)
# Wrist placements as in the demonstrations: either side of the object, a little above it.
WRISTS = {"left": (-0.15, -0.1, 1.05), "right": (0.15, -0.1, 1.05)}
STAND_IN = f"""<mujoco model="standin">
  <compiler angle="radian"/>
  <worldbody>
    <body name="bottom">
      <freejoint name="root"/>
      <geom name="base" type="box" size="0.04 0.04 {HALF}" pos="0 0 {HALF}" mass="0.4" contype="1" conaffinity="7"/>
      <body name="top" pos="0 0 {2 * HALF}">
        <joint name="hinge" type="hinge" axis="0 0 -1" range="0 2.6" damping="0.01"/>
        <geom name="lid" type="box" size="0.04 0.04 0.004" pos="0.04 0 0.004" mass="0.05" contype="1" conaffinity="7"/>
        <geom type="box" size="0.04 0.04 0.004" pos="0.04 0 0.004" contype="0" conaffinity="0" group="2"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


@pytest.fixture
def stand_in(tmp_path):
    """A box with a hinged lid, following the object conventions (bottom/root, top/hinge, bits 1/7)."""
    path = tmp_path / "standin.xml"
    path.write_text(STAND_IN)
    return path


def sim_cfg(compose, *overrides: str):
    return section(compose("sim=cpu", "sim.scene.object_pos=[0,-0.08,0.95]", *overrides), "sim")


def hand_of(name: str):
    return load_hand(OmegaConf.load(ROOT / "conf" / "hand" / f"{name}.yaml"))


def place_hands(
    scene: Scene, m: mujoco.MjModel, d: mujoco.MjData, spread: float | None = None
) -> dict[str, np.ndarray]:
    """Put both hands at rest at their wrist placements (or at x = -+spread); return their targets (A,)."""
    targets = {}
    for side in ("left", "right"):
        s = scene.hand.side(side)
        act = s.rest_act.copy()
        act[:3] += WRISTS[side]
        if spread is not None:
            act[0] = -spread if side == "left" else spread
        adr = [m.jnt_qposadr[m.joint(j).id] for j in scene.joints(side)]
        d.qpos[adr] = s.expand_mimic(act)
        d.ctrl[[m.actuator(a).id for a in scene.actuators(side)]] = act
        targets[side] = act
    mujoco.mj_forward(m, d)
    return targets


def test_names_are_prefixed_and_the_world_is_as_configured(compose, stand_in):
    hand = hand_of("schunk")
    scene = build_scene(hand, stand_in, sim_cfg(compose, "sim.scene.support.top=0.9"))
    assert isinstance(scene.spec, mujoco.MjSpec)
    m = scene.compile()
    for name in ("object/bottom", "object/top"):
        assert m.body(name).id > 0
    assert m.joint("object/hinge").type == mujoco.mjtJoint.mjJNT_HINGE
    assert m.joint("object/root").type == mujoco.mjtJoint.mjJNT_FREE
    for side in ("left", "right"):
        s = hand.side(side)
        assert [m.joint(j).id for j in scene.joints(side)] == sorted(m.joint(j).id for j in scene.joints(side))
        for n in (*s.tip_sites, *s.keypoint_sites, *s.link_centre_sites, s.wrist_site):
            m.site(f"{side}/{n}")
        for b in s.collision_bodies:
            m.body(f"{side}/{b}")
    assert m.nu == 2 * hand.left.num_actions and m.neq == 2 * len(hand.left.mimic)
    support = m.geom("support")
    assert support.pos[2] + support.size[2] == pytest.approx(0.9) and support.pos[:2] == pytest.approx([0, -0.08])
    assert m.opt.timestep == pytest.approx(1 / 120) and m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert m.opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL and m.opt.solver == mujoco.mjtSolver.mjSOL_NEWTON
    assert m.body("object/bottom").pos == pytest.approx([0, -0.08, 0.95])


def test_hands_skip_the_support_and_each_other_only_when_told(compose):
    """With `sim.collision.hand_hand` and `hand_world` off (the former scene) hands without an object touch
    nothing, not even inside the support and each other; by default (the reference's) they touch both."""
    counts = {}
    for flags in (("sim.collision.hand_hand=false", "sim.collision.hand_world=false"), ()):
        scene = build_scene(hand_of("allegro"), None, sim_cfg(compose, *flags))
        m = scene.compile()
        d = mujoco.MjData(m)
        place_hands(scene, m, d)
        for side in ("left", "right"):  # hands inside the support and overlapping each other
            d.qpos[m.jnt_qposadr[m.joint(scene.joints(side)[0]).id]] = 0.0
            d.qpos[m.jnt_qposadr[m.joint(scene.joints(side)[2]).id]] = 0.9
        mujoco.mj_forward(m, d)
        kinds = {
            tuple(sorted(m.body(m.geom_bodyid[g]).name.split("/")[0] for g in (c.geom1, c.geom2)))
            for c in d.contact[: d.ncon]
        }
        counts[flags] = (d.ncon, kinds)
    assert counts[("sim.collision.hand_hand=false", "sim.collision.hand_world=false")][0] == 0
    n, kinds = counts[()]
    assert n > 0 and ("left", "right") in kinds and ("left", "world") in kinds and ("right", "world") in kinds


def test_self_and_hand_hand_contacts_are_options(compose):
    hand = hand_of("inspire")
    counts = {}
    world = ("sim.collision.hand_world=false",)  # hands off the floor: only the options measured here
    off = ("sim.collision.hand_self=false", "sim.collision.hand_hand=false", *world)  # the defaults are on
    hand_hand = ("sim.collision.hand_self=false", "sim.collision.hand_hand=true", *world)
    hand_self = ("sim.collision.hand_self=true", "sim.collision.hand_hand=false", *world)
    for flags in (off, hand_hand, hand_self):
        scene = build_scene(hand, None, sim_cfg(compose, *flags))
        m = scene.compile()
        d = mujoco.MjData(m)
        place_hands(scene, m, d)
        mujoco.mj_forward(m, d)
        rest_contacts = d.ncon
        for side in ("left", "right"):  # move both hands onto the same spot, fingers fully closed
            s = hand.side(side)
            act = s.act_upper.copy()
            act[:6] = 0.0
            act[2] = 1.05
            adr = [m.jnt_qposadr[m.joint(j).id] for j in scene.joints(side)]
            d.qpos[adr] = s.expand_mimic(act)
        mujoco.mj_forward(m, d)
        pairs = {(m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]) for c in d.contact[: d.ncon]}
        names = [(m.body(a).name.split("/")[0], m.body(b).name.split("/")[0]) for a, b in pairs]
        counts[flags] = (rest_contacts, sum(a != b for a, b in names), sum(a == b for a, b in names), m.nexclude)
    assert counts[off] == (0, 0, 0, 0)
    rest, cross, same, excludes = counts[hand_hand]
    assert rest == 0 and cross > 0 and same == 0 and excludes == 0
    rest, cross, same, excludes = counts[hand_self]
    assert rest == 0 and cross == 0 and same > 0 and excludes > 0  # adjacent links are excluded at rest


def _random_targets(scene: Scene, m: mujoco.MjModel, d: mujoco.MjData, rest: dict, seconds: float = 2.0):
    """Random targets (new ones every 0.25 s): fingers over their range, wrists within 3 cm / 0.03 rad
    of their placement. Returns the worst joint-limit excess and the object's top speed near the support."""
    rng = np.random.default_rng(0)
    worst, top_speed = 0.0, 0.0
    idx = {side: [m.jnt_qposadr[m.joint(j).id] for j in scene.joints(side)] for side in rest}
    per_target = round(0.25 / m.opt.timestep)
    for _ in range(round(seconds / 0.25)):
        for side in rest:
            s = scene.hand.side(side)
            lo, hi = s.act_lower.copy(), s.act_upper.copy()
            lo[:6], hi[:6] = rest[side][:6] - 0.03, rest[side][:6] + 0.03
            d.ctrl[[m.actuator(a).id for a in scene.actuators(side)]] = rng.uniform(lo, hi)
        for _ in range(per_target):
            mujoco.mj_step(m, d)
            for side in rest:
                s, q = scene.hand.side(side), d.qpos[idx[side]]
                worst = max(worst, float(np.max(np.maximum(s.lower - q, q - s.upper))))
            if scene.has_object and d.body("object/bottom").xpos[2] > 0.9:  # not yet falling to the floor
                top_speed = max(top_speed, float(np.linalg.norm(d.joint("object/root").qvel[:3])))
    return worst, top_speed


@pytest.mark.parametrize("name", HANDS)
def test_two_hands_and_object_stay_stable(compose, stand_in, name):
    """2 s of random targets with the hands clear of the object: nothing diverges, the object rests."""
    scene = build_scene(hand_of(name), stand_in, sim_cfg(compose))
    m = scene.compile()
    d = mujoco.MjData(m)
    rest = place_hands(scene, m, d, spread=0.35)
    start = d.body("object/bottom").xpos.copy()
    worst, _ = _random_targets(scene, m, d, rest)
    assert np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all()
    assert worst < 0.05, f"{name}: a joint went {worst:.3f} past its limit"
    moved = np.linalg.norm(d.body("object/bottom").xpos - start)
    assert moved < 2e-3, f"{name}: the object moved {moved * 1000:.1f} mm off its rest on the support"


@pytest.mark.parametrize("name", HANDS)
def test_hands_touching_the_object_stay_stable(compose, stand_in, name):
    """Hands at the demonstrations' wrist placement, fingers flailing into the object: finite and sane
    (a finger may push the object off the support, but nothing launches it)."""
    scene = build_scene(hand_of(name), stand_in, sim_cfg(compose))
    m = scene.compile()
    d = mujoco.MjData(m)
    rest = place_hands(scene, m, d)
    worst, top_speed = _random_targets(scene, m, d, rest)
    assert np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all()
    assert worst < 0.05, f"{name}: a joint went {worst:.3f} past its limit"
    assert top_speed < 3.0, f"{name}: the object reached {top_speed:.1f} m/s"


def test_hand_gains_of_the_config_reach_the_actuators(compose):
    """`hand.gains.<group>` sets the servos of the training scene (the built MJCF's are the defaults), so an
    override changes the physics and not only the run's name."""
    from src.sim.world import compile_scene

    cfg = compose()
    hand = load_hand(cfg.hand)
    model, _ = compile_scene(hand, None, section(cfg, "sim"))
    mjcf = mujoco.MjModel.from_xml_path(str(hand.sides[0].mjcf))
    n = mjcf.nu
    np.testing.assert_array_equal(model.actuator_gainprm[:n, 0], mjcf.actuator_gainprm[:, 0])
    np.testing.assert_array_equal(model.actuator_biasprm[:n, :3], mjcf.actuator_biasprm[:, :3])
    np.testing.assert_array_equal(model.actuator_forcerange[:n], mjcf.actuator_forcerange)
    stiff = compose("hand.gains.finger.kp=1000", "hand.gains.finger.kv=7", "hand.gains.wrist_trans.force=55")
    model, _ = compile_scene(load_hand(stiff.hand), None, section(stiff, "sim"))
    groups = np.array(hand.sides[0].groups * 2)
    fingers, trans = groups == "finger", groups == "wrist_trans"
    assert (model.actuator_gainprm[fingers, 0] == 1000).all() and (
        model.actuator_biasprm[fingers, 1:3] == [-1000, -7]
    ).all()
    assert (model.actuator_forcerange[trans] == [-55, 55]).all()
    assert (model.actuator_gainprm[~fingers, 0] == np.tile(mjcf.actuator_gainprm[:, 0], 2)[~fingers]).all()
