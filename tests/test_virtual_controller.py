"""The reference's virtual object controller (PD per DoF in physical units, force limit, no gravity
compensation) against its formulas, on C MuJoCo and on MuJoCo Warp's CPU device:
static sag m g / kp, displacement F / kp under a push, the force limit, and the lag kv w / kp of the
rotation and the hinge behind a target turning at w."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
import torch
from fabricate import BOX_XML

from src.sim.backends import make_backend
from src.sim.virtual_controller import Gains, ObjectDofs, PDController, dof_error, pd_force

START = torch.tensor([0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.3])  # in the air, lid open by 0.3 rad
KP, KV, FORCE = 80.0, 5.0, 50.0  # the reference's initial gains
G = 9.81
BACKENDS = ["cpu", pytest.param("warp", marks=pytest.mark.slow)]


def box(mass: float, backend: str, B: int = 1) -> tuple[PDController, ObjectDofs]:
    """A hinged box of total `mass` kg (the lid a seventh of it) in free space at START."""
    if backend == "warp":
        pytest.importorskip("mujoco_warp")
    spec = mujoco.MjSpec.from_string(BOX_XML)
    spec.body("bottom").first_geom().mass = mass * 6 / 7
    spec.body("top").first_geom().mass = mass / 7
    model = spec.compile()
    model.opt.timestep = 1 / 120
    dofs = ObjectDofs.from_model(model, prefix="")
    options = {"graph": False, "nconmax": 8} if backend == "warp" else {}
    b = make_backend(model, B, backend, substeps=2, **options)
    qpos = torch.as_tensor(model.qpos0, dtype=torch.float64).repeat(B, 1)
    qpos[:, list(dofs.qpos)] = START.double()
    b.reset(torch.ones(B, dtype=torch.bool), qpos.to(b.qpos.dtype), torch.zeros(B, model.nv, device=b.device))
    return PDController(b, dofs, START[None].repeat(400, 1)), dofs


def gains(B: int, kp: float = KP, kv: float = KV, force: float = FORCE) -> Gains:
    full = lambda v: torch.full((B, 7), float(v))  # noqa: E731
    return Gains(full(kp), full(kv), full(force), torch.ones(B, 1))


def run(ctl: PDController, steps: int, push: tuple[float, ...] = (0, 0, 0, 0, 0, 0)) -> None:
    b = ctl.backend
    frame = torch.zeros(b.num_worlds, dtype=torch.long, device=b.device)
    for k in range(steps):
        ctl.apply(frame + k)
        body = ctl.dofs.bodies[0]
        b.xfrc_applied[:, body] = torch.tensor(push, dtype=b.xfrc_applied.dtype, device=b.device)
        b.step()


def state(ctl: PDController) -> torch.Tensor:
    return ctl.backend.qpos[:, list(ctl.dofs.qpos)].float().cpu()


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("mass", [0.5, 1.0])
def test_static_sag_is_weight_over_kp(mass, backend):
    ctl, _ = box(mass, backend)
    ctl.set_gains(gains(1))
    run(ctl, 240)  # 4 s: settled (time constant kv / kp = 1/16 s, oscillation period 2 pi sqrt(m / kp) < 1 s)
    sag = float(START[2] - state(ctl)[0, 2])
    assert sag == pytest.approx(mass * G / KP, rel=0.03), sag  # 6.1 cm for 0.5 kg, 12.3 cm for 1 kg


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_push_moves_the_object_by_force_over_kp(backend):
    ctl, _ = box(1.0, backend)
    ctl.set_gains(gains(1))
    run(ctl, 240, push=(0, 5.0, 0, 0, 0, 0))  # 5 N along y at the centre of mass
    dy = float(state(ctl)[0, 1] - START[1])
    assert dy == pytest.approx(5.0 / KP, rel=0.03), dy  # 6.25 cm


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_force_limit_holds(backend):
    ctl, _ = box(1.0, backend)
    ctl.backend.set_gravity(torch.zeros(3))
    ctl.targets[:, 0] = 2.0  # 2 m away: kp e = 160 N, over the 50 N limit
    ctl.set_gains(gains(1))
    steps = 10
    run(ctl, steps)
    f = ctl.apply(torch.zeros(1, dtype=torch.long, device=ctl.backend.device))
    assert float(f[0, 0]) == pytest.approx(FORCE)  # clipped, damping included
    v = float(ctl.backend.qvel[0, ctl.dofs.qvel[0]])
    t = steps * 2 / 120
    # accelerated at no more than F / m (not kp e / m); a little less, since the damper's -kv v is implicit
    # per substep while the compensating +kv v is held from the start of the control step (6 % at 50 m/s^2)
    assert 0.9 * FORCE * t <= v <= 1.001 * FORCE * t, v
    unlimited, _ = box(1.0, backend)
    unlimited.backend.set_gravity(torch.zeros(3))
    unlimited.targets[:, 0] = 2.0
    unlimited.set_gains(gains(1, force=1e6))
    run(unlimited, steps)
    assert float(unlimited.backend.qvel[0, unlimited.dofs.qvel[0]]) > 1.5 * v


@pytest.mark.parametrize("backend", BACKENDS)
def test_rotation_and_hinge_follow_a_turning_target_with_lag_kv_w_over_kp(backend):
    w = 0.5  # rad/s about z, and on the hinge
    ctl, _ = box(1.0, backend)
    ctl.backend.set_gravity(torch.zeros(3))
    t = torch.arange(400, dtype=torch.float32) / 60
    ctl.targets[:, 3], ctl.targets[:, 6] = torch.cos(w * t / 2), torch.sin(w * t / 2)
    ctl.targets[:, 7] = START[7] + w * t
    ctl.set_gains(gains(1))
    steps = 120
    run(ctl, steps)
    # the overdamped PD trails a ramp by kv w / kp (0.031 rad), measured against the target of the coming
    # step (against the one it was just pulled toward it is a frame's turn, w / 60, less)
    err = dof_error(state(ctl), ctl.targets[steps : steps + 1])
    lag = KV * w / KP
    assert float(err[0, 5]) == pytest.approx(lag, rel=0.15), err
    assert float(err[0, 6]) == pytest.approx(lag, rel=0.15), err
    assert err[0, [3, 4]].abs().max() < 1e-3 and err[0, :3].abs().max() < 1e-3


def test_pd_force_is_the_reference_formula():
    e = torch.tensor([[0.1, -0.2, 0.0, 0.05, 0.0, -1.0, 0.3]])
    v = torch.tensor([[1.0, 0.0, 2.0, 0.0, -0.4, 0.0, -1.0]])
    g = Gains(torch.full((1, 7), 80.0), torch.full((1, 7), 5.0), torch.full((1, 7), 50.0), torch.ones(1, 1))
    # by hand: 80 * 0.1 - 5 * 1 = 3; -16; -10; 4; 2; -80 -> -50 (limit); 24 + 5 = 29
    expected = torch.tensor([[3.0, -16.0, -10.0, 4.0, 2.0, -50.0, 29.0]])
    torch.testing.assert_close(pd_force(e, v, g), expected)


def test_dof_error_rotation_is_body_frame():
    # the object turned 90 degrees about z; the target adds a turn about the WORLD x axis, which is the
    # body's -y axis
    q = torch.tensor([[math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4)]])
    turn = torch.tensor([[math.cos(0.05), math.sin(0.05), 0.0, 0.0]])  # 0.1 rad about world x
    from src import quat

    obj = torch.cat((torch.zeros(1, 3), q, torch.zeros(1, 1)), -1)
    tgt = torch.cat((torch.zeros(1, 3), quat.mul(turn, q), torch.zeros(1, 1)), -1)
    np.testing.assert_allclose(dof_error(obj, tgt)[0, 3:6].numpy(), [0.0, -0.1, 0.0], atol=1e-6)


def test_zero_gains_leave_the_object_free():
    ctl, _ = box(1.0, "cpu")
    ctl.set_gains(gains(1, 0.0, 0.0, 0.0))
    run(ctl, 30)  # 0.5 s of free fall: 1.23 m
    assert float(START[2] - state(ctl)[0, 2]) == pytest.approx(0.5 * G * 0.5**2, rel=0.05)


def test_gains_are_per_world():
    ctl, _ = box(1.0, "cpu", B=2)
    g = gains(2)
    g.kp[1], g.kv[1] = 40.0, 2.5  # world 1: half the gains
    ctl.set_gains(g)
    run(ctl, 240)
    sag = START[2] - state(ctl)[:, 2]
    np.testing.assert_allclose(sag.numpy(), [G / 80.0, G / 40.0], rtol=0.03)
