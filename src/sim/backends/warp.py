"""MuJoCo Warp backend: B worlds on one device, each control step replayed from a captured CUDA graph.

The graph holds `substeps` calls of `mujoco_warp.step`; as in C MuJoCo, the sensors are those computed at
the start of the last substep. After a reset, kinematics and position sensors are recomputed and kept for
the reset worlds only, so both backends report the same quantities. Model fields that may change at run
time (gravity, friction, joint damping, equality softness) are given a per-world leading dimension before capture and
are only written in place after it (rebinding a field after capture would be silently ignored by the graph).
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

import mujoco
import numpy as np
import torch
import warp as wp

wp.config.quiet = True  # no per-module load messages on stdout (set before warp initialises)

import mujoco_warp as mjw  # noqa: E402

from src.progress import Progress  # noqa: E402
from src.sim.backends.base import SimBackend  # noqa: E402
from src.sim.backends.warp_compile import (  # noqa: E402
    CudaTarget,
    Variant,
    discover,
    precompile,
    resolve_workers,
)

T = TypeVar("T")
SENSOR_OFF = int(mjw.DisableBit.SENSOR)
FORMATS = ("cubin", "ptx")  # what `prebuild` writes for a CUDA card

# overflows after which a world's physics is wrong (contacts or constraint rows were dropped)
BUFFER_OVERFLOWS = int(
    mjw.OverflowType.NEFC
    | mjw.OverflowType.NJMAX_NNZ
    | mjw.OverflowType.BROADPHASE
    | mjw.OverflowType.NARROWPHASE
    | mjw.OverflowType.CCD
    | mjw.OverflowType.NVMAX
)


def default_njmax(model: mujoco.MjModel, nconmax: int) -> int:
    """Constraint rows per world that fit `nconmax` contacts: 4 per contact (pyramidal cone, condim 3), 2 per
    DoF (limits, friction loss) and 6 per equality (the controller welds). A fixed 256 overflowed in the
    retarget replay of two Allegro hands, and an overflowed world drops rows silently."""
    return 4 * nconmax + 2 * model.nv + 6 * model.neq


class WarpBackend(SimBackend):
    _sense_every_substep = False

    def __init__(
        self,
        model: mujoco.MjModel,
        num_worlds: int,
        substeps: int = 1,
        device: str | None = None,
        nconmax: int = 64,
        njmax: int | None = None,
        graph: bool | None = None,
        compile_workers: int | str = "auto",
        qpos_init: np.ndarray | None = None,
        sense_every_substep: bool = False,
    ):
        """`sense_every_substep`: compute the sensors in every substep, not only the last (for tests)."""
        self._sense_every_substep = sense_every_substep
        njmax = njmax or default_njmax(model, nconmax)
        fns = self.setup(model, num_worlds, substeps, device, nconmax, njmax)
        workers = resolve_workers(compile_workers, self._wdev)
        self.compile_stats: dict[str, float] = {}
        if workers:  # fill the kernel cache in parallel processes before the first launch
            # the kernels do not depend on the number of worlds: the workers' copies need only one
            sizes = {"num_worlds": 1, "substeps": substeps, "nconmax": nconmax, "njmax": njmax}
            self.compile_stats = precompile(model, sizes, fns, self._wdev, workers)
        if qpos_init is not None:  # the graph captures below step once from here (see make_backend)
            q = torch.as_tensor(np.asarray(qpos_init), dtype=torch.float32, device=self.device)
            wp.to_torch(self.d.qpos).copy_(q.expand(num_worlds, -1))
        with wp.ScopedDevice(self._wdev):
            mjw.forward(self.m, self.d)
        t = wp.to_torch
        self.qpos, self.qvel, self.ctrl = t(self.d.qpos), t(self.d.qvel), t(self.d.ctrl)
        self.qfrc_applied = t(self.d.qfrc_applied)
        self.xfrc_applied = t(self.d.xfrc_applied).view(num_worlds, model.nbody, 6)
        self.sensordata = t(self.d.sensordata)
        self.mocap_pos = t(self.d.mocap_pos).view(num_worlds, model.nmocap, 3)
        self.mocap_quat = t(self.d.mocap_quat).view(num_worlds, model.nmocap, 4)
        self.eq_active = t(self.d.eq_active).view(num_worlds, model.neq)
        self._solref = t(self.m.eq_solref).view(num_worlds, model.neq, 2) if model.neq else None
        self._solimp = t(self.m.eq_solimp).view(num_worlds, model.neq, 5) if model.neq else None
        self._gravity = t(self.m.opt.gravity).view(num_worlds, 3)
        self._friction = t(self.m.geom_friction).view(num_worlds, model.ngeom, 3)
        self._friction0 = self._friction[0, :, 0].clone()  # (ngeom,)
        self._damping = t(self.m.dof_damping).view(num_worlds, model.nv)
        self._use_graph = self._wdev.is_cuda if graph is None else graph
        self.capturable = self._use_graph and self._wdev.is_cuda
        self._inline = False  # True while an enclosing capture records the bodies (`capture`)
        self._captures: list = []
        self._step_graph = self._capture(self._step_body)
        self._sense_graph = self._capture(self._sense_body)
        self._reset_graph = self._capture(self._reset_body)

    def setup(
        self, model: mujoco.MjModel, num_worlds: int, substeps: int, device: str | None, nconmax: int, njmax: int
    ) -> list:
        """Model and data on the device, nothing launched; returns the entry points the backend calls."""
        wp.init()
        self.model, self.num_worlds, self.substeps = model, num_worlds, substeps
        self.nconmax, self.njmax = nconmax, njmax
        wdev = wp.get_device(device or ("cuda:0" if torch.cuda.is_available() else "cpu"))
        self.device = torch.device("cuda", wdev.ordinal) if wdev.is_cuda else torch.device("cpu")
        self._wdev = wdev
        with wp.ScopedDevice(wdev):
            batched = ("geom_friction", "dof_damping") + (("eq_solref", "eq_solimp") if model.neq else ())
            self.m = mjw.put_model(model, batch_sizes=dict.fromkeys(batched, num_worlds))
            # a world that needs more line-search iterations still steps; don't print it every step
            self.m.opt.warn_overflow = int(self.m.opt.warn_overflow) & ~int(mjw.OverflowType.LS_ITERATIONS)
            g = np.tile(np.asarray(model.opt.gravity, np.float32), (num_worlds, 1))  # (B, 3)
            self.m.opt.gravity = wp.array(g, dtype=wp.vec3)
            self.d = mjw.make_data(model, nworld=num_worlds, nconmax=nconmax, njmax=njmax)
            self._reset_mask = wp.zeros(num_worlds, dtype=bool)

        def scoped(fn):
            def run() -> None:
                with wp.ScopedDevice(wdev):
                    fn()

            return run

        bodies = (lambda: mjw.forward(self.m, self.d), self._step_body, self._sense_body, self._reset_body)
        return [scoped(fn) for fn in bodies]

    def _step_body(self) -> None:
        # the sensors read after a control step are those computed at the start of its last substep: the
        # earlier substeps skip them (the same state, sensors and results, less work)
        flags = int(self.m.opt.disableflags)
        try:
            for i in range(self.substeps):
                last = i == self.substeps - 1
                self.m.opt.disableflags = flags if last or self._sense_every_substep else flags | SENSOR_OFF
                mjw.step(self.m, self.d)
        finally:
            self.m.opt.disableflags = flags

    def _sense_body(self) -> None:
        mjw.kinematics(self.m, self.d)
        mjw.sensor_pos(self.m, self.d)

    def _reset_body(self) -> None:
        mjw.reset_data(self.m, self.d, reset=self._reset_mask)

    def _capture(self, fn):
        if not self._use_graph:
            return None
        with wp.ScopedDevice(self._wdev):
            fn()  # warm up: compile kernels and allocate outside the capture
            with wp.ScopedCapture() as cap:
                fn()
        return cap.graph

    def _launch(self, graph, fn) -> None:
        with wp.ScopedDevice(self._wdev):
            if graph is not None and not self._inline:
                wp.capture_launch(graph)
            else:  # inside an enclosing capture (`capture`) the kernels are recorded there
                fn()

    def capture(self, fn: Callable[[], T], warmup: Callable[[], object] | None = None) -> tuple[Callable[[], None], T]:
        """Record `fn()`, its torch work and this backend's steps and resets alike, as one CUDA graph.
        `warmup()` runs eagerly on the capture's stream first (libraries such as cuBLAS set up per stream).

        Returns (replay, fn's result): the result's tensors are the graph's own, rewritten by every replay.
        Only in-place writes reach the next replay (rebinding a tensor after capture is not seen), and
        `fn` must not read values back to the host. A Warp graph cannot be launched inside another
        capture, so the substeps, resets and sensor updates are recorded kernel by kernel, on the capture's
        stream, which Warp is told of (external capture).
        """
        if not self._wdev.is_cuda:
            raise RuntimeError("WarpBackend.capture needs a CUDA device")
        graph, stream = torch.cuda.CUDAGraph(), torch.cuda.Stream(self.device)
        stream.wait_stream(torch.cuda.current_stream(self.device))
        ws = wp.stream_from_torch(stream)
        with wp.ScopedDevice(self._wdev), wp.ScopedStream(ws, sync_enter=False, sync_exit=False):
            if warmup is not None:
                with torch.cuda.stream(stream):
                    warmup()
                stream.synchronize()
            with torch.cuda.graph(graph, stream=stream, capture_error_mode="thread_local"):
                with wp.ScopedCapture(stream=ws, external=True, capture_mode=wp.CaptureMode.THREAD_LOCAL) as cap:
                    self._inline = True
                    try:
                        out = fn()
                    finally:
                        self._inline = False
        torch.cuda.current_stream(self.device).wait_stream(stream)
        self._captures.append((graph, cap))  # Warp's record of the capture holds memory the graph uses
        return graph.replay, out

    def step(self) -> None:
        self._launch(self._step_graph, self._step_body)

    def reset(self, mask: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        mask = mask.to(self.device, torch.bool)
        wp.to_torch(self._reset_mask).copy_(mask)
        self._launch(self._reset_graph, self._reset_body)  # clears warm start, ctrl, applied forces
        self.qpos.copy_(torch.where(mask[:, None], qpos.to(self.qpos), self.qpos))
        self.qvel.copy_(torch.where(mask[:, None], qvel.to(self.qvel), self.qvel))
        before = self.sensordata.clone()
        self._launch(self._sense_graph, self._sense_body)
        self.sensordata.copy_(torch.where(mask[:, None], self.sensordata, before))

    def set_gravity(self, gravity: torch.Tensor) -> None:
        self._gravity.copy_(torch.as_tensor(gravity, dtype=torch.float32, device=self.device).expand_as(self._gravity))

    def set_friction_scale(self, scale: torch.Tensor | float) -> None:
        s = torch.as_tensor(scale, dtype=torch.float32, device=self.device).reshape(-1, 1)  # (B or 1, 1)
        self._friction[:, :, 0] = self._friction0 * s

    def set_equality(self, solref: torch.Tensor, solimp: torch.Tensor) -> None:
        self._solref.copy_(torch.as_tensor(solref, dtype=torch.float32, device=self.device))
        self._solimp.copy_(torch.as_tensor(solimp, dtype=torch.float32, device=self.device))

    def set_dof_damping(self, dofs: torch.Tensor, damping: torch.Tensor) -> None:
        idx = torch.as_tensor(dofs, device=self.device)
        self._damping[:, idx] = torch.as_tensor(damping, dtype=torch.float32, device=self.device)

    STATE_FIELDS = (
        "time", "qpos", "qvel", "act", "qacc_warmstart", "ctrl", "qfrc_applied", "xfrc_applied", "eq_active",
        "mocap_pos", "mocap_quat", "sensordata",
    )  # fmt: skip

    def state_dict(self) -> dict[str, torch.Tensor]:
        return {k: wp.to_torch(getattr(self.d, k)).cpu().clone() for k in self.STATE_FIELDS}

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        for k in self.STATE_FIELDS:
            wp.to_torch(getattr(self.d, k)).copy_(state[k])

    def buffer_use(self) -> dict[str, float]:
        """Contacts (mean and largest per world; the pool of nworld x nconmax is shared) and constraint rows
        (largest per world) in use now, against nconmax and njmax."""
        n = min(int(self.d.nacon.numpy()[0]), self.num_worlds * self.nconmax)
        worlds = wp.to_torch(self.d.contact.worldid)[:n].long()
        per_world = torch.bincount(worlds, minlength=self.num_worlds)
        rows = wp.to_torch(self.d.nefc)
        return {
            "contacts_mean": n / self.num_worlds,
            "contacts_max": float(per_world.max()),
            "nconmax": float(self.nconmax),
            "rows_max": float(rows.max()),
            "njmax": float(self.njmax),
        }

    def unstable(self) -> torch.Tensor:
        bad = ~(torch.isfinite(self.qpos).all(1) & torch.isfinite(self.qvel).all(1))
        overflow = getattr(self.d, "overflow", None)
        if overflow is not None:  # dropped contacts or constraints; solver iteration limits are no failure
            bad |= (wp.to_torch(overflow).reshape(self.num_worlds) & BUFFER_OVERFLOWS) != 0
        return bad


def prebuild(
    model: mujoco.MjModel, sizes: dict[str, int], target: CudaTarget, fmt: str = "cubin", threads: int = 1
) -> dict[str, float]:
    """Compile the CUDA kernels a scene of `model` would load on a `target` card into Warp's kernel cache,
    on this machine's CPU (no GPU needed). `sizes`: substeps, nconmax, njmax as the run will use them (the
    kernels do not depend on the number of worlds). `fmt`: cubin or ptx, whichever Warp on the GPU machine
    loads (cubin when its driver is older than Warp's toolkit). Returns counts and seconds."""
    if fmt not in FORMATS:
        raise ValueError(f"prebuild format is {fmt!r}; expected one of {', '.join(FORMATS)}")
    t0 = time.perf_counter()
    backend = WarpBackend.__new__(WarpBackend)
    fns = backend.setup(model, **(sizes | {"num_worlds": 1}), device="cpu")
    variants = discover(fns, backend._wdev, target)
    use_ptx = fmt == "ptx"

    def compile_one(variant: Variant) -> bool:
        module, bd = variant
        module.get_module_hash(bd)  # resolves this variant's options, as Module.load does
        options = module.resolved_options[bd]
        return module._compile(None, output_arch=target.arch, use_ptx=use_ptx, options=options)

    progress = Progress(f"prebuild sm_{target.arch}", len(variants), unit="module")
    progress.update(0)
    compiled = 0
    with ThreadPoolExecutor(max(1, threads)) as pool:  # NVRTC runs outside Warp's codegen lock
        for i, ok in enumerate(pool.map(compile_one, variants)):
            compiled += ok
            progress.update(i + 1)
    cache = wp.config.kernel_cache_dir
    present = sum(
        os.path.exists(
            os.path.join(
                cache,
                m.get_module_identifier(bd),
                m._get_compile_output_name(None, target.arch, use_ptx=use_ptx, block_dim=bd),
            )
        )
        for m, bd in variants
    )
    stats = {"variants": float(len(variants)), "compiled": float(compiled), "present": float(present)}
    stats["seconds"] = time.perf_counter() - t0
    logging.getLogger("warp_compile").info(
        "prebuild sm_%d %s: %d variants, %d compiled, %d in the cache, %.1f s", target.arch, fmt, *stats.values()
    )
    return stats
