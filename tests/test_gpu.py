"""On a CUDA machine only (skipped elsewhere): the update replayed from CUDA graphs equals the eager update,
and it waits for the GPU once, for its statistics. CI has no GPU; the GPU machine runs these."""

from __future__ import annotations

import dataclasses
import warnings
from types import SimpleNamespace

import pytest
import torch

from src.app.env import ppo_config
from src.rl.ppo import PPO
from src.rl.rollout import make_buffer

pytestmark = pytest.mark.skipif(not torch.cuda.is_available(), reason="needs a CUDA device")


def filled_buffer(n: int, horizon: int, obs_dim: int, act_dim: int, device: torch.device):
    buf = make_buffer(SimpleNamespace(num_envs=n, obs_dim=obs_dim, act_dim=act_dim, device=device), horizon)
    g = torch.Generator(device=device).manual_seed(0)
    for key in ("observation", "action", "action_log_prob", "state_value", ("next", "reward")):
        buf[key] = torch.randn(buf[key].shape, generator=g, device=device)
    buf["next", "done"] = torch.rand(buf["next", "done"].shape, generator=g, device=device) < 0.05
    buf["next", "terminated"] = buf["next", "done"]
    return buf, torch.randn(n, obs_dim, generator=g, device=device)


@pytest.fixture
def learners(compose):
    cfg = dataclasses.replace(ppo_config(compose()), hidden=(64, 32), epochs=3, minibatches=4)
    dev = torch.device("cuda")
    torch.manual_seed(0)
    eager = PPO(10, 3, 64, cfg, dev)
    captured = PPO(10, 3, 64, cfg, dev, capture=True)
    captured.load_state_dict(eager.state_dict())
    return eager, captured


def test_the_captured_update_equals_the_eager_one(learners):
    eager, captured = learners
    buf, nxt = filled_buffer(64, 8, 10, 3, torch.device("cuda"))
    for _ in range(3):  # recorded on the first, replayed after
        a, b = eager.update(buf, nxt), captured.update(buf, nxt)
        assert a.keys() == b.keys() and all(a[k] == pytest.approx(b[k], rel=1e-4, abs=1e-6) for k in a)
    for p, q in zip(eager.params, captured.params, strict=True):
        torch.testing.assert_close(p, q, rtol=1e-5, atol=1e-6)
    assert captured.graphs is not None and len(captured.graphs.graphs) == 4


def test_the_captured_update_waits_once(learners):
    _, captured = learners
    buf, nxt = filled_buffer(64, 8, 10, 3, torch.device("cuda"))
    captured.update(buf, nxt)
    torch.cuda.synchronize()
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        torch.cuda.set_sync_debug_mode("warn")
        try:
            captured.update(buf, nxt)
        finally:
            torch.cuda.set_sync_debug_mode("default")
    assert sum("synchroniz" in str(w.message) for w in seen) == 1
