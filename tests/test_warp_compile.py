"""Parallel kernel compilation for MuJoCo Warp: the dry pass, the workers filling the cache, same physics."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

wp = pytest.importorskip("warp")
pytest.importorskip("mujoco_warp")

from src.sim.backends.warp_compile import resolve_workers  # noqa: E402

XML = (
    '<mujoco><worldbody><geom type="plane" size="1 1 .1"/>'
    '<body pos="0 0 .2"><freejoint/><geom type="box" size=".05 .05 .05"/></body>'
    '<body pos=".3 0 .2"><freejoint/><geom type="sphere" size=".04"/></body></worldbody></mujoco>'
)

# Run in a child process so that Warp starts with an empty kernel cache (it fixes the cache at init).
CHILD = """
import json, os, sys, mujoco, warp as wp
from src.sim.backends.warp import WarpBackend
from src.sim.backends.warp_compile import discover, fill_cache, missing

def cached():
    return len([n for n in os.listdir(wp.config.kernel_cache_dir) if n.startswith("wp_")])

model = mujoco.MjModel.from_xml_string(sys.argv[1])
sizes = {"num_worlds": 1, "substeps": 2, "nconmax": 16, "njmax": 64}
b = WarpBackend.__new__(WarpBackend)
fns = b.setup(model, 3, substeps=2, device="cpu", nconmax=16, njmax=64)
variants = discover(fns, b._wdev)
todo = missing(variants, b._wdev)
out = {"variants": len(variants), "todo": len(todo), "after_dry": cached()}
out["failed"] = fill_cache(model, sizes, b._wdev, todo, 2)
out["after_workers"] = cached()
out["todo_after_workers"] = len(missing(variants, b._wdev))
runs = [WarpBackend(model, 3, substeps=2, device="cpu", nconmax=16, njmax=64, compile_workers=w) for w in (2, 0)]
out["after_backends"] = cached()
out["stats"] = [r.compile_stats for r in runs]
for r in runs:
    for _ in range(20):
        r.step()
out["qpos"] = [r.qpos.numpy().tolist() for r in runs]
print(json.dumps(out))
"""


@pytest.mark.slow  # a fresh Warp compiling dozens of kernels for the CPU: 1-2 minutes
def test_workers_compile_every_module_the_backend_launches(tmp_path):
    env = dict(os.environ, WARP_CACHE_PATH=str(tmp_path / "kernels"))
    cmd = [sys.executable, "-c", CHILD, XML]
    res = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=900)
    assert res.returncode == 0, res.stderr[-3000:]
    out = json.loads(res.stdout.strip().splitlines()[-1])
    assert out["variants"] > 20  # forward, step, sensors and reset span dozens of modules
    assert out["todo"] == out["variants"] and out["after_dry"] == 0  # the dry pass compiled nothing
    assert out["failed"] == 0
    assert out["after_workers"] >= out["variants"]  # one binary per variant, same hashes as the parent's
    assert out["todo_after_workers"] == 0
    assert out["after_backends"] == out["after_workers"]  # the backends found every variant compiled
    first, second = out["stats"]
    assert first["variants"] == out["variants"] and first["compiled_by_workers"] == 0  # nothing was missing
    assert second == {}
    parallel, serial = (np.array(q) for q in out["qpos"])
    np.testing.assert_array_equal(parallel, serial)
    assert parallel[0, 2] < 0.2  # the box fell


def test_compile_workers_option():
    cpu, gpu = wp.get_device("cpu"), type("Dev", (), {"is_cuda": True})()
    assert resolve_workers("auto", cpu) == 0 and 1 <= resolve_workers("auto", gpu) <= 16
    assert resolve_workers(3, cpu) == 3
    for bad in (-1, "many", 2.5, True):
        with pytest.raises(ValueError, match="sim.warp.compile_workers"):
            resolve_workers(bad, cpu)


# The same scene, its CUDA kernels compiled on this machine (no GPU) for an H100/H200-class card.
PREBUILD_CHILD = """
import json, os, sys, mujoco, warp as wp
from src.sim.backends.warp import WarpBackend, prebuild
from src.sim.backends.warp_compile import CudaTarget, discover, missing

model = mujoco.MjModel.from_xml_string(sys.argv[1])
target = CudaTarget(arch=90, sm_count=132)
sizes = {"substeps": 2, "nconmax": 16, "njmax": 64}
first = prebuild(model, sizes, target, threads=2)
again = prebuild(model, sizes, target)
b = WarpBackend.__new__(WarpBackend)
fns = b.setup(model, 1, substeps=2, device="cpu", nconmax=16, njmax=64)
on_cpu = discover(fns, b._wdev)
as_cuda = discover(fns, b._wdev, target)
cache = wp.config.kernel_cache_dir
files = []
for m, bd in as_cuda:
    name = m.get_module_identifier(bd)
    path = os.path.join(cache, name, name + ".sm90.cubin")
    with open(path, "rb") as f:
        files.append([path, f.read(4).hex(), os.path.exists(os.path.join(cache, name, name + ".meta"))])
out = {"first": first, "again": again, "files": files, "cpu_launches": len(on_cpu),
       "cpu_block_dims": sorted({bd for _, bd in on_cpu}), "cuda_block_dims": sorted({bd for _, bd in as_cuda}),
       "cuda_modules": sorted({m.name for m, _ in as_cuda}), "cpu_modules": sorted({m.name for m, _ in on_cpu}),
       "cpu_objects": sum(n.endswith(".o") for _, _, fs in os.walk(cache) for n in fs),
       "cpu_missing": len(missing(on_cpu, b._wdev))}
print(json.dumps(out))
"""


@pytest.mark.slow  # NVRTC compiling every variant for sm_90: about a minute
def test_prebuild_writes_cuda_binaries_for_every_variant_without_a_gpu(tmp_path):
    env = dict(os.environ, WARP_CACHE_PATH=str(tmp_path / "kernels"), CUDA_VISIBLE_DEVICES="")
    res = subprocess.run(
        [sys.executable, "-c", PREBUILD_CHILD, XML], env=env, capture_output=True, text=True, timeout=900
    )
    assert res.returncode == 0, res.stderr[-3000:]
    out = json.loads(res.stdout.strip().splitlines()[-1])
    first, again = out["first"], out["again"]
    assert first["variants"] > 20 and first["compiled"] == first["variants"] == first["present"]
    assert again["compiled"] == 0 and again["present"] == again["variants"]  # found in the cache, not redone
    assert len(out["files"]) == first["variants"]
    for path, magic, meta in out["files"]:
        assert magic == "7f454c46" and meta, path  # an ELF cubin with its metadata, as Module.load expects
    assert out["cpu_objects"] == 0  # nothing was compiled or run for the CPU
    assert out["cpu_missing"] == out["cpu_launches"]  # and cubins do not count as the CPU's binaries
    # the dry pass took the CUDA side: Warp's CUDA block size where the CPU's is 1, the same modules
    assert out["cpu_block_dims"] == [1] and 256 in out["cuda_block_dims"]
    assert out["cuda_modules"] == out["cpu_modules"]


@pytest.mark.parametrize(
    "override, message",
    [
        ("prebuild.format=elf", "prebuild.format is 'elf'; expected cubin or ptx"),
        ("prebuild.arch=sm90", "prebuild.arch: expected an integer, got 'sm90'"),
    ],
)
def test_prebuild_bad_options_are_one_line_errors(override, message, tmp_path, entry):
    env = {"WARP_CACHE_PATH": str(tmp_path / "kernels")}
    res = entry("src.sim.prebuild", override, f"paths.outputs={tmp_path}", env=env, timeout=300)
    assert res.returncode == 2 and message in res.stderr.strip().splitlines()[-1], res.stderr[-2000:]
    assert not (tmp_path / "kernels").exists()  # nothing written
