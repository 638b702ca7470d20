"""Build the environment of a composed config: its artifacts, scene, backend, task, actions, rewards,
terminations and virtual object controller. `make_env(cfg, num_envs)` is what training, evaluation and the
benchmarks call."""

from __future__ import annotations

import mujoco
import numpy as np
import torch
from hydra.core.hydra_config import HydraConfig
from omegaconf import OmegaConf

from src import artifacts
from src.artifacts import SIDES, Artifact
from src.contact.pipeline import ensure_contacts
from src.data.demo import object_xml
from src.data.pipeline import prepare_demo
from src.retarget.pipeline import ensure_retarget
from src.rl import observations as O
from src.rl.actions import ActionMap
from src.rl.env import BimanualEnv, RewardConfig, TerminationConfig
from src.rl.ppo import PPOConfig
from src.rl.task import TaskData
from src.settings import typed
from src.sim.backends import make_backend, resolve_backend
from src.sim.handmodel import HandModel, load_hand
from src.sim.layout import SceneLayout, initial_qpos, object_states
from src.sim.world import compile_scene

METHOD_ENV_KEYS = ("actions", "rewards", "terminations", "virtual_controller")


def env_settings(cfg) -> dict:
    """The environment part of the config with the method's overrides merged in, as plain containers."""
    own = {k: cfg.method[k] for k in METHOD_ENV_KEYS if k in cfg.method}
    merged = OmegaConf.merge(cfg.env, own)
    return OmegaConf.to_container(merged, resolve=True)


def ppo_config(rl) -> PPOConfig:
    """`rl.ppo` of the composed config as a PPOConfig."""
    return typed(PPOConfig, OmegaConf.to_container(rl.ppo, resolve=True), "rl.ppo")


def reward_config(e: dict) -> RewardConfig:
    r = dict(e["rewards"])
    r["weights"] = dict(r["weights"])
    return typed(RewardConfig, r, "env.rewards")


def termination_config(e: dict, support_top: float) -> TerminationConfig:
    t = dict(e["terminations"])
    limits = (t.pop("max_keypoint_error"), t.pop("max_object_error"), t.pop("max_object_rotation"))
    t["drop_below"] = support_top - float(t["drop_below"])  # configured below the support's top
    return typed(TerminationConfig, {**t, "max_errors": limits}, "env.terminations")


def scene_model(cfg, hand: HandModel, demo: Artifact) -> tuple[mujoco.MjModel, SceneLayout]:
    """The compiled scene of `hand` and the demonstration's object, with the configured object controller."""
    vc = env_settings(cfg)["virtual_controller"]
    return compile_scene(hand, object_xml(demo), cfg.sim, str(vc["kind"]), float(vc["torque_scale"]))


def warp_sizes(cfg) -> dict:
    """MuJoCo Warp's per-world buffers from `sim.warp`: nconmax, and njmax (None: sized from the model)."""
    w = cfg.sim.get("warp") or {}
    return {"nconmax": int(w.get("nconmax") or 64), "njmax": int(w["njmax"]) if w.get("njmax") else None}


def first_frame_qpos(model: mujoco.MjModel, layout: SceneLayout, demo: Artifact, retarget: Artifact) -> np.ndarray:
    """(nq,) the demonstration's first frame, the replayed hands and the object, as episodes start."""
    q_hands = np.stack([np.asarray(retarget[f"{s}/qpos"][:1]) for s in SIDES], axis=1)  # (1, 2, J)
    return initial_qpos(model, layout, q_hands, object_states(demo)[:1])[0]


def make_env(cfg, num_envs: int, device: torch.device | str | None = None) -> BimanualEnv:
    """Build the environment of (cfg.hand, cfg.clip) with `num_envs` worlds, making missing artifacts."""
    e = env_settings(cfg)
    demo = artifacts.load(prepare_demo(cfg), "demo")
    retarget = artifacts.load(ensure_retarget(cfg), "retarget")
    contacts = artifacts.load(ensure_contacts(cfg), "contacts")
    hand = load_hand(cfg.hand)
    model, layout = scene_model(cfg, hand, demo)
    backend_name = resolve_backend(cfg.sim.backend)
    dev = torch.device(device) if device is not None else resolve_device(cfg.device)
    options = {}
    if backend_name == "warp":
        w = cfg.sim.get("warp") or {}
        options = {"device": str(dev), **warp_sizes(cfg), "compile_workers": w.get("compile_workers", "auto")}
        options["qpos_init"] = first_frame_qpos(model, layout, demo, retarget)
    backend = make_backend(model, num_envs, backend_name, substeps=cfg.sim.substeps, **options)
    dt = cfg.sim.timestep * cfg.sim.substeps
    task = TaskData.from_artifacts(demo, retarget, contacts, hand, dt, backend.device, e["probe_points"])
    a = e["actions"]
    actions = ActionMap.build(
        hand, task.q_ref_act, a["mode"], a["wrist_trans_scale"], a["wrist_rot_scale"], tuple(a["wide_margin"])
    )
    vc = e["virtual_controller"]
    return BimanualEnv(
        backend,
        layout,
        hand,
        task,
        actions,
        reward_config(e),
        termination_config(e, float(cfg.sim.scene.support.top)),
        O.ObsScales(**e["observations"]),
        controller=str(vc["kind"]),
        weld_impedance=float(vc["impedance"]),
    )


def resolve_device(name: str) -> torch.device:
    """`device: auto` -> cuda when available, else cpu. In a sweep over several visible GPUs, job n of the
    sweep takes GPU n mod count, so parallel launchers (hydra/launcher=joblib) put one job on each."""
    if name != "auto":
        return torch.device(name)
    if not torch.cuda.is_available():
        return torch.device("cpu")
    count = torch.cuda.device_count()
    if count > 1 and HydraConfig.initialized() and HydraConfig.get().job.get("num") is not None:
        return torch.device("cuda", int(HydraConfig.get().job.num) % count)
    return torch.device("cuda")
