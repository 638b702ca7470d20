"""The legacy weld controller (`env.virtual_controller.kind=weld`, preset `method=ours_weld`), off by default.

Before the reference's PD controller (src/sim/virtual_controller.py) the project held each object part
(bottom, top) with a soft weld to a mocap body moved along the demonstration: one of MuJoCo's own
constraints, solved implicitly with the contacts. Per world the weld's reference acceleration is
`-kv v - kp r` (MuJoCo's direct solref `(-kp, -kv)`, mass-normalised: kp in 1/s^2, kv in 1/s) and its
impedance is `impedance * strength` (strength = kp / kp_init). MuJoCo scales a direct solref by the
impedance d (stiffness by 1/d^2, damping by 1/d), so a steady hand force F on a part of mass m moves it by
about (1 - d) d F / (m kp): 2 mm for 5 N on 0.35 kg at full strength. Gravity compensation at each part's
centre of mass scales with the strength, and so does a feed-forward of the hinge's own damping at the
demonstrated hinge rate. The welds' damping pulls toward zero velocity, which would leave a moving part
kv / kp times its velocity behind; the mocap target is led by that much.

Unlike the reference's controller this one carries the object's weight and holds it within millimetres
whatever the hands do, so for most of a curriculum no hand action changes the task reward.
"""

from __future__ import annotations

import mujoco
import numpy as np
import torch

from src import quat
from src.sim.backends.base import SimBackend
from src.sim.virtual_controller import Gains, ObjectDofs

PARTS = ("bottom", "top")
MOCAP_PREFIX = "controller/"
WIDTH = 0.001  # m: solimp width; the impedance is constant beyond 1 mm of error


def add_controller_welds(spec: mujoco.MjSpec, prefix: str = "object/", torque_scale: float = 1.0) -> None:
    """Add a mocap target per object part and a weld from the part to it, inactive until gains are set.

    `torque_scale` weights the welds' rotation rows against their position rows (MuJoCo's torquescale)."""
    for part in PARTS:
        spec.worldbody.add_body(name=MOCAP_PREFIX + part, mocap=True)
        data = [0.0] * mujoco.mjNEQDATA  # anchor 0, relative pose identity, then the torque scale
        data[6], data[10] = 1.0, torque_scale
        spec.add_equality(
            name=MOCAP_PREFIX + part,
            type=mujoco.mjtEq.mjEQ_WELD,
            objtype=mujoco.mjtObj.mjOBJ_BODY,
            name1=prefix + part,
            name2=MOCAP_PREFIX + part,
            active=False,
            data=data,
        )


def weld_indices(model: mujoco.MjModel) -> tuple[tuple[int, int], tuple[int, int]]:
    """(mocap index, equality index) of each part's weld; KeyError when the scene has none."""
    mocap = tuple(int(model.body_mocapid[model.body(MOCAP_PREFIX + p).id]) for p in PARTS)
    welds = tuple(model.equality(MOCAP_PREFIX + p).id for p in PARTS)
    return mocap, welds


def part_poses(model: mujoco.MjModel, states: np.ndarray, dofs: ObjectDofs) -> np.ndarray:
    """(T, 8) object states -> (T, 2, 7) world pose (pos, quat wxyz) of each part's body frame."""
    data = mujoco.MjData(model)
    out = np.zeros((len(states), 2, 7))
    for t, s in enumerate(np.asarray(states, np.float64)):
        data.qpos[list(dofs.qpos)] = s
        mujoco.mj_kinematics(model, data)
        for i, b in enumerate(dofs.bodies):
            out[t, i, :3], out[t, i, 3:] = data.xpos[b], data.xquat[b]
    return out


def pose_velocity(poses: torch.Tensor, dt: float) -> torch.Tensor:
    """(T, P, 7) poses -> (T, P, 6) linear and angular (world) velocity, central differences."""
    T = poses.shape[0]
    if T < 2:
        return poses.new_zeros(*poses.shape[:-1], 6)
    nxt, prv = torch.cat((poses[1:], poses[-1:])), torch.cat((poses[:1], poses[:-1]))
    span = torch.full((T, 1, 1), 2 * dt, device=poses.device)
    span[0] = span[-1] = dt
    lin = (nxt[..., :3] - prv[..., :3]) / span
    ang = quat.to_axis_angle(quat.mul(nxt[..., 3:], quat.conj(prv[..., 3:]))) / span
    return torch.cat((lin, ang), dim=-1)


def weld_parameters(gains: Gains, impedance: float) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
    """-> solref (B, 2, 2) direct (-kp, -kv), solimp (B, 2, 5) constant impedance, active (B, 2) bool, and
    the lead (B, 2, 1) s of the mocap targets: kv / kp, the lag the weld's damping would leave.
    The bottom takes the mean of the base DoFs' gains, the top the hinge's."""
    kp = torch.stack((gains.kp[:, :6].mean(1), gains.kp[:, 6]), dim=1)  # (B, 2)
    kv = torch.stack((gains.kv[:, :6].mean(1), gains.kv[:, 6]), dim=1)
    active = kp > 0
    solref = torch.stack((-kp, -kv), dim=-1)
    d = (impedance * gains.strength).clamp(1e-4, 0.9999).expand_as(kp)  # (B, 2)
    width = torch.full_like(d, WIDTH)
    solimp = torch.stack((d, d, width, torch.full_like(d, 0.5), torch.full_like(d, 2.0)), dim=-1)
    lead = torch.where(active, kv / kp.clamp(min=1e-6), 0.0)[..., None]
    return solref, solimp, active, lead


def mocap_targets(poses: torch.Tensor, velocity: torch.Tensor, lead: torch.Tensor) -> torch.Tensor:
    """Targets (B, 2, 7) for parts at `poses` (B, 2, 7) moving at `velocity` (B, 2, 6), led by `lead` (B, 2, 1) s."""
    pos = poses[..., :3] + lead * velocity[..., :3]
    rot = quat.mul(quat.from_axis_angle(lead * velocity[..., 3:]), poses[..., 3:])
    return torch.cat((pos, rot), dim=-1)


def gravity_compensation(gravity: torch.Tensor, strength: torch.Tensor, dofs: ObjectDofs) -> torch.Tensor:
    """(B, 2, 3) world forces at the COM of [bottom, top] cancelling `strength` (B, 1) of gravity (3,)."""
    m = gravity.new_tensor(dofs.masses)  # (2,)
    return -strength[:, :, None] * m[None, :, None] * gravity.view(-1, 1, 3)


class WeldController:
    """Moves the weld targets along the demo and sets their softness, gravity compensation and hinge feed-forward."""

    kind = "weld"

    def __init__(
        self,
        backend: SimBackend,
        dofs: ObjectDofs,
        targets: torch.Tensor,
        hinge_rate: torch.Tensor,
        dt: float,
        impedance: float,
    ):
        """`targets` (T, 8) demo states; `hinge_rate` (T,) the demonstrated hinge velocity; `dt` s per frame."""
        self.backend, self.dofs, self.impedance = backend, dofs, impedance
        dev = backend.device
        mocap, welds = weld_indices(backend.model)
        self._mocap, self._welds = torch.as_tensor(mocap, device=dev), torch.as_tensor(welds, device=dev)
        self._bodies = torch.as_tensor(dofs.bodies, device=dev)
        self._hinge = torch.as_tensor(dofs.qvel[6:], device=dev)
        poses = part_poses(backend.model, targets.cpu().numpy(), dofs)
        self._poses = torch.as_tensor(poses, dtype=torch.float32, device=dev)  # (T, 2, 7)
        self._vel = pose_velocity(self._poses, dt)  # (T, 2, 6)
        self._hinge_rate = hinge_rate.to(dev).reshape(-1, 1)  # (T, 1)
        self.gravity = torch.tensor(backend.model.opt.gravity, dtype=torch.float32, device=dev)
        self.set_gains(Gains.zeros(backend.num_worlds, dev))

    def set_gains(self, gains: Gains) -> None:
        b, B = self.backend, self.backend.num_worlds
        self.gains = gains
        solref, solimp, active, self._lead = weld_parameters(gains, self.impedance)
        self._on = active.to(b.eq_active.dtype)
        ref = torch.as_tensor(b.model.eq_solref, dtype=torch.float32, device=b.device).repeat(B, 1, 1)
        imp = torch.as_tensor(b.model.eq_solimp, dtype=torch.float32, device=b.device).repeat(B, 1, 1)
        ref[:, self._welds], imp[:, self._welds] = solref, solimp
        b.set_equality(ref, imp)

    def apply(self, frame: torch.Tensor) -> None:
        """Move the targets to the demo state of `frame` (B,) long."""
        b = self.backend
        target = mocap_targets(self._poses[frame], self._vel[frame], self._lead)  # (B, 2, 7)
        b.mocap_pos[:, self._mocap] = target[..., :3].to(b.mocap_pos.dtype)
        b.mocap_quat[:, self._mocap] = target[..., 3:].to(b.mocap_quat.dtype)
        b.eq_active[:, self._welds] = self._on  # every step: a reset clears it
        g = gravity_compensation(self.gravity, self.gains.strength, self.dofs)
        b.xfrc_applied[:, self._bodies, :3] = g.to(b.xfrc_applied.dtype)
        f = self.gains.strength * self.dofs.hinge_damping * self._hinge_rate[frame]  # (B, 1)
        b.qfrc_applied[:, self._hinge] = f.to(b.qfrc_applied.dtype)
