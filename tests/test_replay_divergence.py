"""The retarget replay never caches exploded physics: a diverging replay fails the stage and names its frames."""

from __future__ import annotations

import numpy as np
import pytest
from fabricate import write_box_object

from src.app.config import section
from src.entry import compose
from src.errors import StageError
from src.retarget.replay import replay
from src.sim.handmodel import load_hand
from src.sim.world import compile_scene


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    # the hand models' own light joint dynamics (the reference's armature and damping keep even this stable)
    cfg = compose(["sim.scene.hand_armature=null", "sim.scene.hand_damping=null"])
    hand = load_hand(cfg.hand)
    model, layout = compile_scene(hand, write_box_object(tmp_path_factory.mktemp("obj") / "obj"), section(cfg, "sim"))
    return hand, model, layout


def clip(model, layout, hand, T=6):
    """(T, 2, J) joints at the model's rest pose, the hands 0.3 m to either side and 0.5 m up (apart from
    each other and the floor), and the object at rest on its support (T, 8)."""
    q0 = model.qpos0
    q = np.stack([q0[np.asarray(layout.qpos[i].cpu())] for i in range(2)])  # (2, J)
    for i, sm in enumerate(hand.sides):
        for name, v in zip(sm.wrist_trans, (-0.3 if i == 0 else 0.3, 0.0, 0.5), strict=True):
            q[i, sm.joints.index(name)] = v
    obj = q0[np.asarray(layout.obj_qpos.cpu())]
    return np.repeat(q[None], T, 0), np.repeat(obj[None], T, 0)


def test_a_stable_replay_returns_finite_joints(scene):
    hand, model, layout = scene
    q, obj = clip(model, layout, hand)
    out, _ = replay(hand, model, layout, q, obj, 5, "cpu")
    assert out.shape == q.shape and np.isfinite(out).all()


def test_a_diverging_replay_fails_and_names_the_frames(scene):
    hand, model, layout = scene
    q, obj = clip(model, layout, hand)
    q[2:4] += 1.5  # two frames whose targets are far from where the hands start
    model.opt.timestep = 10.0  # s: no integrator is stable here
    try:
        with pytest.raises(StageError, match=r"retarget replay diverged in \d+ of 6 frames \(.*2.*3"):
            replay(hand, model, layout, q, obj, 5, "cpu")
    finally:
        model.opt.timestep = 1 / 120
