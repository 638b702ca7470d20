"""Entry `python -m src.sim.backends.warp_worker <job.npz> <rank> <nranks>`: one kernel-compile worker process.

Started by `src.sim.backends.warp_compile.fill_cache`: it rebuilds the parent's scene from the job file and
compiles its share of the module variants into Warp's kernel cache, where the parent then finds them.
"""

from __future__ import annotations

import os
import sys

import mujoco
import numpy as np
import warp as wp

from src.sim.backends.warp import WarpBackend
from src.sim.backends.warp_compile import discover


def _worker(job_path: str, rank: int, nranks: int) -> None:
    """Rebuild the scene from the job file and compile every nranks-th variant of its list, from rank."""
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
