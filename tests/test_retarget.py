"""Retargeting: FK against MuJoCo, Jacobians, mimic handling, batched vs per-frame optimum, wrist start,
and the whole stage (replay, contacts) on the synthetic clips of all six hands, with real MuJoCo and
pytorch-kinematics."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest
import scipy.optimize
import torch
from omegaconf import OmegaConf

from src.retarget import wrist as W
from src.retarget.fk import HandKinematics, build_chain
from src.retarget.kinematic import SideProblem, initial_guess
from src.retarget.settings import JointGroups, RetargetSettings
from src.retarget.solver import levenberg_marquardt
from src.sim.handmodel import REPO, load_hand

HANDS = ("allegro", "schunk", "inspire", "xhand", "ability", "dexrobot")


def configured(**changes) -> RetargetSettings:
    """The `retarget` settings of the composed config (conf/config.yaml), with `changes`."""
    from src.app.config import section
    from src.entry import compose

    return dataclasses.replace(section(compose([]), "retarget"), **changes)


def hand_of(name: str):
    return load_hand(OmegaConf.load(REPO / "conf" / "hand" / f"{name}.yaml"))


def random_act(sm, rng, n=1) -> np.ndarray:
    lo, hi = np.clip(sm.act_lower, -1.0, 1.0), np.clip(sm.act_upper, -1.0, 1.0)
    return rng.uniform(lo, hi, (n, sm.num_actions))


@pytest.mark.parametrize("name", HANDS)
def test_pk_fk_agrees_with_mujoco(name):
    rng = np.random.default_rng(0)
    for sm in hand_of(name).sides:
        m = mujoco.MjModel.from_xml_path(str(sm.mjcf))
        d = mujoco.MjData(m)
        chain = build_chain(sm, None)  # every site kept
        q = sm.expand_mimic(random_act(sm, rng)[0])
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        T = chain.forward_kinematics_tensor(torch.as_tensor(q)[None])[:, 0]
        for i in range(m.nsite):
            np.testing.assert_allclose(T[chain.frame_to_idx[m.site(i).name], :3, 3], d.site_xpos[i], atol=1e-5)
        for b in range(1, m.nbody):
            np.testing.assert_allclose(T[chain.frame_to_idx[m.body(b).name], :3, 3], d.xpos[b], atol=1e-5)


def test_jacobian_with_mimic_matches_finite_differences():
    sm = hand_of("schunk").right  # 11 mimic couplings
    kin = HandKinematics(sm, (sm.retarget.origin_link, *sm.retarget.target_links))
    x = torch.as_tensor(random_act(sm, np.random.default_rng(1), 3))
    _, J = kin.positions_and_jacobian(sm.expand_mimic(x))
    eps, num = 1e-6, torch.zeros_like(J)
    for a in range(sm.num_actions):
        dx = torch.zeros_like(x)
        dx[:, a] = eps
        num[..., a] = (kin.positions(sm.expand_mimic(x + dx)) - kin.positions(sm.expand_mimic(x - dx))) / (2 * eps)
    torch.testing.assert_close(J, num, atol=1e-6, rtol=1e-5)


def _robot_demo(sm, scaling: float, x_true: np.ndarray) -> np.ndarray:
    """Human joints (T, 21, 3) whose scaled wrist-to-joint vectors a robot configuration reaches exactly."""
    kin = HandKinematics(sm, (sm.retarget.origin_link, *sm.retarget.target_links))
    p = kin.positions(sm.expand_mimic(torch.as_tensor(x_true))).numpy()  # (T, F, 3)
    joints = np.zeros((len(x_true), 21, 3))
    joints[:, 0] = p[:, 0]
    joints[:, list(sm.retarget.human_idx)] = p[:, :1] + (p[:, 1:] - p[:, :1]) / scaling
    return joints


@pytest.mark.parametrize("name", ["inspire", "ability"])
def test_mimic_hand_reaches_reachable_targets_and_keeps_couplings(name):
    hand = hand_of(name)
    sm = hand.right
    rng = np.random.default_rng(2)
    x_true = np.tile(sm.rest_act, (6, 1))
    fin = np.array([g == "finger" for g in sm.groups])
    lo, hi = sm.act_lower[fin], sm.act_upper[fin]
    x_true[:, fin] = lo + (hi - lo) * rng.uniform(0.2, 0.8, (6, fin.sum()))
    joints = _robot_demo(sm, hand.retarget.scaling, x_true)
    base = configured()
    weights = dataclasses.replace(base.position_weights, wrist=0.0, tips=0.0)
    s = configured(position_weights=weights, iterations=60, tol=1e-12, prior=JointGroups(0.0, 0.0, 0.0))
    prob = SideProblem.build(sm, joints, hand.retarget.scaling, s)
    x0 = x_true.copy()
    x0[:, fin] = 0.5 * (lo + hi)  # fingers start mid-range, the wrist where it was
    zero = torch.zeros(sm.num_actions, dtype=torch.float64)
    res = levenberg_marquardt(
        prob.evaluate,
        torch.as_tensor(x0),
        torch.as_tensor(sm.act_lower),
        torch.as_tensor(sm.act_upper),
        zero,
        zero,
        s.lm,
    )
    q_t = prob.expand(res.x)
    assert prob.tip_errors(q_t).max() < 1e-3
    r = type("R", (), {"qpos": q_t.numpy()})
    q = r.qpos
    parent = q[:, sm.actuated_idx][:, sm.mimic_parent_idx]
    np.testing.assert_allclose(q[:, sm.mimic_idx], parent * sm.mimic_mult + sm.mimic_offset, atol=1e-12)
    assert np.all(q >= sm.lower - 1e-9) and np.all(q <= sm.upper + 1e-9)


@pytest.mark.slow  # 200 LM steps against four L-BFGS-B solves to 1e-15: about 30 s
def test_batched_optimum_equals_per_frame_solve(tmp_path):
    """smoothness 0: the batched LM and an independent per-frame L-BFGS-B (autograd through pk FK) agree."""
    from fabricate import grasp_demo, write_box_object

    from src.artifacts import load

    demo = load(grasp_demo(tmp_path / "d.npz", write_box_object(tmp_path / "o").parent, T=20), "demo")
    hand = hand_of("xhand")
    sm = hand.left
    frames = [0, 7, 13, 19]
    joints, wq = demo["left/joints"][frames], demo["left/wrist_quat"][frames]
    s = configured(smooth=JointGroups(0.0, 0.0, 0.0), iterations=200, tol=1e-12)
    prob = SideProblem.build(sm, joints, hand.retarget.scaling, s)
    x0, _ = initial_guess(prob, joints, wq)
    lo, hi = torch.as_tensor(sm.act_lower), torch.as_tensor(sm.act_upper)
    w0 = torch.zeros(sm.num_actions, dtype=torch.float64)
    prior = prob.group_weights(s.prior)
    batched = levenberg_marquardt(prob.evaluate, x0, lo, hi, w0, prior, s.lm)
    c_batched = prob.evaluate(batched.x)[0] + 0.5 * (prior * (batched.x - x0) ** 2).sum(-1)

    chain = prob.kin.chain
    fidx = prob.kin.frame_idx
    for i, _ in enumerate(frames):
        one = SideProblem.build(sm, joints[i : i + 1], hand.retarget.scaling, s)

        def f(xn, one=one, i=i):
            x = torch.as_tensor(xn, dtype=torch.float64)[None].requires_grad_(True)
            p = chain.forward_kinematics_tensor(sm.expand_mimic(x), analytical_grad=False)[fidx, :, :3, 3].transpose(
                0, 1
            )
            e_v = ((p[:, 1:] - p[:, :1]) - one.vec_target).norm(dim=-1)
            e_p = (p - one.pos_target).norm(dim=-1)
            hub = lambda e: torch.where(e < s.huber_delta, 0.5 * e**2 / s.huber_delta, e - 0.5 * s.huber_delta)  # noqa: E731
            c = s.vector_weight * hub(e_v).mean() + (one.pos_weight * hub(e_p)).mean()
            c = c + 0.5 * (prior * (x[0] - x0[i]) ** 2).sum()
            (g,) = torch.autograd.grad(c, x)
            return float(c.detach()), g[0].numpy()

        bounds = list(zip(sm.act_lower, sm.act_upper, strict=True))
        ref = scipy.optimize.minimize(
            f,
            x0[i].numpy(),
            jac=True,
            method="L-BFGS-B",
            bounds=bounds,
            options={"maxiter": 3000, "ftol": 1e-15, "gtol": 1e-10},
        )
        # Gauss-Newton on the Huber loss converges linearly in its tail: the same optimum within 2 % of the cost
        assert abs(ref.fun - float(c_batched[i])) <= 2e-2 * ref.fun + 1e-7, (i, ref.fun, float(c_batched[i]))
        tips_ref = prob.kin.positions(sm.expand_mimic(torch.as_tensor(ref.x)[None]))
        tips_b = prob.kin.positions(sm.expand_mimic(batched.x[i : i + 1]))
        assert (tips_ref - tips_b).norm(dim=-1).max() < 3e-3


def test_wrist_hinge_angles_rebuild_the_rotation():
    sm = hand_of("allegro").right
    kin = HandKinematics(sm, (sm.retarget.origin_link,))
    R_des = W.Rotation.random(50, random_state=3).as_matrix()
    x = np.tile(sm.rest_act, (50, 1))
    act = {n: i for i, n in enumerate(sm.actuated)}
    axes = kin.chain.axes.numpy()[[sm.joints.index(n) for n in sm.wrist_rot]]
    x[:, [act[n] for n in sm.wrist_rot]] = W.hinge_angles(R_des, axes)
    R = kin.frame_pose(sm.expand_mimic(torch.as_tensor(x)), sm.retarget.origin_link)[:, :3, :3].numpy()
    R0 = kin.frame_pose(sm.expand_mimic(torch.as_tensor(np.tile(sm.rest_act, (1, 1)))), sm.retarget.origin_link)
    np.testing.assert_allclose(R, R_des @ R0[0, :3, :3].numpy(), atol=1e-9)


# Bounds on the synthetic clip lidbox-0-100 (measured: docs/retarget.md). The fingertip bound is loose where
# the demonstration's open human hand, scaled by the hand's reference factor, is longer than the robot
# fingers can reach (Allegro 1.7, DexRobot): the reference solver (dex-retargeting) lands within 1 mm of ours.
TIP_BOUND_MM = {"allegro": 60, "schunk": 35, "inspire": 30, "xhand": 35, "ability": 30, "dexrobot": 70}
PENETRATION_AFTER_MM = 20.0


@pytest.fixture(scope="module")
def synthetic_cfg(stage_outputs):
    from hydra import compose, initialize_config_dir

    from src.entry import CONF_DIR

    out = stage_outputs  # shared with tests/test_hand_method.py: each hand's stages run once per session

    def make(hand: str):
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            return compose(
                config_name="config",
                overrides=[f"hand={hand}", "clip=lidbox-0-100", f"paths.outputs={out}", "sim=cpu", "device=cpu"],
            )

    return make


@pytest.mark.slow
@pytest.mark.parametrize("name", HANDS)
def test_stage_on_synthetic_clip(name, synthetic_cfg):
    from src.app.store import Store

    cfg = synthetic_cfg(name)
    store = Store(cfg)
    ret, con = store.retarget(), store.contacts()
    assert Store(cfg).retarget().path == ret.path  # current: reused, same path
    hand = load_hand(cfg.hand)
    T = ret["left/qpos"].shape[0]
    for sm in hand.sides:
        m = ret.meta["metrics"][sm.side]
        assert m["tip_error_mm"]["mean"] < TIP_BOUND_MM[name], m["tip_error_mm"]
        assert m["penetration_after_mm"]["max"] < PENETRATION_AFTER_MM, m["penetration_after_mm"]
        assert m["penetration_after_mm"]["mean"] <= m["penetration_before_mm"]["mean"] + 1e-6
        q = ret[f"{sm.side}/qpos_kin"]
        if len(sm.mimic_idx):
            parent = q[:, sm.actuated_idx][:, sm.mimic_parent_idx]
            np.testing.assert_allclose(q[:, sm.mimic_idx], parent * sm.mimic_mult + sm.mimic_offset, atol=1e-5)
        K = len(sm.collision_bodies)
        assert con[f"{sm.side}/pos"].shape == (T, 2, K, 3) and con[f"{sm.side}/valid"].shape == (T, 2, K)
        assert ret[f"{sm.side}/keypoints"].shape == (T, len(sm.keypoint_sites), 3)
        assert ret[f"{sm.side}/link_pos"].shape == (T, K, 3)
        # where the human hand touches the object, some (part, link) pair is valid
        touching = np.asarray(con.meta["counts"][sm.side]["frames_with_contact_per_part"]).sum()
        assert touching > 0 and con[f"{sm.side}/valid"].any(axis=(1, 2)).sum() > 0


def test_stiffer_wrists_scale_only_the_wrist_servos_of_a_copy(compose):
    from src.app.config import section
    from src.retarget.replay import stiffer_wrists
    from src.sim.handmodel import load_hand
    from src.sim.world import compile_scene

    cfg = compose()
    hand = load_hand(cfg.hand)
    model, layout = compile_scene(hand, None, section(cfg, "sim"))
    before = model.actuator_gainprm[:, 0].copy(), model.actuator_biasprm[:, :3].copy()
    stiff = stiffer_wrists(model, layout, hand, 10.0)
    np.testing.assert_array_equal(model.actuator_gainprm[:, 0], before[0])  # the scene's model is untouched
    for i, sm in enumerate(hand.sides):
        for j, group in enumerate(sm.groups):
            a = int(layout.ctrl[i, j])
            k = 10.0 if group != "finger" else 1.0
            assert stiff.actuator_gainprm[a, 0] == pytest.approx(k * before[0][a])
            np.testing.assert_allclose(stiff.actuator_biasprm[a, 1:3], k * before[1][a, 1:3])
