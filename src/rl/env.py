"""The batched bimanual environment: wires the backend, task targets, actions, rewards and observations.

One `step(action)` is: actions (clipped to [-1, 1]) -> PD targets of the hands; the virtual object
controller's force toward the next demo frame (src/sim/virtual_controller.py); `substeps` physics steps;
rewards and terminations on the new state; finished worlds reset in place; observations. Everything is a
batched torch operation on the backend's views, with no host synchronisation per step. The pieces
(src/rl/actions.py, rewards.py, observations.py, the controller) are pure functions or small objects tested
alone; this module only decides their order. `src.app.env.make_env(store, n)` builds it from the config.

Episodes end (as in the reference's `_get_dones`) at the end of the clip, when the object's base falls
below `drop_below` (m, world), when a world goes unstable (non-finite state), and on the early reset: once
a world has taken s >= `early_interval` steps since its reset, when its summed task reward is below
`early_task` x I, I the largest multiple of `early_interval` <= s. `max_errors` (off by default; the
ManipTrans curriculum sets its own) also end an episode on the keypoint, object position or rotation error.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import torch

from src.rl import observations as O
from src.rl import rewards as R
from src.rl.actions import ActionMap
from src.rl.conditions import Conditions
from src.rl.settings import DISTANCE_LINKS, ObsScales, RewardConfig, TerminationConfig
from src.rl.task import TaskData
from src.sim.backends.base import SimBackend
from src.sim.handmodel import HandModel
from src.sim.layout import SceneLayout, initial_qpos
from src.sim.virtual_controller import Gains, PDController
from src.sim.weld_controller import WeldController

REWARD_TERMS = ("task", "imitation", "bc", "contact")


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
    scales: ObsScales
    controller: str  # the virtual object controller: pd (the reference's) | weld (legacy)
    weld_impedance: float  # weld only

    def __post_init__(self) -> None:
        b, dev = self.backend, self.backend.device
        self.device, self.num_envs = dev, b.num_worlds
        self.layout = self.layout.to(dev)
        self.T = self.task.num_frames
        B = self.num_envs
        self.t = torch.zeros(B, dtype=torch.long, device=dev)  # demo frame
        self.steps = torch.zeros(B, dtype=torch.long, device=dev)  # steps since the episode's reset
        self.targets = self.task.q_ref_act[0].expand(B, -1, -1).clone()  # (B, 2, A)
        self.ep_sums = torch.zeros(B, len(REWARD_TERMS), device=dev)  # weighted terms summed over the episode
        self.counted = torch.ones(B, dtype=torch.bool, device=dev)  # episode started at frame 0
        self.nominal_gravity = tuple(float(g) for g in b.model.opt.gravity)
        self.conditions = Conditions()  # what a curriculum or the evaluation set (src/rl/conditions.py)
        self.object_controller = None
        if self.layout.obj is not None:
            if self.controller == "weld":
                rate = self.task.obj_vel[:, 6]
                self.object_controller = WeldController(
                    b, self.layout.obj, self.task.obj, rate, self.task.dt, self.weld_impedance
                )
            else:
                self.object_controller = PDController(b, self.layout.obj, self.task.obj)
        lo = [torch.as_tensor(sm.lower, dtype=torch.float32) for sm in self.hand.sides]
        hi = [torch.as_tensor(sm.upper, dtype=torch.float32) for sm in self.hand.sides]
        self._lower, self._upper = torch.stack(lo).to(dev), torch.stack(hi).to(dev)
        self._bc_span = (self.actions.wide_upper - self.actions.wide_lower).flatten()  # (2A,) train-time ranges
        links = self.scales.distance_links
        if links not in DISTANCE_LINKS:
            raise ValueError(f"env.observations.distance_links '{links}' is not one of {', '.join(DISTANCE_LINKS)}")
        # the keypoints whose distance to each part is observed: all of them, or the fingertips
        sites = lambda sm: sm.tip_sites if links == "tips" else sm.keypoint_sites  # noqa: E731
        near = [tuple(sm.keypoint_sites.index(s) for s in sites(sm)) for sm in self.hand.sides]
        self._near = torch.as_tensor(near, device=dev)  # (2, nd)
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
        """Restart every world at a random frame, so that episodes end at different steps from then on."""
        u = torch.rand(self.num_envs, generator=generator).to(self.device)
        self.reset(torch.ones_like(self.counted), (u * (self.T - 1)).long())

    def set_conditions(self, c: Conditions) -> None:
        """The task's conditions (gains, gravity, friction, limits, early reset) from now on."""
        if self.object_controller is not None:
            self.object_controller.set_gains(
                c.gains if c.gains is not None else Gains.zeros(self.num_envs, self.device)
            )
        before = self.conditions  # physics is written only where it changes: an untouched model stays exact
        if c.gravity != before.gravity:
            gravity = c.gravity if c.gravity is not None else self.nominal_gravity
            self.backend.set_gravity(torch.tensor(gravity, dtype=torch.float32, device=self.device))
        if c.friction != before.friction:
            self.backend.set_friction_scale(float(c.friction))
        self.conditions = c

    def set_gains(self, gains: Gains) -> None:
        """Only the virtual object controller's gains, per world and DoF (the other conditions stay)."""
        self.set_conditions(dataclasses.replace(self.conditions, gains=gains))

    # ------------------------------------------------------------------------ snapshots (exact resume)
    EPISODE_STATE = ("t", "steps", "targets", "ep_sums", "counted")

    def state_dict(self) -> dict:
        """The episodes in flight and the task's conditions: with `load_state_dict` the next step is the same."""
        return {
            "backend": self.backend.state_dict(),
            "episodes": {k: getattr(self, k).cpu().clone() for k in self.EPISODE_STATE},
            "conditions": self.conditions.state_dict(),
        }

    def load_state_dict(self, state: dict) -> None:
        self.set_conditions(Conditions.from_state_dict(state["conditions"], self.device))
        self.backend.load_state_dict(state["backend"])
        for k, v in state["episodes"].items():
            getattr(self, k).copy_(v)  # in place: a captured rollout (src/rl/graphed.py) reads these buffers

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
        # in place, as everywhere in the step: a captured rollout (src/rl/graphed.py) replays these addresses
        self.targets.copy_(torch.where(mask[:, None, None], self.task.q_ref_act[start], self.targets))
        self.t.copy_(torch.where(mask, start, self.t))
        self.steps.masked_fill_(mask, 0)
        self.counted.copy_(torch.where(mask, start == 0, self.counted))
        self.ep_sums.masked_fill_(mask[:, None], 0.0)

    def _apply(self, action: torch.Tensor) -> None:
        b, L, B = self.backend, self.layout, self.num_envs
        nxt = (self.t + 1).clamp(max=self.T - 1)
        self.targets.copy_(self.actions.targets(action.view(B, 2, -1), self.task.q_ref_act[nxt]))
        b.ctrl[:, L.ctrl.flatten()] = self.targets.flatten(1).to(b.ctrl.dtype)
        if self.object_controller is not None:
            self.object_controller.apply(nxt)

    def reward_terms(self, s: State, action: torch.Tensor) -> dict[str, torch.Tensor]:
        c, t = self.rewards, self.t.clamp(max=self.T - 1)
        tgt = self.task.obj[t]
        terms = R.task_terms(s.obj[:, :3], s.obj[:, 3:7], s.obj[:, 7], tgt[:, :3], tgt[:, 3:7], tgt[:, 7], c.task_betas)
        terms["imitation"] = R.imitation(
            s.keypoints.flatten(1, 2),
            self.task.kp_ref[t].flatten(1, 2),
            s.wrist,
            self.task.wrist_ref[t],
            c.imitation_beta,
            c.wrist_betas,
            c.wrist_weight,
        )
        # the targets were set around the replayed joints of frame t (the frame this step moved to)
        terms["bc"] = R.behaviour_cloning(
            self.targets.flatten(1), self.task.q_ref_act[t].flatten(1), self._bc_span, c.bc_beta
        )
        terms["contact"] = R.contact(
            s.contact_pos,
            s.contact_valid,
            self.task.contact_pos[t],
            self.task.contact_valid[t],
            c.contact_beta,
            c.contact_dmax,
            c.mask_zero_contact,
        )
        terms["action"] = R.action_penalty(action)
        terms["force"] = R.force_penalty(s.contact_force.flatten(1), c.force_threshold)
        w = c.weights
        terms["reward"] = (
            sum(getattr(w, k) * terms[k] for k in REWARD_TERMS) - w.action * terms["action"] - w.force * terms["force"]
        )
        return terms

    def terminated(self, s: State, terms: dict[str, torch.Tensor], unstable: torch.Tensor) -> dict[str, torch.Tensor]:
        """Why each world's episode ends now (B,) bool each: drop, early, limits, unstable."""
        c = self.terminations
        why = {"drop": s.obj[:, 2] < c.drop_below, "unstable": unstable}
        if c.early_task > 0 and self.conditions.early_reset:
            interval = (self.steps // c.early_interval) * c.early_interval  # (B,) the last whole interval
            why["early"] = (interval > 0) & (self.ep_sums[:, 0] < c.early_task * interval)
        eps = self.conditions.limits or c.max_errors
        if any(e > 0 for e in eps):
            e_finger, e_pos, e_rot = (e if e > 0 else float("inf") for e in eps)
            kp_err = (s.keypoints - self.task.kp_ref[self.t.clamp(max=self.T - 1)]).norm(dim=-1).mean((1, 2))
            why["limits"] = (kp_err > e_finger) | (terms["err_pos"] > e_pos) | (terms["err_rot"] > e_rot)
        return why

    def step(
        self, action: torch.Tensor, auto_reset: bool = True
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, dict]:
        """action (B, 2A) -> observation (B, O), reward (B,), done (B,), info (tensors).

        With `auto_reset`, finished worlds start a new episode and their observation is its first one.
        """
        action = action.to(self.device, torch.float32).clamp(-1.0, 1.0)
        self._apply(action)
        self.backend.step()
        self.t += 1
        self.steps += 1
        s = self.read()
        unstable = self.backend.unstable()
        terms = self.reward_terms(s, action)
        nonfinite = ~torch.isfinite(terms["reward"])
        reward = torch.where(unstable | nonfinite, -1.0, terms["reward"])
        w = self.rewards.weights
        weighted = torch.stack([getattr(w, k) * terms[k] for k in REWARD_TERMS], dim=-1)
        self.ep_sums += torch.where(torch.isfinite(weighted), weighted, 0.0)
        why = self.terminated(s, terms, unstable)
        why["unstable"] = why["unstable"] | nonfinite
        failed = torch.stack(list(why.values())).any(0)
        done = failed | (self.t >= self.T - 1)
        info = {k: v for k, v in terms.items() if k != "reward"}
        info.update({f"end_{k}": v for k, v in why.items()})
        info.update(
            done=done,
            failed=failed,
            unstable=unstable,
            nonfinite=nonfinite,
            length=self.steps.clone(),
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
        near = torch.stack([s.keypoints[:, i, self._near[i]] for i in range(2)], dim=1)  # (B, 2, nd, 3)
        parts = [
            O.hand_terms(
                s.q, s.qd, s.q_act, self.targets, self._lower, self._upper, s.keypoints, s.wrist, s.obj, self.scales
            ),
            O.object_terms(s.obj, s.obj_vel, self.task.obj[nxt], self.scales),
            (2.0 * t.float() / max(1, self.T - 1) - 1.0)[:, None],
            O.surface_distances(near, s.obj, self.task.probe_points),
            (s.contact_force * self.scales.force).flatten(1),
        ]
        return O.finalize(parts, self.scales.clip)
