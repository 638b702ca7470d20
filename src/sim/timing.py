"""Wall-clock timing that includes the device's queued work (benchmarks and profiling runs only)."""

from __future__ import annotations

import time
from collections.abc import Callable

import torch


def device_name(device: torch.device) -> str:
    """The card's name (spaces as underscores), or the CPU's with its thread count: what benchmarks print."""
    if device.type == "cuda":
        return torch.cuda.get_device_name(device).replace(" ", "_")
    import platform

    return f"cpu-{platform.processor() or platform.machine()}-{torch.get_num_threads()}threads"


def sync(device: torch.device) -> None:
    """Wait for the work queued on `device` (no-op on the CPU)."""
    if device.type == "cuda":
        torch.cuda.synchronize(device)


def timed(fn: Callable, parts: dict[str, float], key: str, device: torch.device) -> Callable:
    """`fn` adding its wall time, device work included, to parts[key]. The synchronisations this needs
    slow a GPU loop a little, so it is for benchmarks and profiling runs only."""

    def run(*args):
        sync(device)
        t = time.perf_counter()
        out = fn(*args)
        sync(device)
        parts[key] = parts.get(key, 0.0) + time.perf_counter() - t
        return out

    return run
