"""Batched simulation backends behind one interface: MuJoCo Warp on the GPU, C MuJoCo on the CPU.

`make_backend(model, num_worlds, sim_cfg, device)` picks by `sim.backend` (auto: warp when CUDA is
visible, else cpu). Both expose the same torch views and methods (see `base.SimBackend`).
"""

from __future__ import annotations

import mujoco
import numpy as np
import torch

from src.sim.backends.base import SimBackend
from src.sim.backends.cpu import CpuBackend
from src.sim.settings import BACKENDS


def resolve_backend(name: str) -> str:
    """auto -> warp when a CUDA device is visible, else cpu."""
    if name == "auto":
        return "warp" if torch.cuda.is_available() else "cpu"
    if name not in BACKENDS:
        raise ValueError(f"sim.backend '{name}' is not one of {', '.join(BACKENDS)}")
    return name


def make_backend(
    model: mujoco.MjModel,
    num_worlds: int,
    backend: str = "auto",
    substeps: int = 1,
    device: str | None = None,
    qpos_init: np.ndarray | None = None,
    **options,
) -> SimBackend:
    """Create the backend for `model` with `num_worlds` worlds, stepping `substeps` physics steps per step().

    `qpos_init` (nq,), Warp only: where the worlds start before the first reset. MuJoCo Warp steps every world
    once when it captures its CUDA graph, and from the model's qpos0 (zero joint angles) that can pile up more
    contacts than the pool holds. The C backend steps nothing before a reset and ignores it. (Don't write a
    pose into `model.qpos0` instead: hinge and slide joints measure from it.)
    """
    name = resolve_backend(backend)
    if name == "cpu":
        return CpuBackend(model, num_worlds, substeps=substeps, **options)
    from src.sim.backends.warp import WarpBackend  # warp and mujoco_warp load only when they are used

    return WarpBackend(model, num_worlds, substeps=substeps, device=device, qpos_init=qpos_init, **options)


__all__ = ["SimBackend", "make_backend", "resolve_backend"]
