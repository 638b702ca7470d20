"""The batched bimanual environment: wires the backend, task targets, actions, rewards and observations.

One `step(action)` is: actions -> PD targets; virtual object controller targets (welds to mocap bodies,
src/sim/virtual_controller.py) and gravity compensation; `substeps` physics steps;
rewards and terminations on the new state; finished worlds reset in place; observations. Everything is
a batched torch operation on the backend's views, with no host synchronisation per step. The pieces
(src/rl/actions.py, rewards.py, observations.py, src/sim/virtual_controller.py) are pure functions that
are tested alone; this module only decides their order. `make_env(cfg)` builds it from the config.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np
import torch

from src.artifacts import SIDES, Artifact
from src.rl import observations as O
from src.rl import rewards as R
from src.rl.actions import ActionMap
from src.rl.curriculum import Gains
from src.rl.task import TaskData
from src.sim import virtual_controller as VC
from src.sim.backends.base import SimBackend
from src.sim.handmodel import HandModel
from src.sim.layout import SceneLayout, initial_qpos, object_states

REWARD_TERMS = ("task", "imitation", "bc", "contact")


@dataclass(frozen=True)
class RewardConfig:
    weights: dict[str, float]  # task, imitation, bc, contact, action, force
    task_betas: tuple[float, float, float] = (10.0, 1.0, 5.0)
    imitation_beta: float = 20.0
    bc_beta: float = 10.0
    contact_beta: float = 10.0
    contact_dmax: float = 1.0
    force_threshold: float = 500.0


@dataclass(frozen=True)
class TerminationConfig:
    drop_below: float = 0.65  # m: object base under this height ends the episode
    early_task: float = 0.0  # >0: end when the running mean task reward falls below it (checked every 5 steps)
    early_grace: int = 5  # steps before the early-termination check starts
    # >0 ends an episode whose error exceeds it (0: off): mean keypoint error (m), object position (m) and
    # rotation (rad). ManipTrans's curriculum sets its own schedule of these (BimanualEnv.maniptrans_eps).
    max_errors: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass
class State:
    """What one step reads from the backend (sides stacked: left, right)."""

    q: torch.Tensor  # (B, 2, J)
    qd: torch.Tensor  # (B, 2, J)
    q_act: torch.Tensor  # (B, 2, A)
    obj: torch.Tensor  # (B, 8)
    obj_vel: torch.Tensor  # (B, 7) linear world, angular body, hinge rate
    keypoints: torch.Tensor  # (B, 2, Kp, 3)
    wrist: torch.Tensor  # (B, 2, 7)
    contact_valid: torch.Tensor  # (B, 2, N, K)
    contact_pos: torch.Tensor  # (B, 2, N, K, 3) object base frame
    contact_force: torch.Tensor  # (B, 2, N, K)


@dataclass
class BimanualEnv:
    backend: SimBackend
    layout: SceneLayout
    hand: HandModel
    task: TaskData
    actions: ActionMap
    rewards: RewardConfig
    terminations: TerminationConfig
    scales: O.ObsScales = field(default_factory=O.ObsScales)
    impedance: float = 0.9  # virtual controller weld impedance at full strength (src/sim/virtual_controller.py)
    tip_index: tuple[tuple[int, ...], tuple[int, ...]] | None = None  # keypoint indices of the fingertips

    def __post_init__(self) -> None:
        b, dev = self.backend, self.backend.device
        self.device, self.num_envs = dev, b.num_worlds
        self.layout = self.layout.to(dev)
        self.T = self.task.num_frames
        B = self.num_envs
        self.t = torch.zeros(B, dtype=torch.long, device=dev)
        self.targets = self.task.q_ref_act[0].expand(B, -1, -1).clone()  # (B, 2, A)
        self.ep_sums = torch.zeros(B, len(REWARD_TERMS), device=dev)
        self.counted = torch.ones(B, dtype=torch.bool, device=dev)  # episode started at frame 0
        self.gravity = torch.tensor(b.model.opt.gravity, dtype=torch.float32, device=dev)
        self.gains = Gains(*(torch.zeros(B, 7, device=dev) for _ in range(2)), torch.zeros(B, 1, device=dev))
        self.maniptrans_eps: tuple[float, float, float] | None = None  # (finger, pos, rot) thresholds
        self._weld_on = torch.zeros(B, 2, dtype=b.eq_active.dtype, device=dev)  # (B, 2) as the backend stores it
        self._lead = torch.zeros(B, 2, 1, device=dev)  # (B, 2, 1) s
        if self.layout.obj is not None and self.layout.obj.welds is not None:
            poses = VC.part_poses(b.model, self.task.obj.cpu().numpy(), self.layout.obj)
            self._part_poses = torch.as_tensor(poses, dtype=torch.float32, device=dev)  # (T, 2, 7)
            self._part_vel = VC.pose_velocity(self._part_poses, self.task.dt)  # (T, 2, 6)
        lo = [torch.as_tensor(sm.lower, dtype=torch.float32) for sm in self.hand.sides]
        hi = [torch.as_tensor(sm.upper, dtype=torch.float32) for sm in self.hand.sides]
        self._lower, self._upper = torch.stack(lo).to(dev), torch.stack(hi).to(dev)
        tips = self.tip_index or tuple(
            tuple(sm.keypoint_sites.index(s) for s in sm.tip_sites) for sm in self.hand.sides
        )
        self._tips = torch.as_tensor(tips, device=dev)  # (2, nt)
        self._init_qpos = self._initial_qpos()
        self.reset(torch.ones(B, dtype=torch.bool, device=dev))
        self.act_dim = 2 * self.actions.lower.shape[1]
        self.obs_dim = self.observe().shape[1]

    # ------------------------------------------------------------------ state in and out of the backend
    def _initial_qpos(self) -> torch.Tensor:
        """(T, nq) the state an episode starting at frame k begins in: the demo object and the replayed hands."""
        obj = self.task.obj.cpu().numpy() if self.layout.obj is not None else None
        q = initial_qpos(self.backend.model, self.layout, self.task.q_ref.cpu().numpy(), obj)
        return torch.as_tensor(q, dtype=torch.float32, device=self.device)

    def read(self) -> State:
        b, L = self.backend, self.layout
        qpos, qvel, sens = b.qpos.float(), b.qvel.float(), b.sensordata.float()
        obj = qpos[:, L.obj_qpos]
        con = sens[:, L.contacts]  # (B, 2, N, K, 7)
        return State(
            q=qpos[:, L.qpos],
            qd=qvel[:, L.qvel],
            q_act=qpos[:, L.act_qpos],
            obj=obj,
            obj_vel=qvel[:, L.obj_qvel],
            keypoints=sens[:, L.keypoints],
            wrist=sens[:, L.wrist],
            contact_valid=con[..., 0] > 0,
            contact_pos=O.to_object_frame(con[..., 4:7], obj),
            contact_force=con[..., 1:4].norm(dim=-1),
        )

    def stagger(self, generator: torch.Generator | None = None) -> None:
        """Restart every world at a random frame, so that episodes end at different steps from then on
        (worlds in lockstep would give every rollout the same phase of the clip)."""
        u = torch.rand(self.num_envs, generator=generator).to(self.device)
        self.reset(torch.ones_like(self.counted), (u * (self.T - 1)).long())

    def set_gains(self, gains: Gains) -> None:
        self.gains = gains
        welds = self.layout.obj.welds if self.layout.obj is not None else None
        if welds is None:
            return
        b = self.backend
        solref, solimp, active, self._lead = VC.weld_parameters(gains, self.impedance)
        self._weld_on = active.to(b.eq_active.dtype)
        ref = torch.as_tensor(b.model.eq_solref, dtype=torch.float32, device=self.device).repeat(self.num_envs, 1, 1)
        imp = torch.as_tensor(b.model.eq_solimp, dtype=torch.float32, device=self.device).repeat(self.num_envs, 1, 1)
        ref[:, list(welds)], imp[:, list(welds)] = solref, solimp
        b.set_equality(ref, imp)

    def set_gravity(self, gravity: torch.Tensor) -> None:
        self.gravity = torch.as_tensor(gravity, dtype=torch.float32, device=self.device)
        self.backend.set_gravity(self.gravity)

    # ------------------------------------------------------------------------------------ the step
    def reset(self, mask: torch.Tensor, start: torch.Tensor | None = None) -> None:
        """Start new episodes in the worlds of `mask` (B,) bool; others are untouched.

        `start` (B,) long: the demo frame each episode starts at (default 0; a later frame means a partial
        episode, which `counted` leaves out of the episode statistics).
        """
        b = self.backend
        start = torch.zeros_like(self.t) if start is None else start.to(self.t)
        qpos = self._init_qpos[start].to(b.qpos.dtype)  # (B, nq)
        b.reset(mask, qpos, torch.zeros_like(b.qvel))
        if self.layout.contacts is not None:  # acceleration-stage sensors are not refreshed by a reset
            idx = self.layout.contacts.flatten()
            b.sensordata[:, idx] = torch.where(mask[:, None], 0.0, b.sensordata[:, idx])
        m = mask[:, None, None]
        self.targets = torch.where(m, self.task.q_ref_act[start], self.targets)
        self.t = torch.where(mask, start, self.t)
        self.counted = torch.where(mask, start == 0, self.counted)
        self.ep_sums = torch.where(mask[:, None], 0.0, self.ep_sums)

    def _apply(self, action: torch.Tensor) -> None:
        b, L, B = self.backend, self.layout, self.num_envs
        nxt = (self.t + 1).clamp(max=self.T - 1)
        self.targets = self.actions.targets(action.view(B, 2, -1), self.task.q_ref_act[nxt])
        b.ctrl[:, L.ctrl.flatten()] = self.targets.flatten(1).to(b.ctrl.dtype)
        if L.obj is None:
            return
        if L.obj.welds is not None:
            target = VC.mocap_targets(self._part_poses[nxt], self._part_vel[nxt], self._lead)  # (B, 2, 7)
            b.mocap_pos[:, L.obj_mocap] = target[..., :3].to(b.mocap_pos.dtype)
            b.mocap_quat[:, L.obj_mocap] = target[..., 3:].to(b.mocap_quat.dtype)
            b.eq_active[:, L.obj_welds] = self._weld_on  # every step: a reset clears it
        g = VC.gravity_compensation(self.gravity, self.gains.strength, L.obj)
        b.xfrc_applied[:, L.obj_bodies, :3] = g.to(b.xfrc_applied.dtype)
        f = VC.hinge_feedforward(self.task.obj_vel[nxt, 6:], self.gains.strength, L.obj)
        b.qfrc_applied[:, L.obj_qvel[6:]] = f.to(b.qfrc_applied.dtype)

    def reward_terms(self, s: State, action: torch.Tensor) -> dict[str, torch.Tensor]:
        c, t = self.rewards, self.t.clamp(max=self.T - 1)
        tgt = self.task.obj[t]
        terms = R.task_terms(s.obj[:, :3], s.obj[:, 3:7], s.obj[:, 7], tgt[:, :3], tgt[:, 3:7], tgt[:, 7], c.task_betas)
        terms["imitation"] = R.imitation(s.keypoints.flatten(1, 2), self.task.kp_ref[t].flatten(1, 2), c.imitation_beta)
        terms["bc"] = R.behaviour_cloning(s.q.flatten(1), self.task.q_ref[t].flatten(1), c.bc_beta)
        terms["contact"] = R.contact(
            s.contact_pos,
            s.contact_valid,
            self.task.contact_pos[t],
            self.task.contact_valid[t],
            c.contact_beta,
            c.contact_dmax,
        )
        terms["action"] = R.action_penalty(action)
        terms["force"] = R.force_penalty(s.contact_force.flatten(1), c.force_threshold)
        w = c.weights
        terms["reward"] = (
            sum(w.get(k, 0.0) * terms[k] for k in REWARD_TERMS)
            - w.get("action", 0.0) * terms["action"]
            - w.get("force", 0.0) * terms["force"]
        )
        return terms

    def terminated(self, s: State, terms: dict[str, torch.Tensor], unstable: torch.Tensor) -> torch.Tensor:
        c = self.terminations
        fail = (s.obj[:, 2] < c.drop_below) | unstable
        if c.early_task > 0:
            check = (self.t >= c.early_grace) & (self.t % 5 == 0)
            fail |= check & (self.ep_sums[:, 0] < c.early_task * self.t)
        eps = self.maniptrans_eps or c.max_errors
        if any(e > 0 for e in eps):
            e_finger, e_pos, e_rot = (e if e > 0 else float("inf") for e in eps)
            kp_err = (s.keypoints - self.task.kp_ref[self.t.clamp(max=self.T - 1)]).norm(dim=-1).mean((1, 2))
            fail |= (kp_err > e_finger) | (terms["err_pos"] > e_pos) | (terms["err_rot"] > e_rot)
        return fail

    def step(
        self, action: torch.Tensor, auto_reset: bool = True
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, dict]:
        """action (B, 2A) -> observation (B, O), reward (B,), done (B,), info (tensors).

        With `auto_reset`, finished worlds start a new episode and their observation is its first one.
        """
        action = action.to(self.device, torch.float32)
        self._apply(action)
        self.backend.step()
        self.t = self.t + 1
        s = self.read()
        unstable = self.backend.unstable()
        terms = self.reward_terms(s, action)
        reward = torch.where(unstable, -1.0, torch.nan_to_num(terms["reward"], nan=-1.0))
        self.ep_sums += torch.stack([terms[k] for k in REWARD_TERMS], dim=-1).nan_to_num(0.0)
        failed = self.terminated(s, terms, unstable)
        done = failed | (self.t >= self.T - 1)
        info = {k: v for k, v in terms.items() if k != "reward"}
        info.update(
            done=done,
            failed=failed,
            unstable=unstable,
            length=self.t.clone(),
            episode=self.ep_sums / max(1, self.T - 1),
            counted=self.counted.clone(),
            obj=s.obj,
            reward=reward,
        )
        if auto_reset:
            self.reset(done)
        return self.observe(), reward, done, info

    def observe(self, s: State | None = None) -> torch.Tensor:
        s = s or self.read()
        t = self.t.clamp(max=self.T - 1)
        nxt = (self.t + 1).clamp(max=self.T - 1)
        tips = torch.stack([s.keypoints[:, i, self._tips[i]] for i in range(2)], dim=1)  # (B, 2, nt, 3)
        parts = [
            O.hand_terms(
                s.q, s.qd, s.q_act, self.targets, self._lower, self._upper, s.keypoints, s.wrist, s.obj, self.scales
            ),
            O.object_terms(s.obj, s.obj_vel, self.task.obj[nxt], self.scales),
            (2.0 * t.float() / max(1, self.T - 1) - 1.0)[:, None],
            O.tip_distances(tips, s.obj, self.task.probe_points),
            (s.contact_force * self.scales.force).flatten(1),
        ]
        return O.finalize(parts, self.scales.clip)


def compile_scene(
    hand: HandModel, object_xml, sim_cfg, torque_scale: float = 1.0
) -> tuple[mujoco.MjModel, SceneLayout]:
    """Scene with the environment's sensors and virtual controller welds, compiled, and its layout."""
    from src.sim.layout import add_sensors
    from src.sim.scene import build_scene

    scene = build_scene(hand, object_xml, sim_cfg)
    add_sensors(scene)
    if scene.has_object:
        VC.add_controller_welds(scene.spec, torque_scale=torque_scale)
    model = scene.compile()
    return model, SceneLayout.from_model(model, hand)


def first_frame_qpos(model: mujoco.MjModel, layout: SceneLayout, demo: Artifact, retarget: Artifact) -> np.ndarray:
    """(nq,) the demonstration's first frame, the replayed hands and the object, as `_initial_qpos` has it."""
    q_hands = np.stack([np.asarray(retarget[f"{s}/qpos"][:1]) for s in SIDES], axis=1)  # (1, 2, J)
    return initial_qpos(model, layout, q_hands, object_states(demo)[:1])[0]


def env_settings(cfg) -> dict:
    """The environment part of the config with the method's overrides merged in, as plain containers."""
    from omegaconf import OmegaConf

    own = {k: cfg.method[k] for k in ("actions", "rewards", "terminations") if k in cfg.method}
    merged = OmegaConf.merge(cfg.env, own)
    return OmegaConf.to_container(merged, resolve=True)


def scene_model(cfg, hand: HandModel, demo: Artifact) -> tuple[mujoco.MjModel, SceneLayout]:
    """The compiled scene of `hand` and the demonstration's object, with the virtual controller's welds."""
    from src.data.demo import object_xml

    torque_scale = float(env_settings(cfg)["virtual_controller"]["torque_scale"])
    return compile_scene(hand, object_xml(demo), cfg.sim, torque_scale)


def warp_sizes(cfg) -> dict:
    """MuJoCo Warp's per-world buffers from `sim.warp`: nconmax, and njmax (None: sized from the model)."""
    w = cfg.sim.get("warp") or {}
    return {"nconmax": int(w.get("nconmax") or 64), "njmax": int(w["njmax"]) if w.get("njmax") else None}


def make_env(cfg, num_envs: int, device: torch.device | str | None = None) -> BimanualEnv:
    """Build the environment of (cfg.hand, cfg.clip) with `num_envs` worlds, making missing artifacts."""

    from src import artifacts
    from src.contact import ensure_contacts
    from src.data.prepare import prepare_demo
    from src.retarget import ensure_retarget
    from src.sim.backends import make_backend, resolve_backend
    from src.sim.handmodel import load_hand

    e = env_settings(cfg)
    demo = artifacts.load(prepare_demo(cfg), "demo")
    retarget = artifacts.load(ensure_retarget(cfg), "retarget")
    contacts = artifacts.load(ensure_contacts(cfg), "contacts")
    hand = load_hand(cfg.hand)
    vc = e["virtual_controller"]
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
    r = e["rewards"]
    rewards = RewardConfig(
        weights=dict(r["weights"]),
        task_betas=tuple(r["task_betas"]),
        imitation_beta=r["imitation_beta"],
        bc_beta=r["bc_beta"],
        contact_beta=r["contact_beta"],
        contact_dmax=r["contact_dmax"],
        force_threshold=r["force_threshold"],
    )
    support_top = float(cfg.sim.scene.support.top)
    t = e["terminations"]
    terms = TerminationConfig(
        drop_below=support_top - t["drop_below"],
        early_task=t["early_task"],
        max_errors=(t["max_keypoint_error"], t["max_object_error"], t["max_object_rotation"]),
    )
    return BimanualEnv(
        backend,
        layout,
        hand,
        task,
        actions,
        rewards,
        terms,
        O.ObsScales(**e["observations"]),
        float(vc["impedance"]),
    )


def resolve_device(name: str) -> torch.device:
    """`device: auto` -> cuda when available, else cpu. In a sweep over several visible GPUs, job n of the
    sweep takes GPU n mod count, so parallel launchers (hydra/launcher=joblib) put one job on each."""
    if name != "auto":
        return torch.device(name)
    if not torch.cuda.is_available():
        return torch.device("cpu")
    count = torch.cuda.device_count()
    from hydra.core.hydra_config import HydraConfig

    if count > 1 and HydraConfig.initialized() and HydraConfig.get().job.get("num") is not None:
        return torch.device("cuda", int(HydraConfig.get().job.num) % count)
    return torch.device("cuda")
