"""Training checkpoints (`last.pt`, `best.pt`) and the run directory's bookkeeping.

A checkpoint holds everything a resumed run needs to continue exactly where it stopped: the learner
(networks, normalisers, optimiser, learning rate), the curriculum state, counters and RNG states, and the
resolved config it was trained with. Writes are atomic. `policy.npz` (the `policy` artifact) carries the
observation normaliser and action bounds for tools that only run the policy.
"""

from __future__ import annotations

import copy
import logging
import os
import random
import tempfile
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
import torch

from src import artifacts
from src.errors import StageError
from src.rundir import UNNAMED_KEYS

# Keys that may differ between an interrupted run and its continuation: the budget, the evaluations during
# training, and every key that does not name the run directory (src/rundir.py), such as where files live.
RESUMABLE_KEYS = (
    "rl.max_epochs",
    "rl.max_minutes",
    "rl.eval_every",
    "rl.unstable_fraction",
    "rl.unstable_epochs",
    "run.variant",  # the directory's name says it; runs from before run.variant existed lack the key
    "run.overrides",
    *UNNAMED_KEYS,
)


def save(path: Path, payload: dict[str, Any]) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    os.close(fd)
    try:
        torch.save(payload, tmp)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def to_host(payload: Any) -> Any:
    """A copy of `payload` whose tensors live in host memory and share nothing with the originals (which
    training goes on changing in place)."""
    if isinstance(payload, torch.Tensor):
        t = payload.detach()
        return t.cpu() if t.device.type != "cpu" else t.clone()
    if isinstance(payload, dict):  # a shallow copy keeps the mapping's type and a state dict's _metadata
        out = copy.copy(payload)
        for k, v in payload.items():
            out[k] = to_host(v)
        return out
    if isinstance(payload, list | tuple):
        return type(payload)(to_host(v) for v in payload)
    return payload


class BackgroundSaver:
    """`save` in a worker thread, one file at a time: the payload is copied to host memory on the caller's
    thread (a consistent snapshot), the pickling and the disk write go on while training continues. A
    failed write raises at the next `save` or at `wait`."""

    def __init__(self) -> None:
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="checkpoint")
        self._pending: Future | None = None

    def save(self, path: Path, payload: dict[str, Any]) -> None:
        snapshot = to_host(payload)
        self.wait()
        self._pending = self._pool.submit(save, path, snapshot)

    def wait(self, quiet: bool = False) -> None:
        """Until the pending write is on disk; its error is raised (`quiet`: logged, as when another error
        is already on its way up)."""
        pending, self._pending = self._pending, None
        if pending is None:
            return
        try:
            pending.result()
        except Exception as e:
            if not quiet:
                raise
            logging.getLogger("train").error("a checkpoint could not be written: %s", e)

    def close(self) -> None:
        try:
            self.wait()
        finally:
            self._pool.shutdown(wait=True)


def load(path: Path, device: torch.device | str = "cpu") -> dict[str, Any]:
    if not path.is_file():
        raise StageError(f"{path}: no such checkpoint")
    try:
        return torch.load(path, map_location=device, weights_only=False)
    except Exception as e:  # noqa: BLE001 - any unreadable file gets the same one-line answer
        raise StageError(f"{path}: not a readable checkpoint ({type(e).__name__}: {e})") from None


def rng_state() -> dict[str, Any]:
    state = {"torch": torch.get_rng_state(), "numpy": np.random.get_state(), "python": random.getstate()}
    if torch.cuda.is_available():
        state["cuda"] = torch.cuda.get_rng_state_all()
    return state


def set_rng_state(state: dict[str, Any]) -> None:
    torch.set_rng_state(state["torch"])
    np.random.set_state(state["numpy"])
    random.setstate(state["python"])
    if "cuda" in state and torch.cuda.is_available():
        torch.cuda.set_rng_state_all(state["cuda"])


def seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)


def _flatten(d: Any, prefix: str = "") -> dict[str, Any]:
    if not isinstance(d, dict):
        return {prefix: d}
    out: dict[str, Any] = {}
    for k, v in d.items():
        out.update(_flatten(v, f"{prefix}.{k}" if prefix else str(k)))
    return out


def config_difference(stored: dict[str, Any], current: dict[str, Any]) -> str | None:
    """The first setting (dotted key) in which two resolved configs differ, ignoring budget keys."""
    a, b = _flatten(stored), _flatten(current)
    for key in sorted(set(a) | set(b)):
        if any(key == k or key.startswith(k + ".") for k in RESUMABLE_KEYS):
            continue
        if a.get(key) != b.get(key):
            return f"{key}: {a.get(key)!r} in the run, {b.get(key)!r} now"
    return None


def save_policy_artifact(
    path: Path,
    obs_mean: torch.Tensor,
    obs_std: torch.Tensor,
    act_dim: int,
    provenance: artifacts.Provenance,
    meta: dict[str, Any],
) -> Path:
    arrays = {
        "obs_mean": obs_mean.detach().cpu().float().numpy(),
        "obs_std": obs_std.detach().cpu().float().numpy(),
        "action_low": -np.ones(act_dim, np.float32),
        "action_high": np.ones(act_dim, np.float32),
    }
    return artifacts.save(path, "policy", arrays, provenance, meta)
