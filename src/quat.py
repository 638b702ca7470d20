"""Quaternion helpers on torch tensors, w-x-y-z order (MuJoCo's), batched over leading dims.

Shapes: quaternions (..., 4), vectors (..., 3), angles (...). All functions broadcast.
"""

from __future__ import annotations

import torch


def mul(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Hamilton product a * b."""
    aw, ax, ay, az = a.unbind(-1)
    bw, bx, by, bz = b.unbind(-1)
    return torch.stack(
        (
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ),
        dim=-1,
    )


def conj(q: torch.Tensor) -> torch.Tensor:
    # no constant tensor: a host-to-device copy inside a captured CUDA graph is not allowed
    return torch.cat((q[..., :1], -q[..., 1:]), dim=-1)


def rotate(q: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
    """Rotate vectors v (..., 3) by unit quaternions q (..., 4)."""
    shape = torch.broadcast_shapes(q.shape[:-1], v.shape[:-1])
    q, v = q.expand(*shape, 4), v.expand(*shape, 3)
    w, u = q[..., :1], q[..., 1:]
    t = 2.0 * torch.linalg.cross(u, v, dim=-1)
    return v + w * t + torch.linalg.cross(u, t, dim=-1)


def from_axis_angle(axis_angle: torch.Tensor) -> torch.Tensor:
    """Rotation vector (..., 3) (axis * angle, rad) -> unit quaternion (..., 4)."""
    angle = axis_angle.norm(dim=-1, keepdim=True)
    half = 0.5 * angle
    # sin(x/2)/x -> 1/2 as x -> 0
    scale = torch.where(angle > 1e-8, torch.sin(half) / angle.clamp_min(1e-8), 0.5 - angle**2 / 48.0)
    return torch.cat((torch.cos(half), axis_angle * scale), dim=-1)


def to_axis_angle(q: torch.Tensor) -> torch.Tensor:
    """Unit quaternion (..., 4) -> rotation vector (..., 3) with angle in [0, pi]."""
    q = torch.where(q[..., :1] < 0, -q, q)  # shortest rotation
    s = q[..., 1:].norm(dim=-1, keepdim=True)
    angle = 2.0 * torch.atan2(s, q[..., :1])
    scale = torch.where(s > 1e-8, angle / s.clamp_min(1e-8), 2.0 + s**2 / 3.0)
    return q[..., 1:] * scale


def angle_between(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Rotation angle (rad, [0, pi]) between orientations a and b: 2 acos(|<a, b>|)."""
    dot = (a * b).sum(-1).abs().clamp(max=1.0)
    return 2.0 * torch.acos(dot)


def about_axis(axis: torch.Tensor | tuple[float, float, float], angle: torch.Tensor) -> torch.Tensor:
    """Quaternion (..., 4) rotating by `angle` (...) about the unit `axis` (3,): a tensor, or three floats
    (no constant tensor on the device, so it may run inside a captured CUDA graph)."""
    if isinstance(axis, torch.Tensor):
        return from_axis_angle(angle[..., None] * axis)
    return from_axis_angle(torch.stack([angle * a for a in axis], dim=-1))
