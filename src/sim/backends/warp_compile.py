"""Compile a MuJoCo Warp scene's kernels in parallel processes before the first step.

Warp compiles a module the first time one of its kernels launches, one module after another: a two-hand
scene takes minutes on a fresh machine (203 s on an H100). Here a dry pass runs the backend's entry points
with every launch recorded instead of executed (loops on device conditions run their body once), which
names every module the real run will need. `workers` processes then rebuild the same scene, each compiles
its share of those modules into Warp's kernel cache, and the parent loads them from there. A module that
a worker did not produce is simply compiled by the parent when it loads it, so the result never depends
on the workers; only the time does.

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

import mujoco
import numpy as np
import warp as wp

log = logging.getLogger("warp_compile")


@contextlib.contextmanager
def _recording(modules: dict[int, object]) -> Iterator[None]:
    """Within: launches record their kernel's module and do nothing; device loops run their body once."""

    def launch(kernel, *args, **kwargs) -> None:
        modules.setdefault(id(kernel.module), kernel.module)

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


def discover(fns: list[Callable[[], None]]) -> list:
    """The Warp modules that calling `fns` would load, in first-use order (nothing runs on the device)."""
    modules: dict[int, object] = {}
    with _recording(modules):
        for fn in fns:
            fn()
    return list(modules.values())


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
    model: mujoco.MjModel, sizes: dict[str, int], device: wp.context.Device, workers: int, timeout_s: float = 300.0
) -> int:
    """Start `workers` processes that compile their share of the scene's modules into the kernel cache.

    `sizes` are the build arguments (num_worlds, substeps, nconmax, njmax) of the workers' copy of the
    scene. Returns how many workers failed or ran past `timeout_s` (their modules are then compiled by
    whoever loads them).
    """
    with tempfile.TemporaryDirectory(prefix="warp_compile_") as tmp:
        mjb = os.path.join(tmp, "scene.mjb")
        mujoco.mj_saveModel(model, mjb, None)
        job = os.path.join(tmp, "job.npz")
        np.savez(job, mjb=mjb, device=str(device), cache=wp.config.kernel_cache_dir or "", **sizes)
        cmd = [sys.executable, "-m", "src.sim.backends.warp_compile", job]
        procs = [subprocess.Popen([*cmd, str(r), str(workers)]) for r in range(workers)]
        deadline = time.monotonic() + timeout_s
        failed = 0
        for p in procs:
            try:
                failed += p.wait(timeout=max(0.0, deadline - time.monotonic())) != 0
            except subprocess.TimeoutExpired:  # longer than compiling serially: stop waiting for it
                p.kill()
                p.wait()
                failed += 1
        return failed


def precompile(
    model: mujoco.MjModel,
    sizes: dict[str, int],
    fns: list[Callable[[], None]],
    device: wp.context.Device,
    workers: int,
) -> dict[str, float]:
    """Compile the modules `fns` need with `workers` processes, then load them here; counts and seconds."""
    t0 = time.perf_counter()
    modules = discover(fns)
    failed = fill_cache(model, sizes, device, workers) if workers > 1 and wp.config.cache_kernels else 0
    if failed:
        log.warning("%d of %d kernel-compile workers failed; their modules compile here", failed, workers)
    t1 = time.perf_counter()
    wp.force_load(device=device, modules=modules, max_workers=0)
    stats = {"modules": float(len(modules)), "workers_s": t1 - t0, "load_s": time.perf_counter() - t1}
    log.info(
        "kernels: %d modules, %d workers %.1f s, then loaded here in %.1f s",
        len(modules),
        workers,
        *list(stats.values())[1:],
    )
    return stats


def _worker(job_path: str, rank: int, nranks: int) -> None:
    """Rebuild the scene from the job file and compile every nranks-th module, starting at rank."""
    from src.sim.backends.warp import WarpBackend

    job = np.load(job_path)
    cache = str(job["cache"])  # the parent's resolved cache: <base>/<warp version>; init appends the version
    if cache:
        wp.config.kernel_cache_dir = os.path.dirname(cache) if os.path.basename(cache) == wp.config.version else cache
    model = mujoco.MjModel.from_binary_path(str(job["mjb"]))
    backend = WarpBackend.__new__(WarpBackend)
    fns = backend.setup(
        model,
        int(job["num_worlds"]),
        substeps=int(job["substeps"]),
        device=str(job["device"]),
        nconmax=int(job["nconmax"]),
        njmax=int(job["njmax"]),
    )
    modules = discover(fns)
    wp.force_load(device=backend._wdev, modules=modules[rank::nranks], max_workers=0)


if __name__ == "__main__":
    wp.config.quiet = True
    _worker(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]))
