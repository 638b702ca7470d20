"""Compile a MuJoCo Warp scene's kernels in parallel processes before the first step.

Warp compiles a module the first time one of its kernels launches, one module after another: a two-hand
scene takes minutes on a fresh machine (203 s on an H100). Here a dry pass runs the backend's entry points
with every launch recorded instead of executed (loops on device conditions run their body once), which
names every (module, block size) variant the real run will load. Variants neither loaded here nor in
Warp's kernel cache are shared out to worker processes that rebuild the same scene and compile their
share into the cache; the parent then loads everything from there. A variant that a worker did not
produce is simply compiled by the parent when it loads it, so the result never depends on the workers;
only the time does.

Worker entry: `python -m src.sim.backends.warp_compile <job.npz> <rank> <nranks>` (started by `precompile`).
"""

from __future__ import annotations

import contextlib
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

log = logging.getLogger("warp_compile")

REPO = Path(__file__).resolve().parents[3]  # workers run `python -m src...` from here
Variant = tuple[object, int]  # (warp Module, block_dim): Warp compiles one binary per pair


def _block_dim(device: wp.context.Device, requested: int | None) -> int:
    """The block size `wp.launch` resolves a request to (its documented defaults: 256 on CUDA, 1 on CPU)."""
    if device.is_cpu:
        return requested if requested and requested > 1 and wp.config.enable_cpu_blocks else 1
    return requested if requested and requested > 0 else 256


@contextlib.contextmanager
def _recording(variants: dict[tuple[int, int], Variant], device: wp.context.Device) -> Iterator[None]:
    """Within: launches record their kernel's module variant and do nothing; device loops run once."""

    def launch(kernel, *args, **kwargs) -> None:
        requested = kwargs.get("block_dim", args[11] if len(args) > 11 else None)  # wp.launch's 13th parameter
        bd = _block_dim(device, requested)
        variants.setdefault((id(kernel.module), bd), (kernel.module, bd))

    def capture_while(condition, while_body, stream=None, **kwargs) -> None:
        while_body(**kwargs)

    def capture_if(condition, on_true=None, on_false=None, stream=None, **kwargs) -> None:
        for branch in (on_true, on_false):
            if callable(branch):
                branch(**kwargs)

    saved = {name: getattr(wp, name) for name in ("launch", "launch_tiled", "capture_while", "capture_if")}
    wp.launch, wp.launch_tiled, wp.capture_while, wp.capture_if = launch, launch, capture_while, capture_if
    try:
        yield
    finally:
        for name, fn in saved.items():
            setattr(wp, name, fn)


def discover(fns: list[Callable[[], None]], device: wp.context.Device) -> list[Variant]:
    """The module variants that calling `fns` on `device` would load, in first-use order.

    No kernel runs; the entry points' own host-side buffer setup (fills, copies) still does, and the
    real first call redoes it."""
    variants: dict[tuple[int, int], Variant] = {}
    with _recording(variants, device):
        for fn in fns:
            fn()
    return list(variants.values())


def missing(variants: list[Variant], device: wp.context.Device) -> list[int]:
    """Indices of the variants neither loaded in this process nor present in the kernel cache."""
    cache = wp.config.kernel_cache_dir or ""

    def have(module, bd: int) -> bool:
        if (device.context, bd) in module.execs:
            return True
        return bool(cache) and os.path.isdir(os.path.join(cache, module.get_module_identifier(bd)))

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
        cmd = [sys.executable, "-m", "src.sim.backends.warp_compile", job]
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
    todo = missing(variants, device) if wp.config.cache_kernels else []
    made = 0
    if workers > 1 and todo:
        failed = fill_cache(model, sizes, device, todo, workers)
        if failed:
            log.warning("%d kernel-compile workers failed; their modules compile here", failed)
        made = len(todo) - len(missing(variants, device))  # counted in the cache, not assumed
    t1 = time.perf_counter()
    for module, bd in variants:
        module.load(device, bd)
    stats = {"variants": float(len(variants)), "compiled_by_workers": float(made)}
    stats |= {"workers_s": t1 - t0, "load_s": time.perf_counter() - t1}
    log.info(
        "kernels: %d module variants, %d compiled by workers in %.1f s, then loaded here in %.1f s",
        *stats.values(),
    )
    return stats


def _worker(job_path: str, rank: int, nranks: int) -> None:
    """Rebuild the scene from the job file and compile every nranks-th variant of its list, from rank."""
    from src.sim.backends.warp import WarpBackend

    job = np.load(job_path)
    cache = str(job["cache"])  # the parent's resolved cache: <base>/<warp version>; init appends the version
    if cache:
        wp.config.kernel_cache_dir = os.path.dirname(cache) if os.path.basename(cache) == wp.config.version else cache
    model = mujoco.MjModel.from_binary_path(str(job["mjb"]))
    backend = WarpBackend.__new__(WarpBackend)
    sizes = {k: int(job[k]) for k in ("num_worlds", "substeps", "nconmax", "njmax")}
    fns = backend.setup(model, device=str(job["device"]), **sizes)
    variants = discover(fns, backend._wdev)
    for i in job["todo"][rank::nranks]:
        module, bd = variants[int(i)]
        module.load(backend._wdev, bd)


if __name__ == "__main__":
    wp.config.quiet = True
    _worker(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]))
