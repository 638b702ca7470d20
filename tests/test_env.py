"""The batched environment on the CPU backend: virtual controllers, resets, NaN handling, warp agreement."""

from __future__ import annotations

import math

import pytest
import torch
from fabricate import SUPPORT_TOP, demo_artifact, empty_contacts, rest_retarget, write_box_object

from src import artifacts
from src.rl.actions import ActionMap
from src.rl.curriculum import Gains
from src.rl.env import BimanualEnv, RewardConfig, TerminationConfig, compile_scene, first_frame_qpos
from src.rl.task import TaskData
from src.sim.backends import make_backend
from src.sim.handmodel import load_hand

T = 60
WEIGHTS = {"task": 1.0, "imitation": 0.3, "bc": 0.3, "contact": 3.0, "action": 0.01, "force": 0.1}


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    from hydra import compose, initialize_config_dir

    from src.entry import CONF_DIR

    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose(config_name="config")
    tmp = tmp_path_factory.mktemp("env")
    hand = load_hand(cfg.hand)
    obj = write_box_object(tmp / "obj")
    model, layout = compile_scene(hand, obj, cfg.sim)
    return {"cfg": cfg, "hand": hand, "obj": obj, "model": model, "layout": layout, "tmp": tmp}


def load_clip(world, **traj):
    """The fixture demo (with the trajectory options `traj`) and the hands' rest retarget, loaded."""
    tmp, hand, model = world["tmp"], world["hand"], world["model"]
    name = "-".join(f"{k}{v}" for k, v in sorted(traj.items())) or "default"
    demo = artifacts.load(demo_artifact(tmp / f"demo-{name}.npz", world["obj"].parent, T, **traj), "demo")
    ret = artifacts.load(rest_retarget(tmp / "ret.npz", hand, model, T), "retarget")
    return demo, ret


def make_env(world, B=8, backend="cpu", **traj):
    hand, model = world["hand"], world["model"]
    demo, ret = load_clip(world, **traj)
    con = artifacts.load(empty_contacts(world["tmp"] / "con.npz", hand, T), "contacts")
    be = make_backend(model, B, backend, substeps=2)
    task = TaskData.from_artifacts(demo, ret, con, hand, 1 / 60, be.device)
    actions = ActionMap.build(hand, task.q_ref_act, "hybrid", 0.1, 1.0, (0.2, 0.5))
    return BimanualEnv(be, world["layout"], hand, task, actions, RewardConfig(WEIGHTS), TerminationConfig())


def test_warp_worlds_start_in_the_first_frame(world):
    # MuJoCo Warp's graph capture steps every world once before any reset: from `qpos_init`, the episodes'
    # first frame, not from the zero pose, where the hands sit in the floor. With a pool of 8 contacts per
    # world that step overflows from the zero pose and not from the first frame.
    model, layout = world["model"], world["layout"]
    q0 = first_frame_qpos(model, layout, *load_clip(world))  # (nq,)
    ref = model.qpos0.copy()
    env = make_env(world, B=2)
    assert torch.allclose(env._init_qpos[0].cpu().double(), torch.as_tensor(q0), atol=1e-6)
    small = {"nconmax": 8, "graph": False}  # no graph: the state is still the one given
    b = make_backend(model, 2, "warp", qpos_init=q0, **small)
    assert torch.allclose(b.qpos.cpu().double(), torch.as_tensor(q0).expand(2, -1), atol=1e-5)
    b.step()
    assert not b.unstable().any()
    zero = make_backend(model, 2, "warp", **small)
    zero.step()
    assert zero.unstable().all()
    assert (model.qpos0 == ref).all()  # hinge and slide joints measure from qpos0: it must stay as compiled


def gains(B, kp):
    return Gains(torch.full((B, 7), kp), torch.full((B, 7), 2 * math.sqrt(kp)), torch.full((B, 1), kp / 400.0))


def test_high_gains_track_the_demo(world):
    env = make_env(world)
    env.set_gains(gains(env.num_envs, 400.0))
    task = []
    for _ in range(T - 1):
        _, reward, done, info = env.step(torch.zeros(env.num_envs, env.act_dim))
        task.append(info["task"])
    task = torch.stack(task)
    assert task.mean() > 0.9 and task.min() > 0.85
    assert done.all() and not info["failed"].any()  # the clip ended, nothing failed


def test_zero_gains_object_falls(world):
    env = make_env(world, lift=0.0, start_z=SUPPORT_TOP + 0.04 + 0.10)  # demo holds it 10 cm up
    env.set_gains(gains(env.num_envs, 0.0))
    z0 = env.read().obj[:, 2].clone()
    for _ in range(30):
        env.step(torch.zeros(env.num_envs, env.act_dim))
    dz = z0 - env.read().obj[:, 2]
    assert (dz > 0.08).all(), dz  # fell onto the support
    env.set_gains(gains(env.num_envs, 400.0))
    env.reset(torch.ones(env.num_envs, dtype=torch.bool))
    for _ in range(30):
        env.step(torch.zeros(env.num_envs, env.act_dim))
    assert ((env.read().obj[:, 2] - z0).abs() < 0.01).all()  # held in the air


def test_error_terminations_end_a_straying_episode(world):
    # the demo holds the object 10 cm up; with the controller off it falls back onto the support
    env = make_env(world, lift=0.0, start_z=SUPPORT_TOP + 0.04 + 0.10)
    env.set_gains(gains(env.num_envs, 0.0))
    zeros = torch.zeros(env.num_envs, env.act_dim)
    failed = [env.step(zeros)[3]["failed"].any().item() for _ in range(30)]
    assert not any(failed)  # no error limit: falling onto the support ends nothing
    env.terminations = TerminationConfig(max_errors=(0.0, 0.05, 0.0))
    env.reset(torch.ones(env.num_envs, dtype=torch.bool))
    infos = [env.step(zeros, auto_reset=False)[3] for _ in range(30)]
    first = next(i for i, info in enumerate(infos) if info["failed"].all())  # every world ends early
    assert first < 29 and (infos[first]["err_pos"] > 0.05).all()
    assert not infos[first - 1]["failed"].any() and (infos[first - 1]["err_pos"] <= 0.05).all()


def test_reset_subset_leaves_others_untouched(world):
    env = make_env(world)
    g = torch.Generator().manual_seed(0)
    for _ in range(5):
        env.step(torch.rand(env.num_envs, env.act_dim, generator=g) * 2 - 1)
    before = env.backend.qpos.clone()
    t_before = env.t.clone()
    mask = torch.arange(env.num_envs) % 2 == 0
    env.reset(mask)
    after = env.backend.qpos
    assert torch.equal(after[~mask], before[~mask]) and torch.equal(env.t[~mask], t_before[~mask])
    init = env._init_qpos[0].to(after.dtype)
    assert torch.allclose(after[mask], init.expand(int(mask.sum()), -1)) and (env.t[mask] == 0).all()


def test_nan_world_is_reset_and_counted(world):
    env = make_env(world)
    env.step(torch.zeros(env.num_envs, env.act_dim))
    env.backend.qvel[1] = float("nan")
    obs, reward, done, info = env.step(torch.zeros(env.num_envs, env.act_dim))
    assert info["unstable"][1] and done[1] and reward[1] == -1.0
    assert not info["unstable"][[0, 2, 3]].any() and not done[[0, 2, 3]].any()
    assert torch.isfinite(env.backend.qpos).all() and torch.isfinite(obs).all()
    assert env.t[1] == 0


@pytest.mark.slow
def test_warp_cpu_device_agrees_with_c_mujoco(world):
    pytest.importorskip("mujoco_warp")
    envs = [make_env(world, B=2, backend=b) for b in ("cpu", "warp")]
    for e in envs:
        e.set_gains(gains(2, 400.0))
    g = torch.Generator().manual_seed(0)
    for _ in range(10):
        a = torch.rand(2, envs[0].act_dim, generator=g) * 2 - 1
        for e in envs:
            e.step(a)
    q_cpu, q_warp = (e.backend.qpos.double() for e in envs)
    assert (q_cpu - q_warp).abs().max() < 2e-3
    s_cpu, s_warp = (e.read() for e in envs)
    assert (s_cpu.keypoints - s_warp.keypoints).abs().max() < 2e-3


@pytest.mark.slow
def test_warp_welds_are_per_world(world):
    pytest.importorskip("mujoco_warp")
    env = make_env(world, B=2, backend="warp", lift=0.0, start_z=SUPPORT_TOP + 0.04 + 0.10)  # held 10 cm up
    g = gains(2, 400.0)
    g.kp[1], g.kv[1], g.strength[1] = 40.0, 2 * math.sqrt(40.0), 0.1  # world 1: a tenth of the strength
    env.set_gains(g)
    z0 = env.read().obj[:, 2].clone()
    for _ in range(30):
        env.step(torch.zeros(2, env.act_dim))
    dz = z0 - env.read().obj[:, 2]
    assert abs(dz[0]) < 0.005 and dz[1] > 0.03, dz  # world 1's soft weld lets it sag, world 0 holds


def test_torchrl_env_specs_and_rollout(world):
    from torchrl.envs.utils import check_env_specs

    from src.rl.torchrl_env import TorchRLEnv

    env = TorchRLEnv(make_env(world, B=3))
    check_env_specs(env)
    td = env.rollout(T + 5, break_when_any_done=False)  # crosses the end of the clip: resets via _reset
    assert td.batch_size == (3, T + 5)
    assert td["next", "done"].any() and torch.isfinite(td["next", "observation"]).all()


def test_stagger_desynchronises_episodes(world):
    env = make_env(world, B=16)
    env.stagger(torch.Generator().manual_seed(0))
    assert len(set(env.t.tolist())) > 8 and not env.counted.any()
    frame = env.t.clone()
    torch.testing.assert_close(env.read().obj, env.task.obj[frame])  # each world sits at its frame
    ends = []
    for _ in range(T):
        _, _, done, info = env.step(torch.zeros(env.num_envs, env.act_dim))
        ends.append(done.nonzero().flatten().tolist())
        assert not (done & info["counted"]).any()  # the partial first episodes are not counted
    assert len({tuple(e) for e in ends if e}) > 5  # worlds finish at different steps
    assert env.counted.all()  # every world has restarted at frame 0


def test_per_world_gravity_and_friction(world):
    env = make_env(world, B=2, lift=0.0, start_z=SUPPORT_TOP + 0.04 + 0.10)
    env.set_gains(gains(2, 0.0))
    env.backend.set_gravity(torch.tensor([[0.0, 0.0, 0.0], [0.0, 0.0, -9.81]]))
    env.backend.set_friction_scale(torch.tensor([1.0, 0.5]))
    z0 = env.read().obj[:, 2].clone()
    for _ in range(20):
        env.step(torch.zeros(2, env.act_dim))
    dz = z0 - env.read().obj[:, 2]
    assert abs(dz[0]) < 1e-3 and dz[1] > 0.05  # weightless in world 0 only
    m0, m1 = env.backend.models
    assert (m1.geom_friction[:, 0] == 0.5 * m0.geom_friction[:, 0]).all()
