"""The six committed hand models: structure, stability under random targets, FK against the URDFs, show.

The FK and rebuild tests need the vendor URDFs (DEXMACHINA_HANDS_SRC, or ../shared/hands next to the
repository) and are skipped with a reason when they are absent; everything else runs on the committed MJCF.
"""

from __future__ import annotations

import logging
import os
from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import ROOT, last_line
from omegaconf import OmegaConf

from src.sim.handmodel import load_hand

HANDS = ("allegro", "schunk", "inspire", "xhand", "ability", "dexrobot")
# (dof, actions, mimic, K) per side: HANDS.md and section 3 of the reference facts.
EXPECTED = {
    "allegro": (22, 22, 0, 21),
    "schunk": (26, 15, 11, 23),
    "inspire": (18, 12, 6, 13),
    "xhand": (18, 18, 0, 13),
    "ability": (16, 12, 4, 12),
    "dexrobot": (26, 26, 0, 31),
}
LIMIT_TOL = 0.05  # rad or m: MuJoCo's joint limits are soft constraints
TIP_TOL = 2e-3  # m: fingertips vs the FK of the final target, after a 4 s hold
FK_TOL = 1e-3  # m: MJCF sites vs pytorch-kinematics on the URDF


def hand_cfg(name: str):
    return OmegaConf.load(ROOT / "conf" / "hand" / f"{name}.yaml")


def hands_src() -> Path | None:
    env = os.environ.get("DEXMACHINA_HANDS_SRC")
    for p in ([Path(env)] if env else []) + [ROOT.parent / "shared" / "hands"]:
        if (p / "allegro").is_dir():
            return p
    return None


needs_src = pytest.mark.skipif(
    hands_src() is None, reason="vendor URDFs absent (set DEXMACHINA_HANDS_SRC or put them in ../shared/hands)"
)


@pytest.mark.parametrize("name", HANDS)
def test_model_structure(name):
    hand = load_hand(hand_cfg(name))
    dof, actions, mimic, K = EXPECTED[name]
    for s in hand.sides:
        text = s.mjcf.read_text()
        assert text.startswith("<!--") and "python -m src.sim.hands build" in text.split("-->")[0]
        assert len(text.encode()) < 200_000
        m = mujoco.MjModel.from_xml_path(str(s.mjcf))
        assert (s.dof, s.num_actions, len(s.mimic), len(s.collision_bodies)) == (dof, actions, mimic, K)
        assert (m.nq, m.nu, m.neq, m.nmesh) == (dof, actions, mimic, 0)  # primitives only
        assert s.joints[:6] == (*s.wrist_trans, *s.wrist_rot) and s.actuated[:6] == s.joints[:6]
        assert f'<mujoco model="{name}_{s.side}">' in text
        col = m.geom_contype > 0
        assert set(m.geom_contype[col]) == {2} and set(m.geom_conaffinity[col]) == {1}
        assert set(m.geom_group[col]) == {3} and set(m.geom_group[~col]) == {2}
        assert not m.geom_conaffinity[~col].any()
        # Every collision body has geometry; every mimic child is coupled and has no actuator.
        assert set(m.geom_bodyid[col]) == {m.body(b).id for b in s.collision_bodies}
        assert not {f"{c}_act" for c in s.mimic} & set(s.actuators)
        assert (m.body_gravcomp[1:] == 1.0).all()


@pytest.mark.parametrize("name", HANDS)
def test_gains_and_couplings_match_the_yaml(name):
    """A stale MJCF (yaml changed, not rebuilt) is caught here."""
    cfg = hand_cfg(name)
    hand = load_hand(cfg)
    for s in hand.sides:
        m = mujoco.MjModel.from_xml_path(str(s.mjcf))
        for a, group in zip(s.actuators, s.groups, strict=True):
            g = hand.gains[group]
            act = m.actuator(a)
            assert act.gainprm[0] == pytest.approx(g.kp) and act.biasprm[2] == pytest.approx(-g.kv)
            assert act.forcerange == pytest.approx([-g.force, g.force])
        for child, (parent, mult, off) in s.mimic.items():
            eq = m.equality(f"{child}_mimic")
            assert m.joint(int(eq.obj1id[0])).name == child and m.joint(int(eq.obj2id[0])).name == parent
            assert eq.data[:2] == pytest.approx([off, mult])


def test_expand_mimic_numpy_and_torch():
    import torch

    s = load_hand(hand_cfg("schunk")).left
    q = np.random.default_rng(0).uniform(s.act_lower, s.act_upper, size=(4, 3, s.num_actions))  # (4, 3, A)
    full = s.expand_mimic(q)
    assert full.shape == (4, 3, s.dof)
    np.testing.assert_allclose(full[..., s.actuated_idx], q)
    child, (parent, mult, off) = next(iter(s.mimic.items()))
    np.testing.assert_allclose(full[..., s.joints.index(child)], q[..., s.actuated.index(parent)] * mult + off)
    t = s.expand_mimic(torch.tensor(q, dtype=torch.float32))
    assert isinstance(t, torch.Tensor) and t.dtype == torch.float32
    np.testing.assert_allclose(t.numpy(), full, rtol=1e-6, atol=1e-6)


def _run_random_targets(s, rng: np.random.Generator) -> tuple[bool, float, float]:
    """2 s of random targets (new ones every 0.25 s), then a 4 s hold of the last; returns
    (finite, worst limit excess, worst tip error against the FK of the held target)."""
    m = mujoco.MjModel.from_xml_path(str(s.mjcf))
    d = mujoco.MjData(m)
    d.qpos[:] = s.rest_qpos
    d.ctrl[:] = s.rest_act
    lo, hi = s.act_lower.copy(), s.act_upper.copy()
    # The wrist ranges are +-5 m / +-6.2 rad; targets stay within the reach an episode uses around its start.
    lo[:3], hi[:3], lo[3:6], hi[3:6] = -0.1, 0.1, -0.5, 0.5
    excess, per_target = 0.0, round(0.25 / m.opt.timestep)
    for _ in range(8):
        d.ctrl[:] = rng.uniform(lo, hi)
        for _ in range(per_target):
            mujoco.mj_step(m, d)
            excess = max(excess, float(np.max(np.maximum(s.lower - d.qpos, d.qpos - s.upper))))
    # The hold is long because some reference wrist gains are underdamped (Schunk: kv 8 on 2.5 kg).
    while d.time < 6.0 - 1e-9:
        mujoco.mj_step(m, d)
    if not np.isfinite(d.qpos).all():
        return False, excess, np.inf
    target = mujoco.MjData(m)
    target.qpos[:] = s.expand_mimic(d.ctrl)
    mujoco.mj_kinematics(m, target)
    err = max(np.linalg.norm(d.site(t).xpos - target.site(t).xpos) for t in s.tip_sites)
    return True, excess, float(err)


@pytest.mark.parametrize("name", HANDS)
def test_stable_under_random_targets(name):
    hand = load_hand(hand_cfg(name))
    for k, s in enumerate(hand.sides):
        finite, excess, tip_err = _run_random_targets(s, np.random.default_rng(k))
        assert finite, f"{name} {s.side}: NaN"
        assert excess < LIMIT_TOL, f"{name} {s.side}: a joint went {excess:.3f} past its limit"
        assert tip_err < TIP_TOL, f"{name} {s.side}: fingertip {tip_err * 1000:.2f} mm from its target"


def test_full_gravity_compensation_holds_the_hands_still():
    """Why gravcomp is 1.0: at 0.8 (the reference's value) a floating hand sags by millimetres."""
    s = load_hand(hand_cfg("schunk")).left  # the heaviest hand (2.5 kg)
    drift = {}
    for gc in (1.0, 0.8):
        spec = mujoco.MjSpec.from_file(str(s.mjcf))
        for b in spec.bodies:
            b.gravcomp = gc
        m = spec.compile()
        d = mujoco.MjData(m)
        d.qpos[:], d.ctrl[:] = s.rest_qpos, s.rest_act
        mujoco.mj_forward(m, d)
        start = d.site("wrist_site").xpos.copy()
        while d.time < 1.0:
            mujoco.mj_step(m, d)
        drift[gc] = float(np.linalg.norm(d.site("wrist_site").xpos - start))
    assert drift[1.0] < 1e-4 and drift[0.8] > 5e-3, drift


@needs_src
@pytest.mark.parametrize("name", HANDS)
def test_fk_matches_urdf(name, monkeypatch):
    import pytorch_kinematics as pk
    import torch

    from src.sim.assets.build import urdf_path

    logging.getLogger("pytorch_kinematics").setLevel(logging.ERROR)
    cfg = hand_cfg(name)
    monkeypatch.setenv("DEXMACHINA_HANDS_SRC", str(hands_src()))
    hand = load_hand(cfg)
    rng = np.random.default_rng(0)
    for s in hand.sides:
        chain = pk.build_chain_from_urdf(urdf_path(cfg, s.side).read_bytes()).to(dtype=torch.float64)
        names = chain.get_joint_parameter_names()
        lo, hi = s.act_lower.copy(), s.act_upper.copy()
        lo[:3], hi[:3], lo[3:6], hi[3:6] = -0.5, 0.5, -np.pi, np.pi
        q = s.expand_mimic(rng.uniform(lo, hi, size=(6, s.num_actions)))  # (6, J), mimic applied
        th = torch.tensor(q[:, [s.joints.index(n) for n in names]])
        fk = chain.forward_kinematics(th)
        m = mujoco.MjModel.from_xml_path(str(s.mjcf))
        d = mujoco.MjData(m)
        worst = 0.0
        for i in range(len(q)):
            d.qpos[:] = q[i]
            mujoco.mj_kinematics(m, d)
            for link in s.keypoint_links:  # the tips and every collision link
                ref = fk[link].get_matrix()[i, :3, 3].numpy()
                worst = max(worst, float(np.linalg.norm(d.site(f"{link}_site").xpos - ref)))
        assert worst < FK_TOL, f"{name} {s.side}: keypoint {worst * 1000:.3f} mm off the URDF FK"


@needs_src
def test_committed_mjcf_is_what_the_converter_makes(tmp_path, monkeypatch):
    """Rebuilding a hand from its URDF reproduces the committed file byte for byte; for every hand the
    header's URDF hash is the current source's."""
    from src.sim.assets.build import build_side, load_robot

    monkeypatch.setenv("DEXMACHINA_HANDS_SRC", str(hands_src()))
    cfg = hand_cfg("allegro")
    for side in ("left", "right"):
        new = build_side(cfg, side, out_root=tmp_path)
        assert new.read_text() == (ROOT / cfg[side].mjcf).read_text()
    for name in HANDS:
        cfg = hand_cfg(name)
        for side in ("left", "right"):
            sha = load_robot(cfg, side).sha256()[:16]
            assert f"sha256 {sha}" in (ROOT / cfg[side].mjcf).read_text(), f"{name} {side}: rebuild it"


def test_show_prints_numbers_and_writes_png(tmp_path, entry):
    r = entry("src.sim.hands", "show", "hand=inspire", f"paths.outputs={tmp_path}")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.strip().splitlines()
    assert lines[0].startswith("hand=inspire side=left dof=18 actions=12 mimic=6 K=13 geoms=13 mass=")
    assert lines[1].startswith("hand=inspire side=right dof=18 actions=12 mimic=6 K=13 geoms=")
    png = Path(last_line(r.stdout))
    assert png == tmp_path / "figures" / "hand-inspire.png" and png.stat().st_size > 10_000


def test_show_falls_back_to_matplotlib_without_opengl(tmp_path, monkeypatch):
    from src.sim.assets import show

    def no_gl(*a, **k):
        raise RuntimeError("no OpenGL here")

    monkeypatch.setattr(show, "_render_gl", no_gl)
    lines, png = show.show_hand(load_hand(hand_cfg("ability")), tmp_path / "ability.png")
    assert len(lines) == 2 and png.stat().st_size > 10_000


def test_unknown_verb_and_hand_are_one_line(entry):
    r = entry("src.sim.hands", "paint", "hand=allegro")
    assert r.returncode == 2 and "build, show, add" in r.stderr
    r = entry("src.sim.hands", "show", "hand=shadow")
    assert r.returncode == 2 and r.stderr.strip().count("\n") == 0 and "valid: ability, allegro" in r.stderr
