"""The batched simulation interface shared by the CPU and the Warp backends.

B worlds of one compiled MjModel. State and inputs are torch tensors that ALIAS the backend's own
memory (no copies): write controls in place (`backend.ctrl[:] = ...`), read state from the views.

Timing of sensors: after `step()`, `sensordata` holds the sensors that MuJoCo computed at the start of
the last physics substep (one substep, 1/120 s, behind the state), on both backends. After `reset()`,
the position-stage sensors of the reset worlds describe their new state.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import TypeVar

import mujoco
import torch

T = TypeVar("T")


class SimBackend(ABC):
    model: mujoco.MjModel
    num_worlds: int
    substeps: int
    device: torch.device
    qpos: torch.Tensor  # (B, nq)
    qvel: torch.Tensor  # (B, nv)
    ctrl: torch.Tensor  # (B, nu)
    qfrc_applied: torch.Tensor  # (B, nv) generalized forces, held over the substeps
    xfrc_applied: torch.Tensor  # (B, nbody, 6) world force and torque at each body's COM
    sensordata: torch.Tensor  # (B, nsensordata)
    mocap_pos: torch.Tensor  # (B, nmocap, 3) world
    mocap_quat: torch.Tensor  # (B, nmocap, 4) wxyz
    eq_active: torch.Tensor  # (B, neq) nonzero: the equality constraint is on

    @abstractmethod
    def step(self) -> None:
        """Advance every world by `substeps` physics steps with the current inputs."""

    @abstractmethod
    def reset(self, mask: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        """Set the state of the worlds in `mask` (B,) to `qpos` (B, nq) / `qvel` (B, nv) rows; others untouched.

        Inputs (ctrl, applied forces) of reset worlds are zeroed; warm starts cleared; sensors refreshed.
        """

    @abstractmethod
    def set_gravity(self, gravity: torch.Tensor) -> None:
        """Gravity (3,) for all worlds or (B, 3) per world, m/s^2."""

    @abstractmethod
    def set_friction_scale(self, scale: torch.Tensor | float) -> None:
        """Scale every geom's sliding friction relative to the model's: a float or (B,) per world."""

    @abstractmethod
    def set_equality(self, solref: torch.Tensor, solimp: torch.Tensor) -> None:
        """Per-world equality constraint softness: solref (B, neq, 2), solimp (B, neq, 5)."""

    @abstractmethod
    def set_dof_damping(self, dofs: torch.Tensor, damping: torch.Tensor) -> None:
        """Per-world joint damping (N s/m | N m s/rad) of the DoFs `dofs` (n,): damping (B, n). Integrated
        implicitly by the implicitfast and Euler integrators, so stiff damping stays stable."""

    @abstractmethod
    def unstable(self) -> torch.Tensor:
        """(B,) bool: worlds whose state is non-finite or whose solver buffers overflowed."""

    @abstractmethod
    def state_dict(self) -> dict[str, torch.Tensor]:
        """Everything the next step depends on (state, inputs, warm starts, sensors), as CPU tensors: with
        `load_state_dict` a run continues bit for bit on the same machine (model parameters excluded)."""

    @abstractmethod
    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        """Restore what `state_dict` returned, in place (the views stay valid)."""

    def buffer_use(self) -> dict[str, float] | None:
        """Contacts and constraint rows in use against fixed per-world buffers (None: no such buffers).
        Reads back to the host: for benchmarks, not for the training loop."""
        return None

    capturable: bool = False  # `capture` records this backend's work into a CUDA graph

    def capture(self, fn: Callable[[], T], warmup: Callable[[], object] | None = None) -> tuple[Callable[[], None], T]:
        """Record `fn()` (torch work and this backend's steps and resets) as one CUDA graph: (replay, result)."""
        raise NotImplementedError(f"{type(self).__name__} cannot record a CUDA graph")

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def nv(self) -> int:
        return self.model.nv
