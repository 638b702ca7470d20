"""Compile a MuJoCo Warp scene's kernels in parallel processes before the first step.

Warp compiles a module the first time one of its kernels launches, one module after another: a two-hand
scene takes minutes on a fresh machine (203 s on an H100). Here a dry pass runs the backend's entry points
with every launch recorded instead of executed (loops on device conditions run their body once), which
names every (module, block size) variant the real run will load. Variants neither loaded here nor in
Warp's kernel cache are shared out to worker processes that rebuild the same scene and compile their
share into the cache; the parent then loads everything from there. A variant that a worker did not
produce is simply compiled by the parent when it loads it, so the result never depends on the workers;
only the time does.

`prebuild` runs the same dry pass on any machine, the CPU included, as if the scene were on a CUDA card
of a given architecture, and compiles those variants into the kernel cache with Warp's bundled NVRTC: a
cache built here can travel to a fresh GPU machine, which then loads instead of compiling.

Workers: `python -m src.sim.backends.warp_worker <job.npz> <rank> <nranks>` (started by `fill_cache`). What needs
the backend itself is there and in src/sim/backends/warp.py (`prebuild`), so neither module imports the other back.
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import mujoco
import numpy as np
import warp as wp

from src.progress import Progress

log = logging.getLogger("warp_compile")

REPO = Path(__file__).resolve().parents[3]  # workers run `python -m src...` from here
Variant = tuple[object, int]  # (warp Module, block_dim): Warp compiles one binary per pair


@dataclasses.dataclass(frozen=True)
class CudaTarget:
    """The card a dry pass on another device stands in for (`prebuild`)."""

    arch: int  # compute capability, e.g. 90 for H100 and H200
    sm_count: int  # multiprocessors: mujoco_warp sizes some launch grids by it (grids only, not kernels)


class _AsCuda:
    """A device that answers mujoco_warp's host-side `wp.get_device().is_cuda` checks as the target card,
    so the dry pass takes the CUDA branches (block sizes, graph-conditional loops); all else is the real one."""

    def __init__(self, device: wp.context.Device, target: CudaTarget):
        self._device, self.arch, self.sm_count = device, target.arch, target.sm_count

    is_cuda, is_cpu = True, False

    def __getattr__(self, name: str):
        return getattr(self._device, name)


def _block_dim(cuda: bool, requested: int | None) -> int:
    """The block size `wp.launch` resolves a request to (its documented defaults: 256 on CUDA, 1 on CPU)."""
    if not cuda:
        return requested if requested and requested > 1 and wp.config.enable_cpu_blocks else 1
    return requested if requested and requested > 0 else 256


@contextlib.contextmanager
def _recording(
    variants: dict[tuple[int, int], Variant], device: wp.context.Device, target: CudaTarget | None = None
) -> Iterator[None]:
    """Within: launches record their kernel's module variant and do nothing; device loops run once. With a
    `target`, launches resolve block sizes as on CUDA and `wp.get_device()` answers as that card."""
    cuda = device.is_cuda or target is not None

    def record(kernel, requested: int | None) -> None:
        bd = _block_dim(cuda, requested)
        variants.setdefault((id(kernel.module), bd), (kernel.module, bd))

    def launch(kernel, *args, **kwargs) -> None:
        record(kernel, kwargs.get("block_dim", args[11] if len(args) > 11 else None))  # wp.launch's 13th parameter

    def capture_while(condition, while_body, stream=None, **kwargs) -> None:
        while_body(**kwargs)

    def capture_if(condition, on_true=None, on_false=None, stream=None, **kwargs) -> None:
        for branch in (on_true, on_false):
            if callable(branch):
                branch(**kwargs)

    real_get_device = wp.get_device

    def get_device(ident=None):
        d = real_get_device(ident)
        # Warp's own calls (array constructors since warp 1.20) must get the real device: an array on the
        # stand-in would take CUDA paths, e.g. `wp.copy` asking it for a stream
        caller = sys._getframe(1).f_globals.get("__name__", "")
        if d != device or caller == "warp" or caller.startswith("warp."):  # installed only with a target
            return d
        return _AsCuda(d, target)

    def suggested_block_size(kernel, device=None) -> tuple[int, int]:
        # the real query loads the module at its default block size, so that variant is needed too; the
        # answer only sizes launch grids
        record(kernel, kernel.module.options["block_dim"])
        return 256, 8 * target.sm_count

    runtime = wp._src.context.runtime  # Warp's own lookups (arrays, modules) get the real device back
    real_lookup = runtime.get_device

    def lookup(ident=None):
        return real_lookup(ident._device if isinstance(ident, _AsCuda) else ident)

    names = ("launch", "launch_tiled", "capture_while", "capture_if", "get_device", "get_suggested_block_size")
    saved = {name: getattr(wp, name) for name in names}
    wp.launch, wp.launch_tiled, wp.capture_while, wp.capture_if = launch, launch, capture_while, capture_if
    if target is not None:
        wp.get_device, wp.get_suggested_block_size = get_device, suggested_block_size
        runtime.get_device = lookup
    try:
        yield
    finally:
        for name, fn in saved.items():
            setattr(wp, name, fn)
        if target is not None:
            del runtime.get_device  # the class's method again


def discover(
    fns: list[Callable[[], None]], device: wp.context.Device, target: CudaTarget | None = None
) -> list[Variant]:
    """The module variants that calling `fns` on `device` would load, in first-use order; with a `target`,
    those that the same calls on that CUDA card would load.

    No kernel runs; the entry points' own host-side buffer setup (fills, copies) still does, and the
    real first call redoes it."""
    variants: dict[tuple[int, int], Variant] = {}
    with _recording(variants, device, target):
        for fn in fns:
            fn()
    return list(variants.values())


def missing(variants: list[Variant], device: wp.context.Device) -> list[int]:
    """Indices of the variants neither loaded in this process nor present in the kernel cache for `device`."""
    cache = wp.config.kernel_cache_dir or ""

    def have(module, bd: int) -> bool:
        if (device.context, bd) in module.execs:
            return True
        # the binary this device loads, not just the variant's folder: a prebuilt cubin does not serve a
        # device that wants PTX (or a CPU object)
        folder = os.path.join(cache, module.get_module_identifier(bd))
        return bool(cache) and os.path.exists(
            os.path.join(folder, module._get_compile_output_name(device, block_dim=bd))
        )

    return [i for i, (m, bd) in enumerate(variants) if not have(m, bd)]


def resolve_workers(workers: int | str, device: wp.context.Device) -> int:
    """`sim.warp.compile_workers`: auto -> one per core up to 16 on a GPU (the largest modules bound the
    gain beyond that), none on the CPU (there the compiler competes with the workers for the same cores)."""
    if workers == "auto":
        cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
        return min(16, cores) if device.is_cuda else 0
    if isinstance(workers, int) and not isinstance(workers, bool) and workers >= 0:
        return workers
    raise ValueError(f"sim.warp.compile_workers is {workers!r}; expected auto or a whole number >= 0")


def fill_cache(
    model: mujoco.MjModel,
    sizes: dict[str, int],
    device: wp.context.Device,
    todo: list[int],
    workers: int,
    timeout_s: float = 300.0,
) -> int:
    """Start up to `workers` processes that compile the variants `todo` (indices into the discovery
    order) into the kernel cache; `sizes` are the build arguments (num_worlds, substeps, nconmax, njmax)
    of the workers' copy of the scene. Returns how many workers failed or ran past `timeout_s` (their
    variants are then compiled by whoever loads them)."""
    n = min(workers, len(todo))
    with tempfile.TemporaryDirectory(prefix="warp_compile_") as tmp:
        mjb = os.path.join(tmp, "scene.mjb")
        mujoco.mj_saveModel(model, mjb, None)
        job = os.path.join(tmp, "job.npz")
        cache = wp.config.kernel_cache_dir or ""
        np.savez(job, mjb=mjb, device=str(device), cache=cache, todo=np.asarray(todo, np.int64), **sizes)
        cmd = [sys.executable, "-m", "src.sim.backends.warp_worker", job]
        procs = [subprocess.Popen([*cmd, str(r), str(n)], cwd=REPO) for r in range(n)]
        deadline, failed = time.monotonic() + timeout_s, 0
        try:
            for p in procs:
                try:
                    failed += p.wait(timeout=max(0.0, deadline - time.monotonic())) != 0
                except subprocess.TimeoutExpired:  # longer than compiling serially: stop waiting for it
                    failed += 1
        finally:  # never leave workers behind (timeouts, Ctrl-C): their job folder is about to go
            for p in procs:
                if p.poll() is None:
                    p.kill()
                    p.wait()
        return failed


def precompile(
    model: mujoco.MjModel,
    sizes: dict[str, int],
    fns: list[Callable[[], None]],
    device: wp.context.Device,
    workers: int,
) -> dict[str, float]:
    """Compile what `fns` need with up to `workers` processes, then load it here; counts and seconds."""
    t0 = time.perf_counter()
    variants = discover(fns, device)
    todo = missing(variants, device) if wp.config.cache_kernels else list(range(len(variants)))
    made = 0
    if workers > 1 and todo and wp.config.cache_kernels:
        failed = fill_cache(model, sizes, device, todo, workers)
        if failed:
            log.warning("%d kernel-compile workers failed; their modules compile here", failed)
        made = len(todo) - len(missing(variants, device))  # counted in the cache, not assumed
    t1 = time.perf_counter()
    progress = Progress("kernels: loading (compiling what the cache lacks)", len(variants), unit="module")
    for i, (module, bd) in enumerate(variants):
        module.load(device, bd)
        progress.update(i + 1)
    stats = {"variants": float(len(variants)), "cached": float(len(variants) - len(todo))}
    stats |= {"compiled_by_workers": float(made), "workers_s": t1 - t0, "load_s": time.perf_counter() - t1}
    log.info(
        "kernels: %d module variants, %d already in the cache, %d compiled by workers in %.1f s, "
        "then loaded here in %.1f s",
        *stats.values(),
    )
    return stats
