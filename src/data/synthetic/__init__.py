"""Synthetic demonstrations shipped with the project: procedural objects and scripted bimanual motion.

`ensure_synthetic` writes one object's demonstration as an ARCTIC-style tree, so the same readers and
the same asset builder handle it as real data:
    <cache>/synthetic/<obj>-<key>/
        meta/object_vtemplates/<obj>/mesh.obj (mm) + parts.json
        raw_seqs/s01/<obj>_use_01.object.npy            (T, 7): hinge, axis-angle, translation mm
        processed/seqs/s01/<obj>_use_01.npy             world_coord joints/verts, params (ARCTIC keys)
        synthetic.json                                  motion amounts, frame ranges of held grasps
Generation is deterministic in (data.seed, data.synthetic.*) and takes about a second per object.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import pickle
import shutil
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from src.artifacts import canonical_json
from src.data.clips import SYNTHETIC_OBJECTS
from src.data.rotations import quat_to_aa
from src.data.synthetic.hand import HandModel
from src.data.synthetic.motions import generate, sample_params
from src.data.synthetic.objects import OBJECTS, write_template

log = logging.getLogger("data.synthetic")
GENERATOR_VERSION = 2  # bump when the generated data changes for the same settings
SUBJECT, USE = "s01", "u01"
FPS = 60.0


def synthetic_key(obj: str, seed: int, cfg: dict[str, Any]) -> str:
    payload = {"version": GENERATOR_VERSION, "obj": obj, "seed": int(seed), "cfg": cfg}
    return hashlib.sha256(canonical_json(payload).encode()).hexdigest()[:16]


def _write(folder: Path, obj_name: str, seed: int, cfg: dict[str, Any]) -> None:
    obj = OBJECTS[obj_name]
    params = sample_params(cfg, seed, SYNTHETIC_OBJECTS.index(obj_name))
    hand = HandModel(scale=float(cfg["hand_scale"]))
    demo = generate(obj, params, hand, clearance=float(cfg["clearance"]))
    write_template(obj, folder / "meta" / "object_vtemplates" / obj_name)
    seq = f"{obj_name}_use_{USE[1:]}"
    raw = folder / "raw_seqs" / SUBJECT
    raw.mkdir(parents=True)
    obj_rot = quat_to_aa(demo.obj_quat)
    table = np.concatenate([demo.obj_hinge[:, None], obj_rot, demo.obj_pos * 1000.0], axis=1)  # ARCTIC units
    np.save(raw / f"{seq}.object.npy", table.astype(np.float32))
    world = {}
    p = {"obj_arti": demo.obj_hinge.astype(np.float32), "obj_rot": obj_rot.astype(np.float32)}
    p["obj_trans"] = (demo.obj_pos * 1000.0).astype(np.float32)
    for side, k in (("left", "l"), ("right", "r")):
        world[f"joints.{side}"] = demo.joints[side].astype(np.float32)
        world[f"verts.{side}"] = demo.verts[side].astype(np.float32)
        p[f"rot_{k}"] = quat_to_aa(demo.wrist_quat[side]).astype(np.float32)
    proc = folder / "processed" / "seqs" / SUBJECT
    proc.mkdir(parents=True)
    np.save(proc / f"{seq}.npy", np.array({"world_coord": world, "params": p}, dtype=object), allow_pickle=True)
    info = {
        "object": obj_name,
        "seed": int(seed),
        "fps": FPS,
        "frames": int(len(demo.obj_hinge)),
        "params": {k: float(v) for k, v in params.__dict__.items()},
        "held": {s: [list(r) for r in v] for s, v in demo.grasps.items()},
        "version": GENERATOR_VERSION,
    }
    (folder / "synthetic.json").write_text(json.dumps(info, indent=1))


def ensure_synthetic(obj: str, seed: int, cfg: dict[str, Any], cache_dir: str | os.PathLike) -> Path:
    """The root of the generated tree for `obj` (built on first use, then reused)."""
    if obj not in OBJECTS:
        raise KeyError(obj)
    base = Path(cache_dir) / "synthetic"
    folder = base / f"{obj}-{synthetic_key(obj, seed, cfg)}"
    if (folder / "synthetic.json").exists():
        problem = check_synthetic(folder, obj)
        if problem is None:
            return folder
        log.warning("cached synthetic clip %s is unusable (%s); rebuilding it", folder, problem)
        shutil.rmtree(folder, ignore_errors=True)
    base.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{obj}-", dir=base))
    try:
        _write(tmp, obj, seed, cfg)
        try:
            os.rename(tmp, folder)
        except OSError:  # made meanwhile by another process
            if not (folder / "synthetic.json").exists():
                raise
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return folder


def _empty(path: Path) -> None:
    raise ValueError(f"{path.name} is empty")


def check_synthetic(folder: Path, obj: str) -> str | None:
    """Why a generated folder cannot be used (a file missing, truncated or unreadable), or None."""
    seq = f"{obj}_use_{USE[1:]}"
    files = {
        "synthetic.json": lambda p: json.loads(p.read_text()),
        f"raw_seqs/{SUBJECT}/{seq}.object.npy": np.load,
        f"processed/seqs/{SUBJECT}/{seq}.npy": lambda p: np.load(p, allow_pickle=True).item(),
        f"meta/object_vtemplates/{obj}/parts.json": lambda p: json.loads(p.read_text()),
        f"meta/object_vtemplates/{obj}/mesh.obj": lambda p: p.stat().st_size or _empty(p),
    }
    for name, read in files.items():
        try:
            read(folder / name)
        except (OSError, ValueError, EOFError, json.JSONDecodeError, pickle.UnpicklingError) as e:
            return f"{name}: {type(e).__name__}"
    return None


def synthetic_info(folder: str | os.PathLike) -> dict[str, Any]:
    return json.loads((Path(folder) / "synthetic.json").read_text())
