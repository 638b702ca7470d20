"""Entry `python -m src.sim.prebuild hand=<h> clip=<c>`: compile a scene's MuJoCo Warp kernels for a GPU
on any machine, the CPU included, into Warp's kernel cache (`prebuild.cache`, default Warp's own).

A fresh GPU machine spends minutes compiling before its first step (127-203 s on an H100 for two hands).
With the cache built beforehand and copied to the GPU machine's kernel cache (`WARP_CACHE_PATH`, or
`~/.cache/warp`), the backend finds the kernels there and loads them. A kernel the dry pass did not
foresee, or one built for another toolkit or options, is compiled there as before: the cache can only
save time. The last line is `prebuild sm_<arch> <format>: <n> variants in <cache>`.
"""

from __future__ import annotations

import logging
import os

from omegaconf import DictConfig

from src.app.config import section
from src.app.env import scene_model, warp_sizes
from src.app.store import Store
from src.entry import stage_main
from src.errors import StageError

log = logging.getLogger("prebuild")


@stage_main("prebuild", "compile a scene's MuJoCo Warp kernels for a GPU, on any machine")
def main(cfg: DictConfig) -> str:
    p = cfg.prebuild
    if p.cache:  # before warp initialises: it fixes the cache directory then
        os.environ["WARP_CACHE_PATH"] = os.path.abspath(str(p.cache))
    import warp as wp

    from src.sim.backends.warp import FORMATS, default_njmax, prebuild  # imports warp: after WARP_CACHE_PATH
    from src.sim.backends.warp_compile import CudaTarget

    try:
        target = CudaTarget(arch=int(p.arch), sm_count=int(p.sm_count))
    except (TypeError, ValueError):
        msg = f"prebuild.arch and prebuild.sm_count must be whole numbers, got {p.arch!r}, {p.sm_count!r}"
        raise StageError(msg) from None
    if str(p.format) not in FORMATS:  # checked before anything is built
        raise StageError(f"prebuild.format is {p.format!r}; expected {' or '.join(FORMATS)}")
    model, _ = scene_model(Store(cfg))
    sizes = warp_sizes(section(cfg, "sim").warp)
    sizes["njmax"] = sizes["njmax"] or default_njmax(model, sizes["nconmax"])
    stats = prebuild(model, {"substeps": int(cfg.sim.substeps), **sizes}, target, str(p.format), int(p.threads))
    if stats["present"] < stats["variants"]:
        raise StageError(f"prebuild: only {stats['present']:.0f} of {stats['variants']:.0f} variants were written")
    cache = wp.config.kernel_cache_dir
    return f"prebuild sm_{target.arch} {p.format}: {stats['variants']:.0f} variants in {cache}"


if __name__ == "__main__":
    main()
