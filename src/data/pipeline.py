"""The data stage: a clip's source in, the `demo` artifact's arrays out (`python -m src.data.prepare`).

`demo_request` picks the source format (`data.format`, auto: synthetic for the built-in objects, else
detected under `data.root`), locates the files and makes the provenance: the clip, the data settings and
the source files' identity. `build_demo` reads the whole sequence, slices the clip, optionally resamples it
to the control rate (`data.playback: realtime`) and builds the articulated object model. Where the artifact
lives and whether it is current is the artifact store's business (`src.app.store`).
"""

from __future__ import annotations

import dataclasses
import logging
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from src.artifacts import Provenance
from src.data import arctic, dexmachina
from src.data.clips import SYNTHETIC_OBJECTS, Clip, parse_clip
from src.data.objects import build_object_asset
from src.data.sequence import SIDES, SourceSequence, hinge_range, resample, slice_clip
from src.data.settings import DataSettings
from src.data.synthetic import FPS as SYNTHETIC_FPS
from src.data.synthetic import ensure_synthetic, synthetic_info, synthetic_key
from src.data.synthetic.objects import MASSES as SYNTHETIC_MASSES
from src.errors import StageError

log = logging.getLogger("data.prepare")
DATA_VERSION = 1  # bump when the demo arrays change for the same inputs and settings
FORMATS = ("synthetic", "arctic_raw", "arctic_processed", "dexmachina")
PLAYBACKS = ("demo", "realtime")
SHARED_KEYS = ("playback", "seed", "surface_points", "hinge_margin", "object", "coacd")
SOURCE_KEYS = {
    "synthetic": ("synthetic",),
    "arctic_raw": ("root", "mano_dir", "processed_dir"),
    "arctic_processed": ("root", "processed_dir"),
    "dexmachina": ("root",),
}


@dataclass
class Source:
    """A located source: its format, an identity of the files it reads, and how to read them."""

    fmt: str
    identity: dict[str, Any]
    read: Callable[[], SourceSequence]


def _value(v: Any) -> Any:
    return dataclasses.asdict(v) if dataclasses.is_dataclass(v) else v


def clip_of(c: Mapping[str, Any]) -> Clip:
    """The clip of the `clip` config node (its name omits subject and use, so read the fields)."""
    try:
        clip = parse_clip(f"{c['obj']}-{c['start']}-{c['end']}-{c['subject']}-{c['use']}")
    except (ValueError, KeyError) as e:
        raise StageError(f"clip: {e}") from None
    return clip


def _stat(path: Path) -> list[Any]:
    """Identity of a file (name, size, mtime) or of a folder's files; cheap, changes when data changes."""
    if path.is_dir():
        return [[p.name, *_stat(p)[1:]] for p in sorted(path.iterdir()) if p.is_file()]
    st = path.stat()
    return [str(path.resolve()), st.st_size, st.st_mtime_ns]


def detect_format(root: Path, clip: Clip, processed_dir: str | None) -> str:
    """dexmachina if `processed/sXX/*.npy` exists, else the ARCTIC layout that has this clip."""
    proc = root / "processed"
    if proc.is_dir() and any(proc.glob("s[0-9][0-9]/*.npy")):
        return "dexmachina"
    layout = arctic.find_layout(root, processed_dir)
    if layout.processed is not None and (layout.processed / clip.subject / f"{clip.sequence}.npy").is_file():
        return "arctic_processed"
    if layout.raw is not None:
        return "arctic_raw"
    if layout.processed is not None:
        return "arctic_processed"
    raise StageError(
        f"data.root: {root} holds no ARCTIC (raw_seqs/, processed/seqs/) or DexMachina (processed/sXX/) data"
    )


def resolve_format(data: DataSettings, clip: Clip) -> str:
    fmt = str(data.format)
    if fmt not in ("auto", *FORMATS):
        raise StageError(f"data.format: unknown format '{fmt}'; valid: auto, {', '.join(FORMATS)}")
    if fmt == "synthetic" and clip.obj not in SYNTHETIC_OBJECTS:
        raise StageError(
            f"clip {clip.name}: unknown synthetic object '{clip.obj}'; valid: {', '.join(SYNTHETIC_OBJECTS)}"
        )
    if fmt == "synthetic" or fmt == "auto" and clip.obj in SYNTHETIC_OBJECTS:
        if data.root is not None:
            log.warning("data.root=%s is ignored: clip %s is built-in synthetic data", data.root, clip.name)
        return "synthetic"
    if fmt != "auto":
        return fmt
    if data.root is None:
        raise StageError(
            f"clip {clip.name}: '{clip.obj}' is not a built-in synthetic object ({', '.join(SYNTHETIC_OBJECTS)}); "
            f"for ARCTIC or DexMachina data set data.root=<folder>"
        )
    return detect_format(Path(str(data.root)), clip, data.processed_dir)


def _root(data: DataSettings) -> Path:
    if data.root is None:
        raise StageError(f"data.root: needed for data.format={data.format}")
    return Path(str(data.root))


def open_source(data: DataSettings, clip: Clip, fmt: str, cache: Path) -> Source:
    """Locate the files of the clip (cheap, with clear errors) without reading them."""
    if fmt == "synthetic":
        if clip.subject != "s01" or clip.use != "u01":
            raise StageError(
                f"clip {clip.full_name}: synthetic object '{clip.obj}' has one sequence, s01/u01 "
                f"(got {clip.subject}/{clip.use})"
            )
        syn_cfg, seed = dataclasses.asdict(data.synthetic), data.seed

        def read_synthetic() -> SourceSequence:
            folder = ensure_synthetic(clip.obj, seed, syn_cfg, cache)
            layout = arctic.find_layout(folder)
            seq = arctic.read(arctic.locate(layout, clip, "arctic_processed", None), clip, "arctic_processed")
            info = synthetic_info(folder)
            parts = dataclasses.replace(seq.parts, masses=SYNTHETIC_MASSES[clip.obj])  # ARCTIC-like part masses
            fields = {**seq.__dict__, "source": "synthetic", "fps": SYNTHETIC_FPS, "meta": info, "parts": parts}
            return SourceSequence(**fields)

        return Source(fmt, {"synthetic": synthetic_key(clip.obj, seed, syn_cfg)}, read_synthetic)
    root = _root(data)
    if fmt == "dexmachina":
        files = dexmachina.locate(root, clip)
        return Source(fmt, {k: _stat(v) for k, v in files.items()}, lambda: dexmachina.read(files, clip))
    layout = arctic.find_layout(root, data.processed_dir)
    files = arctic.locate(layout, clip, fmt, data.mano_dir)
    return Source(fmt, {k: _stat(v) for k, v in files.items()}, lambda: arctic.read(files, clip, fmt))


def provenance(data: DataSettings, clip: Clip, source: Source, control_dt: float) -> Provenance:
    keys = SHARED_KEYS + SOURCE_KEYS[source.fmt]
    config = {
        "clip": clip.to_dict(),
        "data": {k: _value(getattr(data, k)) for k in keys},
        "format": source.fmt,
        "source": source.identity,
        "version": DATA_VERSION,
    }
    if data.playback == "realtime":
        config["control_dt"] = control_dt
    return Provenance(stage="data", config=config, inputs={})


@dataclass
class DemoRequest:
    """A clip's demo as the config asks for it: the clip, its located source and the provenance."""

    clip: Clip
    source: Source
    provenance: Provenance

    @property
    def name(self) -> str:
        """The artifact's file name stem, before its key: `<clip>-<format>`."""
        return f"{self.clip.full_name}-{self.source.fmt}"


def _arrays(seq: SourceSequence, part_points: np.ndarray) -> dict[str, np.ndarray]:
    f32 = lambda a: np.asarray(a, dtype=np.float32)  # noqa: E731
    out = {
        "obj_pos": f32(seq.obj_pos),
        "obj_quat": f32(seq.obj_quat),
        "obj_hinge": f32(seq.obj_hinge),
        "part_points": f32(part_points),
    }
    for side in SIDES:
        h = seq.hands[side]
        out[f"{side}/joints"] = f32(h.joints)
        out[f"{side}/wrist_quat"] = f32(h.wrist_quat)
        if h.verts is not None:
            out[f"{side}/verts"] = f32(h.verts)
        if h.contacts is not None:
            out[f"{side}/contacts"] = f32(h.contacts)
            out[f"{side}/contact_part"] = np.asarray(h.contact_part, dtype=np.int8)
    return out


def _synthetic_meta(info: dict[str, Any], clip: Clip) -> dict[str, Any]:
    """Held-grasp frame ranges of a synthetic clip, in clip frames (for tests and inspection)."""
    held = {}
    for side, ranges in info["held"].items():
        held[side] = [
            [max(a, clip.start) - clip.start, min(b, clip.end) - clip.start, part]
            for a, b, part in ranges
            if b > clip.start and a < clip.end
        ]
    return {"held": held, "params": info["params"], "seed": info["seed"]}


def build_demo(
    data: DataSettings, req: DemoRequest, path: Path, cache: Path, control_dt: float
) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """The demo's arrays and meta (`path`, where it will be written, anchors the object model's relative path;
    `cache` holds the object models; `control_dt` is the environment's step, for realtime playback)."""
    clip, source = req.clip, req.source
    full = source.read()
    limits = hinge_range(full.obj_hinge, data.hinge_margin)
    if data.object.hinge_limits == "source" and full.parts.hinge_limits is not None:
        limits = full.parts.hinge_limits  # the source's URDF range (the reference's)
    seq = slice_clip(full, clip)
    source_fps = seq.fps
    if data.playback == "realtime":
        seq = resample(seq, 1.0 / control_dt)
    asset = build_object_asset(full.parts, limits, data.object_params, cache)
    meta = {
        "clip": clip.full_name,
        "clip_name": clip.name,
        "object": clip.obj,
        "source": source.fmt,
        "sequence": seq.name,
        "frames": [clip.start, clip.end],
        "sequence_frames": full.num_frames,
        "fps": seq.fps,
        "source_fps": source_fps,
        "playback": data.playback,
        "control_dt": control_dt,
        "object_asset": os.path.relpath(asset.folder.resolve(), path.parent.resolve()),  # portable cache
        "hinge_range": list(asset.hinge_range),
        "part_names": list(asset.part_names),
        "masses": list(asset.masses),
        "source_files": list(full.files),
        "conventions": {
            "units": "m, rad",
            "up": "z",
            "quat": "wxyz",
            "obj_pose": "canonical (bottom part) frame; top = canonical rotated by obj_hinge about -z",
            "wrist_quat": "MANO hand frame -> world, about joint 0 (src/data/synthetic/hand.py)",
            "contacts": "world frame",
        },
    }
    if full.source == "synthetic":
        meta["synthetic"] = _synthetic_meta(full.meta, clip)
    return _arrays(seq, asset.part_points), meta


def demo_request(data: DataSettings, clip: Clip, cache: Path, control_dt: float) -> DemoRequest:
    """Check the data settings and locate the clip's source (cheap: nothing is read)."""
    if data.playback not in PLAYBACKS:
        raise StageError(f"data.playback: unknown mode '{data.playback}'; valid: {', '.join(PLAYBACKS)}")
    fmt = resolve_format(data, clip)
    source = open_source(data, clip, fmt, cache)
    return DemoRequest(clip, source, provenance(data, clip, source, control_dt))
