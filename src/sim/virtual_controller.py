"""Virtual object controllers: soft weld constraints that pull each object part toward its demonstrated pose.

Each part (bottom, top) is welded to a mocap body that is moved along the demonstration, so the controller
is one of MuJoCo's own constraints: solved implicitly with the contacts at every physics substep, stable at
any gain the curriculum starts from, and identical on C MuJoCo and MuJoCo Warp. An explicit PD force held
over a control step cannot do this: once it is stiff enough to hold the object against the hands, it goes
unstable with a light lid.

Per world, the weld's reference acceleration is `-kv * v - kp * r` (MuJoCo's direct solref `(-kp, -kv)`;
r is the pose error, v the part's velocity, so kp is in 1/s^2 and kv in 1/s, mass-normalised like a PD on
the part) and its impedance is `impedance * strength` (strength = kp / kp_init, in [0, 1]). The impedance d
is how much of the object's own dynamics the constraint overrides: a hand force F moves the part by about
(1 - d) / (d * kp) * F / m, so the controller weakens smoothly as the curriculum decays both, and with
zero gains the weld is switched off and the object is free. Gravity compensation, a force at each part's
centre of mass, scales with the strength too, and so does a feed-forward of the hinge's own damping at the
demonstrated hinge rate (a light lid's damping torque would otherwise leak through the weld as a lag).

The weld's damping pulls toward zero velocity (mocap bodies do not move in the solver's eyes), which
makes a moving part lag by kv / kp times its velocity; the mocap target is led by that much.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import torch

from src import quat
from src.rl.curriculum import Gains

PARTS = ("bottom", "top")
MOCAP_PREFIX = "controller/"
WIDTH = 0.001  # m: solimp width; the impedance is constant beyond 1 mm of error


@dataclass(frozen=True)
class ObjectDofs:
    """Where the object lives in a compiled scene (indices into qpos, qvel, bodies, mocap, equalities)."""

    qpos: tuple[int, ...]  # 8: root pos (3), root quat wxyz (4), hinge (1)
    qvel: tuple[int, ...]  # 7: root linear vel (world), angular vel (body frame), hinge rate
    bodies: tuple[int, int]  # bottom, top
    masses: tuple[float, float]
    hinge_damping: float  # passive damping of the hinge DoF
    mocap: tuple[int, int] | None  # mocap index of each part's target, None without controller welds
    welds: tuple[int, int] | None  # equality index of each part's weld

    @classmethod
    def from_model(cls, model: mujoco.MjModel, prefix: str = "object/") -> ObjectDofs:
        root = model.joint(f"{prefix}root")
        hinge = model.joint(f"{prefix}hinge")
        qpos = tuple(range(root.qposadr[0], root.qposadr[0] + 7)) + (int(hinge.qposadr[0]),)
        qvel = tuple(range(root.dofadr[0], root.dofadr[0] + 6)) + (int(hinge.dofadr[0]),)
        bodies = (model.body(f"{prefix}bottom").id, model.body(f"{prefix}top").id)
        masses = tuple(float(model.body_mass[b]) for b in bodies)
        hinge_damping = float(model.dof_damping[hinge.dofadr[0]])
        mocap = welds = None
        if model.nmocap and model.neq:
            try:
                mocap = tuple(int(model.body_mocapid[model.body(MOCAP_PREFIX + p).id]) for p in PARTS)
                welds = tuple(model.equality(MOCAP_PREFIX + p).id for p in PARTS)
            except KeyError:
                mocap = welds = None
        return cls(
            qpos=qpos, qvel=qvel, bodies=bodies, masses=masses, hinge_damping=hinge_damping, mocap=mocap, welds=welds
        )


def add_controller_welds(spec: mujoco.MjSpec, prefix: str = "object/", torque_scale: float = 1.0) -> None:
    """Add a mocap target per object part and a weld from the part to it, inactive until gains are set.

    `torque_scale` weights the welds' rotation rows against their position rows (MuJoCo's torquescale):
    hand torques on a small object turn it far more readily than hand forces move it."""
    for part in PARTS:
        spec.worldbody.add_body(name=MOCAP_PREFIX + part, mocap=True)
        spec.add_equality(
            name=MOCAP_PREFIX + part,
            type=mujoco.mjtEq.mjEQ_WELD,
            objtype=mujoco.mjtObj.mjOBJ_BODY,
            name1=prefix + part,
            name2=MOCAP_PREFIX + part,
            active=False,
            data=_identity_weld(torque_scale),
        )


def _identity_weld(torque_scale: float) -> list[float]:
    """Weld data: anchor (3) 0, relative pose (pos 3, quat 4) identity, then the torque scale."""
    data = [0.0] * mujoco.mjNEQDATA
    data[6], data[10] = 1.0, torque_scale
    return data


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


def part_gains(gains: Gains) -> tuple[torch.Tensor, torch.Tensor]:
    """(B, 7) per-DoF gains -> kp, kv (B, 2) per part: the base's mean for the bottom, the hinge's for the top."""
    kp = torch.stack((gains.kp[:, :6].mean(1), gains.kp[:, 6]), dim=1)
    kv = torch.stack((gains.kv[:, :6].mean(1), gains.kv[:, 6]), dim=1)
    return kp, kv


def weld_parameters(gains: Gains, impedance: float) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
    """-> solref (B, 2, 2) direct (-kp, -kv), solimp (B, 2, 5) constant impedance, active (B, 2) bool, and
    the lead (B, 2, 1) s of the mocap targets: kv / kp, the lag the weld's damping would leave."""
    kp, kv = part_gains(gains)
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


def hinge_feedforward(hinge_rate: torch.Tensor, strength: torch.Tensor, dofs: ObjectDofs) -> torch.Tensor:
    """(B, 1) generalised force on the hinge cancelling `strength` (B, 1) of its damping at `hinge_rate` (B, 1)."""
    return strength * dofs.hinge_damping * hinge_rate
