"""The eval summary: one small JSON file per evaluation, `<run dir>/eval/<name>-eval.json`.

`src.eval.evaluate` writes it beside the eval artifact (`<name>-eval.npz`, the per-frame arrays), and
results folders keep only the summary: the run, the checkpoint, the ADD-AUC of every episode and the
clip's floor (`src.eval.metrics.static_floor`). `src.eval.heatmap` and `src.eval.report` read it.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from src.artifacts import Artifact, ArtifactError, write_text_atomic

SCHEMA = "eval-summary/1"
# field -> type of its value (None allowed only where OPTIONAL says so)
FIELDS: dict[str, type | tuple[type, ...]] = {
    "schema": str,
    "method": str,
    "tag": str,
    "hand": str,
    "clip": str,
    "seed": int,
    "checkpoint": str,  # best | last | kinematic | another checkpoint's stem
    "iteration": int,
    "env_steps": int,
    "train_wall_s": (int, float),
    "episodes": int,
    "tau_max": (int, float),
    "add_auc": (int, float),
    "add_auc_std": (int, float),
    "floor": (int, float),
    "episode_add_auc": list,
    "episode_frames_alive": list,
}
OPTIONAL = {"iteration", "env_steps", "train_wall_s", "floor"}  # a replay trains nothing; old evals lack a floor


def summarise(art: Artifact, name: str, floor: float | None) -> dict[str, Any]:
    """The summary of a loaded eval artifact `art` of checkpoint `name` (its file's stem before -eval)."""
    m = art.meta
    named = art.provenance.config.get("run", {}).get("run", {})
    tag = (named.get("tag") or "") + (named.get("variant") or "")  # run.tag, then the overrides' name
    auc = [round(float(a), 6) for a in art["add_auc"]]
    alive = [int(n) for n in art["alive"].sum(axis=1)]
    mean = sum(auc) / len(auc)
    std = math.sqrt(sum((a - mean) ** 2 for a in auc) / len(auc))
    out = {
        "schema": SCHEMA,
        "method": str(m["method"]),
        "tag": str(tag),
        "hand": str(m["hand"]),
        "clip": str(m["clip"]),
        "seed": int(m["seed"]),
        "checkpoint": name,
        "iteration": m.get("iteration"),
        "env_steps": m.get("env_steps"),
        "train_wall_s": None if m.get("train_wall_s") is None else round(float(m["train_wall_s"]), 3),
        "episodes": len(auc),
        "tau_max": float(m.get("tau_max", 0.1)),
        "add_auc": round(mean, 6),
        "add_auc_std": round(std, 6),
        "floor": None if floor is None else round(float(floor), 6),
        "episode_add_auc": auc,
        "episode_frames_alive": alive,
    }
    check(out, "summary")
    return out


def check(summary: Any, where: str) -> dict[str, Any]:
    """`summary` if it has every field with the right type; else ArtifactError naming `where` and the field."""
    if not isinstance(summary, dict):
        raise ArtifactError(f"{where}: expected a JSON object, got {type(summary).__name__}")
    if summary.get("schema") != SCHEMA:
        raise ArtifactError(f"{where}: field 'schema' is {summary.get('schema')!r}, expected {SCHEMA!r}")
    for key, kind in FIELDS.items():
        if key not in summary:
            raise ArtifactError(f"{where}: missing field '{key}'")
        value = summary[key]
        if value is None and key in OPTIONAL:
            continue
        if isinstance(value, bool) or not isinstance(value, kind):
            raise ArtifactError(f"{where}: field '{key}' is {value!r}, expected {_kind_name(kind)}")
    episodes = summary["episodes"]
    for key in ("episode_add_auc", "episode_frames_alive"):
        if len(summary[key]) != episodes:
            raise ArtifactError(f"{where}: field '{key}' has {len(summary[key])} values, 'episodes' says {episodes}")
    return summary


def _kind_name(kind: type | tuple[type, ...]) -> str:
    kinds = kind if isinstance(kind, tuple) else (kind,)
    return " or ".join(k.__name__ for k in kinds)


def write(path: Path, summary: dict[str, Any]) -> Path:
    """Write a checked summary as stable JSON (sorted keys, one field a line)."""
    check(summary, str(path))
    return write_text_atomic(path, json.dumps(summary, indent=1, sort_keys=True) + "\n")


def load(path: Path) -> dict[str, Any]:
    """Read and check a summary; ArtifactError with the file and the field when it is not one."""
    try:
        data = json.loads(Path(path).read_text())
    except FileNotFoundError:
        raise ArtifactError(f"{path}: no such file") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise ArtifactError(f"{path}: not valid JSON ({e})") from None
    return check(data, str(path))
