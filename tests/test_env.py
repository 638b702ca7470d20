"""The batched environment, with the rewards, terminations and controller of the composed config, on a test
box: the controller leaves the object's weight to the hands, resets, the early reset, NaN handling, Warp."""

from __future__ import annotations

import dataclasses

import pytest
import torch
from fabricate import SUPPORT_TOP, demo_artifact, empty_contacts, rest_retarget, write_box_object

from src import artifacts
from src.app.config import section
from src.app.env import assemble, first_frame_qpos
from src.rl.task import TaskData
from src.sim.backends import make_backend
from src.sim.handmodel import load_hand
from src.sim.virtual_controller import Gains
from src.sim.world import compile_scene

T = 60
BOX_MASS = 0.35  # kg, tests/fabricate.py BOX_XML
HELD_UP = dict(lift=0.0, start_z=SUPPORT_TOP + 0.04 + 0.10)  # the demo holds the box 10 cm above the support


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    from hydra import compose, initialize_config_dir

    from src.entry import CONF_DIR

    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose(config_name="config")
    tmp = tmp_path_factory.mktemp("env")
    hand = load_hand(cfg.hand)
    obj = write_box_object(tmp / "obj")
    model, layout = compile_scene(hand, obj, section(cfg, "sim"))
    return {"cfg": cfg, "hand": hand, "obj": obj, "model": model, "layout": layout, "tmp": tmp}


def load_clip(world, **traj):
    """The fixture demo (with the trajectory options `traj`) and the hands' rest retarget, loaded."""
    tmp, hand, model = world["tmp"], world["hand"], world["model"]
    name = "-".join(f"{k}{v}" for k, v in sorted(traj.items())) or "default"
    demo = artifacts.load(demo_artifact(tmp / f"demo-{name}.npz", world["obj"].parent, T, **traj), "demo")
    ret = artifacts.load(rest_retarget(tmp / "ret.npz", hand, model, T), "retarget")
    return demo, ret


def make_env(world, B=8, backend="cpu", settings=None, **traj):
    """The environment as `make_env(store)` builds it, on the test box and a fabricated demo (`settings`:
    the env settings, default the composed config's)."""
    hand, model, cfg = world["hand"], world["model"], world["cfg"]
    demo, ret = load_clip(world, **traj)
    con = artifacts.load(empty_contacts(world["tmp"] / "con.npz", hand, T), "contacts")
    be = make_backend(model, B, backend, substeps=2)
    task = TaskData.from_artifacts(demo, ret, con, hand, 1 / 60, be.device)
    return assemble(settings or section(cfg, "env"), be, world["layout"], hand, task, SUPPORT_TOP)


def gains(B, kp=80.0, kv=5.0, force=50.0):
    full = lambda v: torch.full((B, 7), float(v))  # noqa: E731
    return Gains(full(kp), full(kv), full(force), torch.ones(B, 1))


def zeros(env):
    return torch.zeros(env.num_envs, env.act_dim)


@pytest.mark.slow  # MuJoCo Warp on the CPU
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


def test_the_controller_leaves_the_weight_to_the_hands(world):
    # the demo holds the box 10 cm up; the hands (at rest, far away) do not touch it: at the reference's
    # gains it hangs m g / kp = 4.3 cm under the demo, so the task reward is exp(-10 * 0.043) = 0.65
    env = make_env(world, **HELD_UP)
    env.set_gains(gains(env.num_envs))
    infos = [env.step(zeros(env))[3] for _ in range(40)]
    sag = BOX_MASS * 9.81 / 80.0
    err = infos[-1]["err_pos"]
    assert torch.allclose(err, torch.full_like(err, sag), rtol=0.1), err
    assert torch.allclose(infos[-1]["task"], torch.full_like(err, 0.65), atol=0.05)
    # the lid and the yaw follow the demo nearly rigidly: kv w / kp (1/16 s) behind its turning rates w
    rate = env.task.obj_vel[40]  # (7,) the rates at the target frame of the next step
    assert infos[-1]["err_hinge"][0] == pytest.approx(5 / 80 * rate[6].abs(), rel=0.25)
    assert infos[-1]["err_rot"][0] == pytest.approx(5 / 80 * rate[3:6].norm(), rel=0.25)
    assert not any(i["failed"].any() for i in infos)


def test_zero_gains_let_the_object_fall(world):
    env = make_env(world, **HELD_UP)
    env.set_gains(Gains.zeros(env.num_envs))
    z0 = env.read().obj[:, 2].clone()
    for _ in range(30):
        env.step(zeros(env), auto_reset=False)
    dz = z0 - env.read().obj[:, 2]
    assert (dz > 0.08).all(), dz  # fell onto the support


def test_early_reset_counts_steps_since_the_reset(world):
    # the box falls 10 cm onto the support (the task reward drops to exp(-10 * 0.1) = 0.37 per step, under 0.6)
    env = make_env(world, **HELD_UP)
    env.set_gains(Gains.zeros(env.num_envs))
    start = torch.tensor([0, 0, 20, 20, 30, 30, 35, 35])  # worlds started mid-clip, as the stagger does
    env.reset(torch.ones(env.num_envs, dtype=torch.bool), start)
    ended, task_sum = torch.full((env.num_envs,), -1), torch.zeros(env.num_envs)
    for k in range(1, 24):
        info = env.step(zeros(env), auto_reset=False)[3]
        task_sum += info["task"]
        new = (ended < 0) & info["failed"]
        # it ends when the summed task reward of the steps since its reset falls under 0.6 x (5, 10, ...)
        assert (task_sum[new] < 0.6 * (k // 5) * 5).all()
        ended = torch.where(new, k, ended)
    assert (ended > 5).all() and (ended < 24).all(), ended  # no world ends at its first check by its frame
    assert ended.max() - ended.min() <= 5


def test_error_limits_are_off_by_default_and_end_a_straying_episode_when_set(world):
    import dataclasses

    env = make_env(world, **HELD_UP)
    env.terminations = dataclasses.replace(env.terminations, early_task=0.0)
    env.set_gains(Gains.zeros(env.num_envs))
    failed = [env.step(zeros(env))[3]["failed"].any().item() for _ in range(30)]
    assert not any(failed)  # falling onto the support ends nothing
    env.terminations = dataclasses.replace(env.terminations, max_errors=(0.0, 0.05, 0.0))
    env.reset(torch.ones(env.num_envs, dtype=torch.bool))
    infos = [env.step(zeros(env), auto_reset=False)[3] for _ in range(30)]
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
    assert (env.steps[mask] == 0).all() and (env.steps[~mask] == 5).all()


def test_nan_world_is_reset_and_counted(world):
    env = make_env(world)
    env.step(zeros(env))
    env.backend.qvel[1] = float("nan")
    obs, reward, done, info = env.step(zeros(env))
    assert info["unstable"][1] and done[1] and reward[1] == -1.0
    assert not info["unstable"][[0, 2, 3]].any() and not done[[0, 2, 3]].any()
    assert torch.isfinite(env.backend.qpos).all() and torch.isfinite(obs).all()
    assert env.t[1] == 0


def test_bc_and_action_penalty_see_the_clipped_action(world):
    env = make_env(world, B=2)
    a = torch.zeros(2, env.act_dim)
    a[1] = 3.0  # out of range: clipped to 1
    info = env.step(a)[3]
    assert info["action"][0] == 0.0 and info["action"][1] == pytest.approx(1.0)
    assert info["bc"][1] < info["bc"][0]


@pytest.mark.slow
def test_warp_cpu_device_agrees_with_c_mujoco(world):
    pytest.importorskip("mujoco_warp")
    envs = [make_env(world, B=2, backend=b) for b in ("cpu", "warp")]
    for e in envs:
        e.set_gains(gains(2))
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
def test_warp_gains_are_per_world(world):
    pytest.importorskip("mujoco_warp")
    env = make_env(world, B=2, backend="warp", **HELD_UP)
    g = gains(2)
    g.kp[1], g.kv[1] = 40.0, 2.5  # world 1: half the gains, twice the sag
    env.set_gains(g)
    for _ in range(40):
        info = env.step(torch.zeros(2, env.act_dim))[3]
    sag = BOX_MASS * 9.81 / torch.tensor([80.0, 40.0])
    assert torch.allclose(info["err_pos"].cpu(), sag, rtol=0.1), info["err_pos"]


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
    env.set_gains(gains(16))  # held near the demo: no early resets
    env.stagger(torch.Generator().manual_seed(0))
    assert len(set(env.t.tolist())) > 8 and not env.counted.any()
    frame = env.t.clone()
    torch.testing.assert_close(env.read().obj, env.task.obj[frame])  # each world sits at its frame
    ends = []
    for _ in range(T):
        _, _, done, info = env.step(zeros(env))
        ends.append(done.nonzero().flatten().tolist())
        assert not (done & info["counted"]).any()  # the partial first episodes are not counted
    assert len({tuple(e) for e in ends if e}) > 5  # worlds finish at different steps
    assert env.counted.all()  # every world has restarted at frame 0


def test_per_world_gravity_and_friction(world):
    env = make_env(world, B=2, **HELD_UP)
    env.backend.set_gravity(torch.tensor([[0.0, 0.0, 0.0], [0.0, 0.0, -9.81]]))
    env.backend.set_friction_scale(torch.tensor([1.0, 0.5]))
    z0 = env.read().obj[:, 2].clone()
    for _ in range(20):
        env.step(torch.zeros(2, env.act_dim), auto_reset=False)
    dz = z0 - env.read().obj[:, 2]
    assert abs(dz[0]) < 1e-3 and dz[1] > 0.05  # weightless in world 0 only
    m0, m1 = env.backend.models
    assert (m1.geom_friction[:, 0] == 0.5 * m0.geom_friction[:, 0]).all()


def test_conditions_are_one_object_that_evaluation_resets_without_touching_the_terminations(world):
    import dataclasses

    from src.rl.conditions import Conditions

    env = make_env(world, B=2, **HELD_UP)
    env.terminations = dataclasses.replace(env.terminations, max_errors=(0.0, 0.05, 0.0))
    terminations = env.terminations
    friction0 = env.backend.models[0].geom_friction[:, 0].copy()
    env.set_conditions(Conditions(gains=gains(2), gravity=(0.0, 0.0, -2.0), friction=4.0, limits=(0.1, 0.1, 1.0)))
    assert env.backend.models[1].opt.gravity[2] == pytest.approx(-2.0)
    assert (env.backend.models[1].geom_friction[:, 0] == 4.0 * friction0).all()
    snapshot = env.state_dict()
    env.set_conditions(Conditions.evaluation(2))
    assert env.backend.models[1].opt.gravity[2] == pytest.approx(-9.81)  # the scene's own gravity again
    assert (env.backend.models[1].geom_friction[:, 0] == friction0).all()
    assert (env.object_controller.gains.kp == 0).all()
    assert env.terminations is terminations  # evaluation changes conditions, not the run's settings
    infos = [env.step(zeros(env), auto_reset=False)[3] for _ in range(30)]
    assert not any(i["failed"].any() for i in infos)  # whole episodes: no early reset, no error limit
    env.load_state_dict(snapshot)  # the training's conditions come back with a snapshot
    assert env.conditions.limits == (0.1, 0.1, 1.0) and env.conditions.friction == 4.0
    assert (env.object_controller.gains.kp == gains(2).kp).all()
    assert env.backend.models[0].opt.gravity[2] == pytest.approx(-2.0)


def test_rollout_without_auto_reset_keeps_the_last_frame(world):
    from src.app.evaluation import rollout

    env = make_env(world, B=2)
    seen, last = [], []

    def on_frame(t):
        seen.append(t)
        last.append(env.t.clone())

    achieved, alive = rollout(env, None, on_frame=on_frame, auto_reset=False)
    assert seen == list(range(T)) and (last[-1] == T - 1).all()  # still in the clip's last frame
    again, alive_again = rollout(env, None)  # with the automatic reset the clip's end starts a new episode
    assert (env.t == 0).all()
    assert torch.equal(alive, alive_again) and torch.allclose(achieved, again)


@pytest.mark.slow  # MuJoCo Warp on the CPU
def test_warp_sensors_of_the_last_substep_only_change_nothing(world):
    """The earlier substeps skip the sensors: state and sensors equal those of sensing every substep."""
    pytest.importorskip("mujoco_warp")
    from src.sim.backends.warp import WarpBackend

    model = world["model"]
    backends = [WarpBackend(model, 2, substeps=2, nconmax=16, sense_every_substep=e) for e in (True, False)]
    g = torch.Generator().manual_seed(0)
    for _ in range(6):
        u = torch.rand(2, model.nu, generator=g) * 0.5
        for b in backends:
            b.ctrl.copy_(u)
            b.step()
    every, last = backends
    assert torch.equal(every.qpos, last.qpos) and torch.equal(every.qvel, last.qvel)
    assert torch.equal(every.sensordata, last.sensordata) and every.sensordata.abs().sum() > 0


def test_the_step_keeps_its_state_in_place(world):
    """A captured rollout (src/rl/graphed.py) replays the addresses it recorded: every tensor the step reads
    again next time is written in place, never rebound."""
    env = make_env(world, B=4)
    env.set_gains(gains(4))
    names = (*env.EPISODE_STATE, "_init_qpos")
    before = {k: getattr(env, k) for k in names}
    ctl = env.object_controller
    gain_tensors = [getattr(ctl.gains, k) for k in ("kp", "kv", "force", "strength")]
    for _ in range(T + 5):  # through the end of the clip: every world resets
        env.step(torch.rand(4, env.act_dim) * 2 - 1)
    env.set_gains(gains(4, kp=40.0))
    env.load_state_dict(env.state_dict())
    assert all(getattr(env, k) is v for k, v in before.items())
    assert all(getattr(ctl.gains, k) is t for k, t in zip(("kp", "kv", "force", "strength"), gain_tensors, strict=True))
    assert (ctl.gains.kp == 40.0).all()


def test_every_keypoint_observes_its_distance_to_each_part_unless_tips(world):
    """The reference's -obt: every collision link's keypoint (tips included) to each part; `tips`: only the
    fingertips, as before."""
    e = section(world["cfg"], "env")
    full = make_env(world, B=2)
    tips = make_env(
        world,
        B=2,
        settings=dataclasses.replace(e, observations=dataclasses.replace(e.observations, distance_links="tips")),
    )
    sm = world["hand"].sides[0]
    parts = full.task.probe_points.shape[0]
    assert full.obs_dim - tips.obs_dim == 2 * (len(sm.keypoint_sites) - len(sm.tip_sites)) * parts > 0
    assert full._near.shape == (2, len(sm.keypoint_sites)) and tips._near.shape == (2, len(sm.tip_sites))
