"""The weld-based virtual object controller on C MuJoCo: it holds against a push, weakens with its strength,
is off at zero gains, and its lead cancels the lag behind a moving target."""

from __future__ import annotations

import mujoco
import numpy as np
import torch
from fabricate import BOX_XML

from src.rl.curriculum import Gains
from src.sim import virtual_controller as VC
from src.sim.backends.cpu import CpuBackend

START = np.array([0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.3])  # in the air, lid open by 0.3 rad


def box_backend(B: int, torque_scale: float = 1.0) -> tuple[CpuBackend, VC.ObjectDofs]:
    spec = mujoco.MjSpec.from_string(BOX_XML)
    VC.add_controller_welds(spec, prefix="", torque_scale=torque_scale)
    model = spec.compile()
    model.opt.timestep = 1 / 120
    dofs = VC.ObjectDofs.from_model(model, prefix="")
    backend = CpuBackend(model, B, substeps=2)
    qpos = torch.as_tensor(model.qpos0).repeat(B, 1)
    qpos[:, list(dofs.qpos)] = torch.as_tensor(START)
    backend.reset(torch.ones(B, dtype=torch.bool), qpos, torch.zeros(B, model.nv))
    return backend, dofs


def gains(strength: list[float], kp0: float = 2500.0, kv0: float = 100.0) -> Gains:
    s = torch.tensor(strength)[:, None]
    return Gains(kp0 * s.expand(-1, 7), kv0 * s.expand(-1, 7), s)


def hold(
    backend, dofs, g: Gains, steps: int, push: float = 0.0, speed: float = 0.0, twist: float = 0.0
) -> torch.Tensor:
    """Drive the welds toward START (moving along x at `speed` m/s) under a `push` N force along y and a
    `twist` N m torque about z; -> (B,) final distance of the bottom from its target."""
    B = backend.num_worlds
    solref, solimp, active, lead = VC.weld_parameters(g, impedance=0.9)
    backend.set_equality(solref, solimp)
    poses = torch.as_tensor(VC.part_poses(backend.model, START[None], dofs), dtype=torch.float32)  # (1, 2, 7)
    gravity = torch.tensor(backend.model.opt.gravity, dtype=torch.float32)
    dt = 2 * backend.model.opt.timestep
    vel = torch.zeros(B, 2, 6)
    vel[..., 0] = speed
    for k in range(steps):
        pose = poses.expand(B, -1, -1).clone()
        pose[..., 0] += speed * dt * (k + 1)
        target = VC.mocap_targets(pose, vel, lead)
        backend.mocap_pos[:, list(dofs.mocap)] = target[..., :3].double()
        backend.mocap_quat[:, list(dofs.mocap)] = target[..., 3:].double()
        backend.eq_active[:, list(dofs.welds)] = active.double()
        backend.xfrc_applied[:, list(dofs.bodies), :3] = VC.gravity_compensation(gravity, g.strength, dofs).double()
        backend.xfrc_applied[:, dofs.bodies[0], 1] += push
        backend.xfrc_applied[:, dofs.bodies[0], 5] = twist
        backend.step()
    return (backend.qpos[:, list(dofs.qpos[:3])].float() - pose[:, 0, :3]).norm(dim=-1)


def test_weld_holds_against_a_push_and_weakens_with_strength():
    backend, dofs = box_backend(3)
    off = hold(backend, dofs, gains([1.0, 0.4, 0.1]), steps=60, push=5.0)
    assert off[0] < 1e-3, off  # 5 N on a 0.35 kg object: under a millimetre at full strength
    assert off[0] < off[1] < off[2], off  # the same push moves it further as the curriculum decays
    assert off[2] > 0.01, off


def test_zero_gains_switch_the_welds_off():
    backend, dofs = box_backend(1)
    g = gains([0.0])
    assert not VC.weld_parameters(g, 0.9)[2].any()
    off = hold(backend, dofs, g, steps=30)
    assert off[0] > 0.3  # 0.5 s of free fall: about 1.2 m


def test_lead_cancels_the_lag_behind_a_moving_target():
    backend, dofs = box_backend(1)
    off = hold(backend, dofs, gains([1.0]), steps=60, speed=0.3)
    assert off[0] < 4e-3, off  # at 0.3 m/s; without the lead it trails by 8.4 mm


def test_torque_scale_stiffens_the_rotation_rows():
    turned = []
    for scale in (1.0, 5.0):
        backend, dofs = box_backend(1, torque_scale=scale)
        hold(backend, dofs, gains([0.5]), steps=60, twist=0.25)
        w = backend.qpos[0, dofs.qpos[3]].abs().clamp(max=1.0)
        turned.append(float(2 * torch.arccos(w)))
    assert turned[1] < 0.2 * turned[0], turned  # a 0.25 N m twist at half strength
