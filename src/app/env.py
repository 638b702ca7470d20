"""Build the environment of a composed config: its artifacts (from the store), scene, backend, task,
actions, rewards, terminations and virtual object controller. `make_env(store, num_envs)` is what training,
evaluation and the benchmarks call. The method's own environment settings are already in `cfg.env`: a
method preset writes them there through Hydra's composition (conf/method/*.yaml)."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import torch
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from src.app.config import section
from src.app.store import Store
from src.artifacts import SIDES, Artifact
from src.data.demo import object_xml
from src.rl.actions import ActionMap
from src.rl.env import BimanualEnv
from src.rl.settings import EnvSettings, PPOConfig
from src.rl.task import TaskData
from src.sim.backends import make_backend, resolve_backend
from src.sim.backends.base import SimBackend
from src.sim.handmodel import HandModel
from src.sim.layout import SceneLayout, initial_qpos, object_states
from src.sim.settings import SimSettings, WarpSettings
from src.sim.world import compile_scene


def ppo_config(cfg: DictConfig) -> PPOConfig:
    """`rl.ppo` of the composed config (only it: a run's other `rl` keys do not matter to a policy)."""
    return section(cfg, "rl.ppo", PPOConfig)


def scene_model(store: Store) -> tuple[mujoco.MjModel, SceneLayout]:
    """The compiled scene of the hand and the demonstration's object, with the configured object controller."""
    vc = store.settings("env").virtual_controller
    sim = store.settings("sim")
    return compile_scene(store.hand(), object_xml(store.demo()), sim, vc.kind, vc.torque_scale)


def warp_sizes(w: WarpSettings) -> dict[str, int | None]:
    """MuJoCo Warp's per-world buffers: nconmax, and njmax (None: sized from the model)."""
    return {"nconmax": int(w.nconmax), "njmax": int(w.njmax) if w.njmax else None}


def first_frame_qpos(model: mujoco.MjModel, layout: SceneLayout, demo: Artifact, retarget: Artifact) -> np.ndarray:
    """(nq,) the demonstration's first frame, the replayed hands and the object, as episodes start."""
    q_hands = np.stack([np.asarray(retarget[f"{s}/qpos"][:1]) for s in SIDES], axis=1)  # (1, 2, J)
    return initial_qpos(model, layout, q_hands, object_states(demo)[:1])[0]


def backend_options(sim: SimSettings, device: torch.device, first_qpos: np.ndarray) -> dict[str, Any]:
    """What the MuJoCo Warp backend needs besides the model (the C backend needs nothing)."""
    w = sim.warp
    return {"device": str(device), **warp_sizes(w), "compile_workers": w.compile_workers, "qpos_init": first_qpos}


def assemble(
    e: EnvSettings, backend: SimBackend, layout: SceneLayout, hand: HandModel, task: TaskData, support_top: float
) -> BimanualEnv:
    """The environment of settings `e` around a backend and a task (what `make_env` does once it has them)."""
    a = e.actions
    actions = ActionMap.build(
        hand, task.q_ref_act, a.mode, a.wrist_trans_scale, a.wrist_rot_scale, a.wide_margin, a.wrist_limits
    )
    vc = e.virtual_controller
    terminations = e.terminations.config(support_top)
    return BimanualEnv(
        backend, layout, hand, task, actions, e.rewards, terminations, e.observations, vc.kind, vc.impedance
    )


def make_env(store: Store, num_envs: int, device: torch.device | str | None = None) -> BimanualEnv:
    """The environment of (hand, clip, method) with `num_envs` worlds, making missing artifacts."""
    cfg = store.cfg
    e, sim = store.settings("env"), store.settings("sim")
    demo, retarget, contacts, hand = store.demo(), store.retarget(), store.contacts(), store.hand()
    model, layout = scene_model(store)
    backend_name = resolve_backend(sim.backend)
    dev = torch.device(device) if device is not None else resolve_device(str(cfg.device))
    options = {}
    if backend_name == "warp":
        options = backend_options(sim, dev, first_frame_qpos(model, layout, demo, retarget))
    backend = make_backend(model, num_envs, backend_name, substeps=sim.substeps, **options)
    task = TaskData.from_artifacts(demo, retarget, contacts, hand, sim.control_dt, backend.device, e.probe_points)
    return assemble(e, backend, layout, hand, task, sim.scene.support.top)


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
