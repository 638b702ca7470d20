"""Batched forward kinematics of one robot hand side with pytorch-kinematics, plus point Jacobians.

The chain is built from the side's committed MJCF (`SideModel.mjcf`) with `pk.build_chain_from_mjcf`.
pytorch-kinematics always computes every frame of the tree, and every MJCF site is a frame, so the
chain used by the optimiser drops the sites it does not need (a hand has 30-60 of them): that halves the
number of frames and more than halves the cost of one batched FK on the CPU. Bodies keep their names as
frame names, so link origins are addressed by link name; a site keeps its own name.

pytorch-kinematics does not apply mimic couplings: FK takes all J joints of `SideModel.joints` (which is
also the chain's joint order, checked here), so callers expand the independent joints first
(`SideModel.expand_mimic`), and `HandKinematics.jacobian` maps joint columns back to the independent ones.

Point Jacobians are geometric: for a point p on a link below joint j with world axis z_j through o_j,
dp/dq_j = z_j x (p - o_j) (hinge) or z_j (slide). pk's own analytic backward uses the same quantities.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pytorch_kinematics as pk
import pytorch_kinematics.mjcf as pk_mjcf
import torch

from src.sim.handmodel import SideModel

# pytorch-kinematics 0.10 keys its joint-type table by the `mjtJoint` enum, but MuJoCo 4 returns joint
# types as numpy ints, which do not compare equal to the enum: the lookup fails for every joint. Keying
# the same table by plain ints works with both (the parser reads it at call time).
pk_mjcf.JOINT_TYPE_MAP = {int(mujoco.mjtJoint.mjJNT_HINGE): "revolute", int(mujoco.mjtJoint.mjJNT_SLIDE): "prismatic"}

_SITE = re.compile(r'<site\b[^>]*\bname="([^"]+)"[^>]*/>')


def mjcf_text(side: SideModel, keep_sites: Sequence[str] | None = None) -> str:
    """The side's MJCF, with only the sites in `keep_sites` (all of them when None)."""
    text = side.mjcf.read_text()
    if keep_sites is None:
        return text
    keep = set(keep_sites)
    return _SITE.sub(lambda m: m.group(0) if m.group(1) in keep else "", text)


def build_chain(side: SideModel, keep_sites: Sequence[str] | None = (), dtype=torch.float64, device="cpu") -> pk.Chain:
    """pytorch-kinematics chain of a side (sites pruned to `keep_sites`; None keeps all)."""
    keep = None if keep_sites is None else tuple(sorted(keep_sites))
    chain = _cached_chain(str(side.mjcf), side.mjcf.stat().st_mtime_ns, keep, dtype, str(device))
    names = list(chain.get_joint_parameter_names())
    if names != list(side.joints):
        raise ValueError(f"{side.mjcf}: pytorch-kinematics joint order {names} differs from the model's {side.joints}")
    return chain


@functools.lru_cache(maxsize=64)
def _cached_chain(path: str, mtime: int, keep: tuple[str, ...] | None, dtype: torch.dtype, device: str) -> pk.Chain:
    """Parsing the MJCF is a good part of a short run: chains are kept per (file, version, sites, dtype, device)."""
    text = Path(path).read_text()
    if keep is not None:
        text = _SITE.sub(lambda m: m.group(0) if m.group(1) in set(keep) else "", text)
    return pk.build_chain_from_mjcf(text).to(dtype=dtype, device=device)


def mimic_matrix(side: SideModel) -> np.ndarray:
    """(J, A) d q_all / d q_act: 1 for independent joints, the multiplier for mimic joints."""
    E = np.zeros((side.dof, side.num_actions))
    E[side.actuated_idx, np.arange(side.num_actions)] = 1.0
    if len(side.mimic_idx):
        E[side.mimic_idx, side.mimic_parent_idx] = side.mimic_mult
    return E


@dataclass
class HandKinematics:
    """FK of selected frames (link origins or sites) of one side, batched over configurations."""

    side: SideModel
    frames: tuple[str, ...]  # (F,) frame names whose positions are returned
    dtype: torch.dtype = torch.float64
    device: str | torch.device = "cpu"

    def __post_init__(self) -> None:
        all_sites = set(_SITE.findall(self.side.mjcf.read_text()))
        sites = [f for f in self.frames if f in all_sites]
        self.chain = build_chain(self.side, sites, self.dtype, self.device)
        missing = [f for f in self.frames if f not in self.chain.frame_to_idx]
        if missing:
            raise ValueError(f"{self.side.mjcf}: no body or site '{missing[0]}'")
        idx = [self.chain.frame_to_idx[f] for f in self.frames]
        c, dev = self.chain, self.device
        self.frame_idx = torch.as_tensor(idx, device=dev)  # (F,)
        self.dof_frame = c._dof_frame_indices.to(dev)  # (J,) frame moved by each joint
        self.axes = c.axes.to(device=dev, dtype=self.dtype)  # (J, 3) joint axes in their frames
        self.revolute = c._dof_is_revolute.to(dev)  # (J,)
        self.ancestor = c._dof_ancestor_mask.to(device=dev, dtype=self.dtype)[:, idx].T.contiguous()  # (F, J)
        self.E = torch.as_tensor(mimic_matrix(self.side), dtype=self.dtype, device=dev)  # (J, A)

    def transforms(self, q: torch.Tensor) -> torch.Tensor:
        """q (B, J) all joints -> (nframes, B, 4, 4) world transforms of every chain frame."""
        return self.chain.forward_kinematics_tensor(q.to(self.dtype))

    def positions(self, q: torch.Tensor) -> torch.Tensor:
        """q (B, J) -> (B, F, 3) world positions of `frames`."""
        return self.transforms(q)[self.frame_idx, :, :3, 3].transpose(0, 1)

    def positions_and_jacobian(self, q: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """q (B, J) -> positions (B, F, 3) and d positions / d q_act (B, F, 3, A) (mimic folded in)."""
        T = self.transforms(q)  # (nframes, B, 4, 4)
        p = T[self.frame_idx, :, :3, 3].transpose(0, 1)  # (B, F, 3)
        Tj = T[self.dof_frame]  # (J, B, 4, 4)
        z = (Tj[:, :, :3, :3] @ self.axes[:, None, :, None]).squeeze(-1).transpose(0, 1)  # (B, J, 3)
        o = Tj[:, :, :3, 3].transpose(0, 1)  # (B, J, 3)
        lever = p[:, :, None, :] - o[:, None, :, :]  # (B, F, J, 3)
        rot = torch.cross(z[:, None].expand_as(lever), lever, dim=-1)  # (B, F, J, 3)
        cols = torch.where(self.revolute[None, None, :, None], rot, z[:, None].expand_as(lever))
        cols = cols * self.ancestor[None, :, :, None]  # (B, F, J, 3)
        jac = torch.einsum("bfjc,ja->bfca", cols, self.E)  # (B, F, 3, A)
        return p, jac

    def frame_pose(self, q: torch.Tensor, name: str) -> torch.Tensor:
        """q (B, J) -> (B, 4, 4) world transform of one chain frame."""
        return self.transforms(q)[self.chain.frame_to_idx[name]]
