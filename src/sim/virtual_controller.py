"""The virtual object controller: a PD force on each of the object's 7 DoFs toward the next demo frame.

As the reference release drives it (its `--actuate_object`): the object is a free base and a hinge, 7 DoFs
(3 translations, 3 rotations, the hinge), and every control step each DoF is pulled toward the demo state of
the frame the step moves to by

    f = clip(kp (q* - q) - kv qdot, -force, force)          per DoF, per world

in physical units: kp in N/m on the translations and N m/rad on the rotations and the hinge, kv in N s/m and
N m s/rad, the limit in N and N m. Gravity stays on and nothing compensates it, so an object of mass m held
by the controller alone sags by m g / kp (12 cm for 1 kg at kp 80) and the hands must carry its weight,
while a light lid and the object's orientation follow the demo almost rigidly until kp has decayed far.

DoF coordinates are MuJoCo's own: the translation error is world-frame, the rotation error is the rotation
vector from the current to the target orientation in the body frame (the free joint's angular DoFs are
body-frame), the hinge error is the angle difference.

Integration: the damping -kv qdot is MuJoCo's own joint damping (`dof_damping`, per world), which the
implicit-in-velocity integrators (implicitfast, euler) treat implicitly at every substep; an explicit
damping force of 5 N m s/rad on a lid of 1e-4 kg m^2 would blow up at a 1/120 s step. The stiffness part
is an applied generalised force computed from the state at the start of the control step and held over
its substeps, with the force limit applied to the whole PD force: the applied part is
clip(kp e - kv v, -F, F) + kv v, so that with the damper's -kv v the net force is the clipped PD force.
With kv/kp about 1/16 s this is stable for any inertia (the explicit step needs dt kp / kv < 2).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import mujoco
import torch

from src import quat
from src.sim.backends.base import SimBackend

NDOF = 7  # 3 translations (world), 3 rotations (body frame), the hinge


@dataclass
class Gains:
    """Controller gains per world and object DoF. PD: physical units (N/m | N m/rad, N s/m | N m s/rad, N | N m).

    The legacy weld controller (src/sim/weld_controller.py) reads kp and kv as mass-normalised (1/s^2, 1/s)
    and `strength` (kp relative to its initial value) for its impedance and gravity compensation."""

    kp: torch.Tensor  # (B, 7)
    kv: torch.Tensor  # (B, 7)
    force: torch.Tensor  # (B, 7) limit of |f| per DoF
    strength: torch.Tensor  # (B, 1)

    @classmethod
    def zeros(cls, num_worlds: int, device: torch.device | str = "cpu") -> Gains:
        z = torch.zeros(num_worlds, NDOF, device=device)
        return cls(z, z.clone(), z.clone(), torch.zeros(num_worlds, 1, device=device))


@dataclass(frozen=True)
class ObjectDofs:
    """Where the object lives in a compiled scene (indices into qpos, qvel and bodies)."""

    qpos: tuple[int, ...]  # 8: root pos (3), root quat wxyz (4), hinge (1)
    qvel: tuple[int, ...]  # 7: root linear vel (world), angular vel (body frame), hinge rate
    bodies: tuple[int, int]  # bottom, top
    masses: tuple[float, float]
    hinge_damping: float  # passive damping of the hinge DoF

    @classmethod
    def from_model(cls, model: mujoco.MjModel, prefix: str = "object/") -> ObjectDofs:
        root = model.joint(f"{prefix}root")
        hinge = model.joint(f"{prefix}hinge")
        qpos = tuple(range(root.qposadr[0], root.qposadr[0] + 7)) + (int(hinge.qposadr[0]),)
        qvel = tuple(range(root.dofadr[0], root.dofadr[0] + 6)) + (int(hinge.dofadr[0]),)
        bodies = (model.body(f"{prefix}bottom").id, model.body(f"{prefix}top").id)
        masses = tuple(float(model.body_mass[b]) for b in bodies)
        return cls(qpos, qvel, bodies, masses, float(model.dof_damping[hinge.dofadr[0]]))

    @property
    def mass(self) -> float:
        return sum(self.masses)


def dof_error(obj: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """(B, 8) state and target (pos, quat wxyz, hinge) -> (B, 7) error q* - q in DoF coordinates."""
    pos = target[:, :3] - obj[:, :3]
    rot = quat.to_axis_angle(quat.mul(quat.conj(obj[:, 3:7]), target[:, 3:7]))  # body frame
    return torch.cat((pos, rot, target[:, 7:] - obj[:, 7:]), dim=-1)


def pd_force(error: torch.Tensor, velocity: torch.Tensor, gains: Gains) -> torch.Tensor:
    """(B, 7) error and DoF velocity -> (B, 7) the reference's PD force clip(kp e - kv v, -force, force)."""
    f = gains.kp * error - gains.kv * velocity
    return torch.maximum(torch.minimum(f, gains.force), -gains.force)


class PDController:
    """Writes the PD force of the demo target into a backend every control step (see the module docstring)."""

    kind = "pd"

    def __init__(self, backend: SimBackend, dofs: ObjectDofs, targets: torch.Tensor):
        """`targets` (T, 8): the demo state of each frame (pos, quat wxyz, hinge)."""
        self.backend, self.dofs = backend, dofs
        dev = backend.device
        self.targets = targets.to(dev)
        self._qpos = torch.as_tensor(dofs.qpos, device=dev)
        self._qvel = torch.as_tensor(dofs.qvel, device=dev)
        base = torch.as_tensor(backend.model.dof_damping[list(dofs.qvel)], dtype=torch.float32, device=dev)
        self._base_damping = base  # (7,) the object's own passive damping (the hinge's)
        self.gains = Gains.zeros(backend.num_worlds, dev)
        self.set_gains(self.gains)

    def set_gains(self, gains: Gains) -> None:
        """Copied into the controller's own tensors (a captured rollout reads their addresses)."""
        for f in dataclasses.fields(Gains):
            getattr(self.gains, f.name).copy_(getattr(gains, f.name))
        self.backend.set_dof_damping(self._qvel, self._base_damping + gains.kv)

    def apply(self, frame: torch.Tensor) -> torch.Tensor:
        """Pull toward the demo state of `frame` (B,) long; returns the PD force (B, 7) it applies."""
        b = self.backend
        obj, vel = b.qpos[:, self._qpos].float(), b.qvel[:, self._qvel].float()
        f = pd_force(dof_error(obj, self.targets[frame]), vel, self.gains)
        b.qfrc_applied[:, self._qvel] = (f + self.gains.kv * vel).to(b.qfrc_applied.dtype)
        return f
