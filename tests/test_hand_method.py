"""Every hand with every method that learns, through the real config and `make_env` as training builds it: two
worlds on the C MuJoCo backend, the method's curriculum applied as at epoch 0, reset, a few random actions. The
observations, rewards, reward terms and episode ends have the sizes the hand and the method say, and are finite.

The stage artifacts (demo, retarget, contacts of the default clip) are built once per hand for the session
(conftest's `stage_outputs`, shared with tests/test_retarget.py); each case then costs an environment build
and a few steps, about a second. All 30 cases take about 40 s on 2 cores; the fast lane runs the default hand's.
"""

from __future__ import annotations

import dataclasses

import pytest
import torch
from omegaconf import OmegaConf

from src.entry import CONF_DIR, group_options
from src.rl.env import REWARD_TERMS

B, STEPS = 2, 4
FAST_HAND = "allegro"  # the default hand runs in the fast lane; the others (each its own stage build) are slow
HANDS = [h if h == FAST_HAND else pytest.param(h, marks=pytest.mark.slow) for h in group_options("hand")]


def learns(method: str) -> bool:
    """`learn` of conf/method/<method>.yaml, or of the presets it extends (its defaults list)."""
    c = OmegaConf.load(CONF_DIR / "method" / f"{method}.yaml")  # a global-package preset: method.* and env.*
    if "learn" in c.get("method", {}):
        return bool(c.method.learn)
    parents = [d for d in c.get("defaults", []) if isinstance(d, str) and d != "_self_"]
    return bool(parents) and learns(parents[-1])


METHODS = [m for m in group_options("method") if learns(m)]
TERMS = (*REWARD_TERMS, "action", "force", "task_pos", "task_rot", "task_hinge", "err_pos", "err_rot", "err_hinge")


def test_the_methods_left_out_do_not_learn(compose):
    others = [m for m in group_options("method") if m not in METHODS]
    assert "kinematic" in others and {"ours", "ours_weld", "objdex", "task_aux", "maniptrans"} <= set(METHODS)
    for m in others:
        assert not compose(f"method={m}").method.learn, m


def expected_obs_dim(hand, parts: int) -> int:
    """The observation's size from the hand model alone (src/rl/observations.py's table)."""
    n = 0
    for sm in hand.sides:
        A, J, Kp = sm.num_actions, len(sm.joints), len(sm.keypoint_sites)
        n += A + 2 * J + 3 * Kp + 3 + 4  # target error, joints, joint velocities, keypoints, wrist
        n += parts * Kp + parts * len(sm.collision_bodies)  # every keypoint's distances, contact forces
    return n + 12 + 7 + 7 + 1  # object pose, error to the next frame, velocity; phase


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("hand", HANDS)
def test_every_hand_steps_every_learning_method(hand, method, compose, stage_outputs):
    from src.app.config import plain, section
    from src.app.env import make_env
    from src.app.store import Store
    from src.app.training import apply_curriculum
    from src.rl.curriculum import make_curriculum
    from src.rl.torchrl_env import TorchRLEnv
    from src.sim.handmodel import load_hand

    cfg = compose(f"hand={hand}", f"method={method}", f"paths.outputs={stage_outputs}", "sim=cpu", "device=cpu")
    assert cfg.method.learn
    env = make_env(Store(cfg), B)
    g = torch.Generator().manual_seed(0)
    apply_curriculum(make_curriculum(section(cfg, "method").curriculum, int(cfg.rl.max_epochs), env.T - 1), env, 0, g)

    e = plain(cfg.env)
    hand_model = load_hand(cfg.hand)
    parts = env.task.probe_points.shape[0]
    assert env.act_dim == 2 * hand_model.sides[0].num_actions
    assert env.obs_dim == expected_obs_dim(hand_model, parts), (env.obs_dim, expected_obs_dim(hand_model, parts))
    w = e["rewards"]["weights"]
    assert dataclasses.asdict(env.rewards.weights) == w and env.controller == e["virtual_controller"]["kind"]
    if method == "objdex":  # the method's own weights (conf/method/objdex.yaml) reach the environment
        assert w["imitation"] == w["bc"] == w["contact"] == 0.0 and env.rewards.task_betas == (1.0, 20.0, 5.0)

    t = e["terminations"]
    ends = {"drop", "unstable"} | ({"early"} if t["early_task"] > 0 else set())
    limits = any(t[k] > 0 for k in ("max_keypoint_error", "max_object_error", "max_object_rotation"))
    if limits or env.conditions.limits is not None:  # configured, or set by the curriculum (maniptrans)
        ends.add("limits")

    env.reset(torch.ones(B, dtype=torch.bool))
    obs = env.observe()
    assert obs.shape == (B, env.obs_dim) and torch.isfinite(obs).all()
    for _ in range(STEPS):
        obs, reward, done, info = env.step(torch.rand(B, env.act_dim, generator=g) * 2 - 1)
        assert obs.shape == (B, env.obs_dim) and torch.isfinite(obs).all()
        assert reward.shape == (B,) and torch.isfinite(reward).all()
        assert done.shape == (B,) and done.dtype == torch.bool
        assert not info["unstable"].any() and not info["nonfinite"].any()
        for k in TERMS:
            assert info[k].shape == (B,) and torch.isfinite(info[k]).all(), k
        assert {k[len("end_") :] for k in info if k.startswith("end_")} == ends
        # the reward is the method's weighted terms, the penalties subtracted
        want = sum(w.get(k, 0.0) * info[k] for k in REWARD_TERMS) - w.get("action", 0.0) * info["action"]
        torch.testing.assert_close(reward, want - w.get("force", 0.0) * info["force"])

    td = TorchRLEnv(env).rollout(STEPS, break_when_any_done=False)  # random actions from the action spec
    assert td["next", "observation"].shape == (B, STEPS, env.obs_dim)
    assert torch.isfinite(td["next", "observation"]).all() and torch.isfinite(td["next", "reward"]).all()
    for key in ("done", "terminated", "truncated"):
        flag = td["next", key]
        assert flag.shape == (B, STEPS, 1) and flag.dtype == torch.bool, key
    assert torch.equal(td["next", "done"], td["next", "terminated"] | td["next", "truncated"])
