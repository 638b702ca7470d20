"""Virtual object controllers: PD forces on the object's 6 base DoF and its hinge toward the demo.

Gains are mass-normalised (kp in 1/s^2, kv in 1/s): the generalised force on DoF i is
    f_i = M_ii * clip(kp_i * e_i + kv_i * (v*_i - v_i), -a_max, a_max)
with M_ii the object's joint-space inertia at rest, e the error to the target (position in world
frame, rotation as a rotation vector in the body frame, hinge angle) and v* the demonstrated velocity,
so one set of gains behaves alike on a 5 g lid and a 1 kg box, and the explicit force stays stable at
the control rate (kp dt^2 << 1). Two feed-forward terms scale with the controller's strength
(kp / kp_init): gravity compensation, through forces at each part's centre of mass, and the joint damping
at the demonstrated velocity (a light lid's hinge damping would otherwise dominate its mass-normalised
PD force). With all gains zero the object is free: no force at all is applied.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import torch

from src import quat
from src.rl.curriculum import Gains


@dataclass(frozen=True)
class ObjectDofs:
    """Where the object lives in a compiled scene (indices into qpos, qvel, bodies)."""

    qpos: tuple[int, ...]  # 8: root pos (3), root quat wxyz (4), hinge (1)
    qvel: tuple[int, ...]  # 7: root linear vel (world), angular vel (body frame), hinge rate
    bodies: tuple[int, int]  # bottom, top
    inertia: tuple[float, ...]  # (7,) diagonal of the joint-space inertia at qpos0
    damping: tuple[float, ...]  # (7,) passive joint damping
    masses: tuple[float, float]

    @classmethod
    def from_model(cls, model: mujoco.MjModel, prefix: str = "object/") -> ObjectDofs:
        root = model.joint(f"{prefix}root")
        hinge = model.joint(f"{prefix}hinge")
        qpos = tuple(range(root.qposadr[0], root.qposadr[0] + 7)) + (int(hinge.qposadr[0]),)
        qvel = tuple(range(root.dofadr[0], root.dofadr[0] + 6)) + (int(hinge.dofadr[0]),)
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        full = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, full)
        inertia = tuple(float(full[i, i]) for i in qvel)
        bodies = (model.body(f"{prefix}bottom").id, model.body(f"{prefix}top").id)
        masses = tuple(float(model.body_mass[b]) for b in bodies)
        damping = tuple(float(model.dof_damping[i]) for i in qvel)
        return cls(qpos=qpos, qvel=qvel, bodies=bodies, inertia=inertia, damping=damping, masses=masses)


def object_state(qpos: torch.Tensor, dofs: ObjectDofs) -> torch.Tensor:
    """(B, nq) -> (B, 8) object pos, quat wxyz, hinge."""
    return qpos[:, list(dofs.qpos)]


def pd_forces(
    qpos: torch.Tensor,
    qvel: torch.Tensor,
    target: torch.Tensor,
    target_vel: torch.Tensor,
    gains: Gains,
    dofs: ObjectDofs,
    max_accel: torch.Tensor,
) -> torch.Tensor:
    """Generalised PD forces (B, 7) on the object DoFs.

    qpos (B, nq), qvel (B, nv); target (B, 8) pos/quat/hinge; target_vel (B, 7) = linear (world),
    angular (world), hinge rate; max_accel (7,) acceleration limit per DoF.
    """
    s = object_state(qpos, dofs)  # (B, 8)
    v = qvel[:, list(dofs.qvel)]  # (B, 7)
    q = s[:, 3:7]
    e_pos = target[:, :3] - s[:, :3]
    e_rot = quat.to_axis_angle(quat.mul(quat.conj(q), target[:, 3:7]))  # body frame
    e_hinge = target[:, 7:] - s[:, 7:]
    w_target = quat.rotate(quat.conj(q), target_vel[:, 3:6])  # world -> body frame
    v_target = torch.cat((target_vel[:, :3], w_target, target_vel[:, 6:]), dim=-1)
    acc = gains.kp * torch.cat((e_pos, e_rot, e_hinge), dim=-1) + gains.kv * (v_target - v)
    acc = torch.maximum(torch.minimum(acc, max_accel), -max_accel)
    return acc * acc.new_tensor(dofs.inertia) + gains.strength * acc.new_tensor(dofs.damping) * v_target


def gravity_compensation(gravity: torch.Tensor, strength: torch.Tensor, dofs: ObjectDofs) -> torch.Tensor:
    """(B, 2, 3) world forces at the COM of [bottom, top] cancelling `strength` (B, 1) of gravity (3,)."""
    m = gravity.new_tensor(dofs.masses)  # (2,)
    return -strength[:, :, None] * m[None, :, None] * gravity.view(-1, 1, 3)
