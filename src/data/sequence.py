"""The in-memory demonstration every reader produces, its validation, clip slicing and resampling.

Readers return a `SourceSequence` for the whole recorded sequence in project units (metres, wxyz, z up,
ARCTIC/MANO joint order); `prepare` slices it to the clip and optionally resamples it to real time.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from src.data.clips import Clip
from src.data.objects import PartMeshes
from src.data.rotations import continuous, slerp
from src.errors import StageError

SIDES = ("left", "right")


@dataclass(frozen=True)
class HandTrack:
    """One hand over T frames (world frame)."""

    joints: np.ndarray  # (T, 21, 3) m, ARCTIC/MANO order
    wrist_quat: np.ndarray  # (T, 4) wxyz, MANO global orientation
    verts: np.ndarray | None = None  # (T, V, 3) m, hand surface points
    contacts: np.ndarray | None = None  # (T, C, 3) m, object-surface contact points, world frame
    contact_part: np.ndarray | None = None  # (T, C) int8: 0 bottom, 1 top, -1 none


@dataclass(frozen=True)
class SourceSequence:
    """A whole recorded (or generated) sequence, before slicing."""

    name: str  # e.g. s01/ketchup_use_01
    source: str  # format name
    fps: float  # frame rate of the frames as stored
    obj_pos: np.ndarray  # (T, 3) m, canonical-frame origin in the world
    obj_quat: np.ndarray  # (T, 4) wxyz
    obj_hinge: np.ndarray  # (T,) rad
    hands: dict[str, HandTrack]
    parts: PartMeshes
    files: tuple[str, ...] = ()
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def num_frames(self) -> int:
        return len(self.obj_hinge)


def checked(a: Any, shape: tuple[int | None, ...], where: str | Path, name: str) -> np.ndarray:
    """`a` as float64 with the given shape (None: any size) and only finite values, else StageError."""
    try:
        arr = np.asarray(a, dtype=np.float64)
    except (TypeError, ValueError):
        raise StageError(f"{where}: field '{name}' is not a numeric array") from None
    ok = arr.ndim == len(shape) and all(s is None or s == n for s, n in zip(shape, arr.shape, strict=False))
    if not ok:
        want = "(" + ", ".join("*" if s is None else str(s) for s in shape) + ")"
        raise StageError(f"{where}: field '{name}' has shape {arr.shape}, expected {want}")
    if not np.isfinite(arr).all():
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise StageError(f"{where}: field '{name}' holds NaN or inf (first at index {tuple(int(i) for i in bad)})")
    return arr


def check_lengths(where: str | Path, **arrays: np.ndarray | None) -> int:
    """All given arrays have the same number of frames; return it."""
    lengths = {k: len(v) for k, v in arrays.items() if v is not None}
    if len(set(lengths.values())) > 1:
        desc = ", ".join(f"'{k}' {n}" for k, n in lengths.items())
        raise StageError(f"{where}: fields have different frame counts ({desc})")
    return next(iter(lengths.values()))


def _map_hands(seq: SourceSequence, fn: Any) -> dict[str, HandTrack]:
    out = {}
    for side, h in seq.hands.items():
        out[side] = HandTrack(**{k: None if v is None else fn(k, v) for k, v in h.__dict__.items()})
    return out


def slice_clip(seq: SourceSequence, clip: Clip) -> SourceSequence:
    """Frames [clip.start, clip.end) of the sequence; StageError if the clip runs past its end."""
    n = seq.num_frames
    if clip.end > n:
        raise StageError(
            f"clip {clip.name}: frames {clip.start}-{clip.end} are outside sequence {seq.name}, which has {n} "
            f"frames (0-{n}) in {seq.files[0] if seq.files else seq.source}"
        )
    s = slice(clip.start, clip.end)
    return replace(
        seq,
        obj_pos=seq.obj_pos[s],
        obj_quat=seq.obj_quat[s],
        obj_hinge=seq.obj_hinge[s],
        hands=_map_hands(seq, lambda _k, v: v[s]),
    )


def resample(seq: SourceSequence, fps: float) -> SourceSequence:
    """Resample to `fps` over the same time span: linear for positions and angles, slerp for rotations,
    nearest frame for contacts (which cannot be interpolated)."""
    if abs(fps - seq.fps) < 1e-4 * fps:  # e.g. 60 Hz data at a 1/60.0000024 s control step
        return seq
    n = seq.num_frames
    t_src = np.arange(n) / seq.fps
    t_new = np.arange(int(np.floor(t_src[-1] * fps + 1e-9)) + 1) / fps
    nearest = np.clip(np.rint(t_new * seq.fps).astype(int), 0, n - 1)

    def lin(a: np.ndarray) -> np.ndarray:
        flat = a.reshape(n, -1)
        out = np.stack([np.interp(t_new, t_src, flat[:, i]) for i in range(flat.shape[1])], axis=1)
        return out.reshape(len(t_new), *a.shape[1:])

    def per_field(key: str, v: np.ndarray) -> np.ndarray:
        if key == "wrist_quat":
            return slerp(t_src, v, t_new)
        if key in ("contacts", "contact_part"):
            return v[nearest]
        return lin(v)

    return replace(
        seq,
        fps=float(fps),
        obj_pos=lin(seq.obj_pos),
        obj_quat=slerp(t_src, seq.obj_quat, t_new),
        obj_hinge=lin(seq.obj_hinge),
        hands=_map_hands(seq, per_field),
    )


def hinge_range(hinge: np.ndarray, margin: float) -> tuple[float, float]:
    """Joint limits from the demonstrated range, widened by `margin` and never below 0."""
    lo, hi = float(np.min(hinge)), float(np.max(hinge))
    return max(0.0, lo - margin), max(hi + margin, margin)


def normalised(q: np.ndarray) -> np.ndarray:
    """Unit, sign-continuous quaternions (T, 4)."""
    q = np.asarray(q, dtype=np.float64)
    return continuous(q / np.linalg.norm(q, axis=-1, keepdims=True))
