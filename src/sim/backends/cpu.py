"""C MuJoCo backend: all worlds stepped by `mujoco.rollout` on a thread pool, no Python loop per world.

The state of every world lives in one (B, nstate) float64 array (mjSTATE_FULLPHYSICS layout) and the
inputs in one (B, ncontrol) array (ctrl, applied forces, mocap poses, equality switches); the torch views
alias both. Per-world gravity, friction or constraint softness make one MjModel copy per world (rollout
takes a list of models).
"""

from __future__ import annotations

import os

import mujoco
import numpy as np
import torch
from mujoco import rollout

from src.sim.backends.base import SimBackend

STATE_SPEC = mujoco.mjtState.mjSTATE_FULLPHYSICS
CONTROL_SPEC = (
    mujoco.mjtState.mjSTATE_CTRL
    | mujoco.mjtState.mjSTATE_QFRC_APPLIED
    | mujoco.mjtState.mjSTATE_XFRC_APPLIED
    | mujoco.mjtState.mjSTATE_MOCAP_POS
    | mujoco.mjtState.mjSTATE_MOCAP_QUAT
    | mujoco.mjtState.mjSTATE_EQ_ACTIVE
)


def _offsets(model: mujoco.MjModel, spec: int) -> dict[int, slice]:
    """Slice of each state component (by its mjtState bit) inside a state vector of `spec`."""
    out, start = {}, 0
    for bit in (1 << i for i in range(32)):
        if spec & bit:
            size = mujoco.mj_stateSize(model, bit)
            out[bit] = slice(start, start + size)
            start += size
    return out


class CpuBackend(SimBackend):
    def __init__(self, model: mujoco.MjModel, num_worlds: int, substeps: int = 1, nthread: int | None = None):
        self.model = model
        self.num_worlds = B = num_worlds
        self.substeps = substeps
        self.device = torch.device("cpu")
        self.models: list[mujoco.MjModel] | mujoco.MjModel = model
        nthread = nthread or max(1, min(os.cpu_count() or 1, B))
        self._rollout = rollout.Rollout(nthread=nthread)
        self._datas = [mujoco.MjData(model) for _ in range(nthread)]
        s, c = _offsets(model, STATE_SPEC), _offsets(model, CONTROL_SPEC)
        self._state_slices, S = s, mujoco.mjtState
        data0 = mujoco.MjData(model)
        mujoco.mj_forward(model, data0)
        self._init_state = np.empty(mujoco.mj_stateSize(model, STATE_SPEC))
        mujoco.mj_getState(model, data0, self._init_state, STATE_SPEC)
        self.state = np.tile(self._init_state, (B, 1))  # (B, nstate)
        self.control = np.zeros((B, mujoco.mj_stateSize(model, CONTROL_SPEC)))  # (B, ncontrol)
        self._sensors = np.zeros((B, substeps, model.nsensordata))  # (B, substeps, nsensordata)
        st, ct = torch.from_numpy(self.state), torch.from_numpy(self.control)
        self.qpos = st[:, s[S.mjSTATE_QPOS]]
        self.qvel = st[:, s[S.mjSTATE_QVEL]]
        self.ctrl = ct[:, c[S.mjSTATE_CTRL]]
        self.qfrc_applied = ct[:, c[S.mjSTATE_QFRC_APPLIED]]
        self.xfrc_applied = ct[:, c[S.mjSTATE_XFRC_APPLIED]].view(B, model.nbody, 6)
        self.mocap_pos = ct[:, c[S.mjSTATE_MOCAP_POS]].view(B, model.nmocap, 3)
        self.mocap_quat = ct[:, c[S.mjSTATE_MOCAP_QUAT]].view(B, model.nmocap, 4)
        self.eq_active = ct[:, c[S.mjSTATE_EQ_ACTIVE]]
        self.sensordata = torch.from_numpy(self._sensors)[:, -1]
        self._time = st[:, s[S.mjSTATE_TIME]]
        self._reset_by_mujoco = np.zeros(B, bool)
        self._friction0 = model.geom_friction[:, 0].copy()  # (ngeom,) before any scaling
        self._refresh_sensors(np.ones(B, bool))

    def _run(self, idx: np.ndarray | slice, nstep: int, state_out: np.ndarray, sensor_out: np.ndarray) -> None:
        models = self.models if isinstance(self.models, mujoco.MjModel) else list(np.asarray(self.models)[idx])
        self._rollout.rollout(
            models,
            self._datas,
            self.state[idx],
            self.control[idx][:, None],
            control_spec=CONTROL_SPEC,
            skip_checks=False,
            nstep=nstep,
            state=state_out,
            sensordata=sensor_out,
        )

    def step(self) -> None:
        B, n = self.num_worlds, self.substeps
        states = np.empty((B, n, self.state.shape[1]))
        expected = self._time.numpy()[:, 0] + n * self.model.opt.timestep
        self._run(slice(None), n, states, self._sensors)
        self.state[:] = states[:, -1]
        # C MuJoCo resets a world whose state went bad (and warns) instead of propagating NaN; its clock
        # then restarts, which is how such a world is found here
        self._reset_by_mujoco = np.abs(self._time.numpy()[:, 0] - expected) > 0.5 * self.model.opt.timestep

    def _refresh_sensors(self, mask: np.ndarray) -> None:
        """Sensors of the current state of the worlds in `mask`: a one-step rollout whose state is dropped."""
        idx = np.flatnonzero(mask)
        if idx.size == 0:
            return
        states = np.empty((idx.size, 1, self.state.shape[1]))
        sensors = np.empty((idx.size, 1, self.model.nsensordata))
        self._run(idx, 1, states, sensors)
        self._sensors[idx, -1] = sensors[:, 0]

    def reset(self, mask: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        m = mask.cpu().numpy().astype(bool)
        if not m.any():
            return
        self.state[m] = self._init_state
        self.qpos[m] = qpos[mask].to(self.qpos)
        self.qvel[m] = qvel[mask].to(self.qvel)
        self.control[m] = 0.0
        self._refresh_sensors(m)

    def _per_world_models(self) -> list[mujoco.MjModel]:
        if isinstance(self.models, mujoco.MjModel):
            self.models = [_copy_model(self.model) for _ in range(self.num_worlds)]
        return self.models

    def set_gravity(self, gravity: torch.Tensor) -> None:
        g = torch.as_tensor(gravity, dtype=torch.float64).cpu().numpy()
        if g.ndim == 1:
            for m in [self.models] if isinstance(self.models, mujoco.MjModel) else self.models:
                m.opt.gravity[:] = g
        else:
            for m, gw in zip(self._per_world_models(), g, strict=True):
                m.opt.gravity[:] = gw

    def set_friction_scale(self, scale: torch.Tensor | float) -> None:
        base = self._friction0
        s = torch.as_tensor(scale, dtype=torch.float64).cpu().numpy()
        if s.ndim == 0:
            for m in [self.models] if isinstance(self.models, mujoco.MjModel) else self.models:
                m.geom_friction[:, 0] = base * float(s)
        else:
            for m, sw in zip(self._per_world_models(), s, strict=True):
                m.geom_friction[:, 0] = base * sw

    def set_equality(self, solref: torch.Tensor, solimp: torch.Tensor) -> None:
        ref, imp = (torch.as_tensor(x, dtype=torch.float64).cpu().numpy() for x in (solref, solimp))
        for m, r, i in zip(self._per_world_models(), ref, imp, strict=True):
            m.eq_solref[:], m.eq_solimp[:] = r, i

    def set_dof_damping(self, dofs: torch.Tensor, damping: torch.Tensor) -> None:
        idx = torch.as_tensor(dofs).cpu().numpy()
        d = torch.as_tensor(damping, dtype=torch.float64).cpu().numpy()
        for m, dw in zip(self._per_world_models(), d, strict=True):
            m.dof_damping[idx] = dw

    def unstable(self) -> torch.Tensor:
        bad = ~np.isfinite(self.state).all(axis=1) | self._reset_by_mujoco
        return torch.from_numpy(np.asarray(bad, bool))

    def state_dict(self) -> dict[str, torch.Tensor]:
        arrays = {"state": self.state, "control": self.control, "sensors": self._sensors}
        out = {k: torch.from_numpy(v.copy()) for k, v in arrays.items()}
        out["reset_by_mujoco"] = torch.from_numpy(self._reset_by_mujoco.copy())
        return out

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        self.state[:], self.control[:], self._sensors[:] = (state[k].numpy() for k in ("state", "control", "sensors"))
        self._reset_by_mujoco[:] = state["reset_by_mujoco"].numpy()

    def close(self) -> None:
        self._rollout.close()


def _copy_model(model: mujoco.MjModel) -> mujoco.MjModel:
    import copy

    return copy.copy(model)
