"""ARCTIC readers: the raw layout and the processed layout (output of ARCTIC's process_seqs).

Layout under `data.root` (either ARCTIC's `arctic_data/data` folder or the ARCTIC repository root):
    meta/object_vtemplates/<obj>/       mesh.obj (mm) + parts.json (per vertex: 1 top, 0 bottom), and
                                        optionally top.obj / bottom.obj (mm), used when present
    raw_seqs/sXX/<obj>_use_NN.object.npy   (T, 7): hinge rad, axis-angle (world), translation mm
    raw_seqs/sXX/<obj>_use_NN.mano.npy     pickled dict per side: rot (T,3), pose (T,45), trans (T,3),
                                        shape (10,) -- needs the MANO model (data.mano_dir)
    processed[_verts]/seqs/sXX/<obj>_use_NN.npy  (also under outputs/, or data.processed_dir)
        pickled dict: world_coord {joints.left/right (T,21,3) m, [verts.left/right (T,778,3) m]},
        params {obj_arti (T,), obj_rot (T,3), obj_trans (T,3) mm, rot_l/rot_r (T,3) axis-angle}
ARCTIC is recorded at 30 fps. Object poses follow ARCTIC: the top part is rotated by the hinge angle
about the canonical -z axis, then both parts by the global rotation and translation.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from src.data.clips import Clip
from src.data.mano import MODEL_FILES, load_mano_model, mano_forward
from src.data.meshes import read_obj, submesh
from src.data.objects import PartMeshes
from src.data.rotations import aa_to_quat
from src.data.sequence import SIDES, HandTrack, SourceSequence, check_lengths, checked, normalised
from src.errors import StageError

ARCTIC_FPS = 30.0
MM = 0.001
SUBJECT_RE = re.compile(r"^s\d{2}$")
SIDE_KEY = {"left": "l", "right": "r"}


@dataclass(frozen=True)
class ArcticLayout:
    """Where the parts of an ARCTIC tree were found (None: absent)."""

    root: Path
    meta: Path | None
    raw: Path | None
    processed: Path | None


def _first_dir(*candidates: Path) -> Path | None:
    return next((c for c in candidates if c.is_dir()), None)


def find_layout(root: str | Path, processed_dir: str | Path | None = None) -> ArcticLayout:
    root = Path(root)
    if not root.is_dir():
        raise StageError(f"data.root: folder {root} does not exist")
    data = [root, root / "arctic_data" / "data", root / "data"]
    meta = _first_dir(*[d / "meta" for d in data])
    raw = _first_dir(*[d / "raw_seqs" for d in data])
    if processed_dir is not None:
        processed = Path(processed_dir)
        if not processed.is_dir():
            raise StageError(f"data.processed_dir: folder {processed} does not exist")
    else:
        bases = [root, root / "outputs"]
        processed = _first_dir(*[b / name / "seqs" for b in bases for name in ("processed_verts", "processed")])
    return ArcticLayout(root, meta, raw, processed)


def _listing(folder: Path, pattern: str, strip: str) -> list[str]:
    return sorted({p.name[: -len(strip)] if strip else p.name for p in folder.glob(pattern)})


def sequence_file(folder: Path, clip: Clip, suffix: str, what: str) -> Path:
    """`folder/sXX/<seq><suffix>`, or StageError naming what is missing and what exists."""
    subj = folder / clip.subject
    if not subj.is_dir():
        found = sorted(p.name for p in folder.iterdir() if p.is_dir() and SUBJECT_RE.match(p.name))
        raise StageError(f"{what}: subject {clip.subject} not found in {folder} (found: {', '.join(found) or 'none'})")
    path = subj / f"{clip.sequence}{suffix}"
    if path.is_file():
        return path
    seqs = _listing(subj, f"*{suffix}", suffix)
    objects = sorted({s.split("_")[0] for s in seqs})
    if clip.obj not in objects:
        raise StageError(
            f"{what}: unknown object '{clip.obj}' for {clip.subject} in {subj} (found: {', '.join(objects) or 'none'})"
        )
    same = [s for s in seqs if s.startswith(clip.obj + "_")]
    raise StageError(f"{what}: no sequence {clip.sequence} in {subj} (found: {', '.join(same)})")


def template_dir(layout: ArcticLayout, obj: str) -> Path:
    if layout.meta is None:
        raise StageError(f"data.root: no meta/object_vtemplates under {layout.root} (ARCTIC's meta.zip)")
    base = layout.meta / "object_vtemplates"
    folder = base / obj
    if not folder.is_dir():
        found = sorted(p.name for p in base.iterdir() if p.is_dir()) if base.is_dir() else []
        raise StageError(f"{base}: unknown object '{obj}' (found: {', '.join(found) or 'none'})")
    return folder


def load_template(folder: Path, name: str) -> PartMeshes:
    """Part meshes of an ARCTIC object template, converted to metres."""
    top, bottom = folder / "top.obj", folder / "bottom.obj"
    if top.is_file() and bottom.is_file():
        return PartMeshes(name, read_obj(bottom).scaled(MM), read_obj(top).scaled(MM), source=(str(bottom), str(top)))
    mesh_p, parts_p = folder / "mesh.obj", folder / "parts.json"
    mesh = read_obj(mesh_p)
    if not parts_p.is_file():
        raise StageError(f"{parts_p}: part labels not found (needed to split mesh.obj into bottom and top)")
    try:
        labels = np.asarray(json.loads(parts_p.read_text()), dtype=np.int64).reshape(-1)
    except (ValueError, TypeError) as e:
        raise StageError(f"{parts_p}: not a JSON list of part labels ({e})") from None
    if len(labels) != len(mesh.vertices):
        raise StageError(f"{parts_p}: has {len(labels)} labels but {mesh_p} has {len(mesh.vertices)} vertices")
    parts = {}
    for label, part in ((0, "bottom"), (1, "top")):
        sub = submesh(mesh, labels == label)
        if len(sub.faces) < 4:
            raise StageError(f"{parts_p}: the {part} part (label {label}) has no faces in {mesh_p}")
        parts[part] = sub.scaled(MM)
    return PartMeshes(name, parts["bottom"], parts["top"], source=(str(mesh_p), str(parts_p)))


def load_pickled_dict(path: Path, what: str) -> dict[str, Any]:
    try:
        obj = np.load(path, allow_pickle=True)
        obj = obj.item() if isinstance(obj, np.ndarray) and obj.dtype == object and obj.shape == () else obj
    except (OSError, ValueError, EOFError) as e:
        raise StageError(f"{path}: not a readable {what} file ({e})") from None
    if not isinstance(obj, dict):
        raise StageError(f"{path}: not a {what} file (expected a pickled dict, found {type(obj).__name__})")
    return obj


def _field(d: dict[str, Any], key: str, path: Path, group: str) -> Any:
    if key not in d:
        raise StageError(f"{path}: field '{group}.{key}' is missing")
    return d[key]


def read_object_npy(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ARCTIC `.object.npy` (T, 7) -> obj_pos (T, 3) m, obj_quat (T, 4) wxyz, hinge (T,)."""
    try:
        raw = np.load(path, allow_pickle=False)
    except (OSError, ValueError, EOFError) as e:
        raise StageError(f"{path}: not a readable .npy array ({e})") from None
    a = checked(raw, (None, 7), path, "object (hinge, axis-angle, translation)")
    return a[:, 4:7] * MM, normalised(aa_to_quat(a[:, 1:4])), a[:, 0]


def read_processed(path: Path) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray], dict[str, HandTrack]]:
    """An ARCTIC processed sequence: object state and both hands."""
    d = load_pickled_dict(path, "ARCTIC processed sequence")
    params = _field(d, "params", path, "")
    world = _field(d, "world_coord", path, "")
    hinge = checked(_field(params, "obj_arti", path, "params"), (None,), path, "params.obj_arti")
    rot = checked(_field(params, "obj_rot", path, "params"), (None, 3), path, "params.obj_rot")
    trans = checked(_field(params, "obj_trans", path, "params"), (None, 3), path, "params.obj_trans")
    hands = {}
    for side in SIDES:
        k = SIDE_KEY[side]
        joints = checked(
            _field(world, f"joints.{side}", path, "world_coord"), (None, 21, 3), path, f"world_coord.joints.{side}"
        )
        src = params if f"rot_{k}" in params else world
        wrist = checked(_field(src, f"rot_{k}", path, "params"), (None, 3), path, f"params.rot_{k}")
        verts = world.get(f"verts.{side}")
        if verts is not None:
            verts = checked(verts, (None, None, 3), path, f"world_coord.verts.{side}")
        hands[side] = HandTrack(joints, normalised(aa_to_quat(wrist)), verts)
        check_lengths(path, obj_arti=hinge, **{f"joints.{side}": joints, f"rot_{k}": wrist, f"verts.{side}": verts})
    check_lengths(path, obj_arti=hinge, obj_rot=rot, obj_trans=trans)
    return (trans * MM, normalised(aa_to_quat(rot)), hinge), hands


def read_mano_hands(path: Path, mano_dir: Path) -> dict[str, HandTrack]:
    """Hands of an ARCTIC raw `.mano.npy` through the user's MANO model."""
    d = load_pickled_dict(path, "ARCTIC MANO parameters")
    hands = {}
    for side in SIDES:
        p = _field(d, side, path, "")
        rot = checked(_field(p, "rot", path, side), (None, 3), path, f"{side}.rot")
        pose = checked(_field(p, "pose", path, side), (None, 45), path, f"{side}.pose")
        trans = checked(_field(p, "trans", path, side), (None, 3), path, f"{side}.trans")
        shape = checked(np.asarray(_field(p, "shape", path, side)).reshape(-1, 10)[0], (10,), path, f"{side}.shape")
        check_lengths(path, rot=rot, pose=pose, trans=trans)
        model = load_mano_model(Path(mano_dir) / MODEL_FILES[side])
        joints, verts = mano_forward(model, rot, pose, trans, shape)
        hands[side] = HandTrack(joints, normalised(aa_to_quat(rot)), verts)
    return hands


def locate(layout: ArcticLayout, clip: Clip, fmt: str, mano_dir: str | None) -> dict[str, Path]:
    """The files a clip needs in `fmt` (arctic_raw | arctic_processed), checked to exist."""
    files = {"template": template_dir(layout, clip.obj)}
    if fmt == "arctic_processed":
        if layout.processed is None:
            raise StageError(f"data.root: no processed sequences (processed[_verts]/seqs/) under {layout.root}")
        files["processed"] = sequence_file(layout.processed, clip, ".npy", "ARCTIC processed")
        return files
    if layout.raw is None:
        raise StageError(f"data.root: no raw_seqs/ under {layout.root}")
    files["object"] = sequence_file(layout.raw, clip, ".object.npy", "ARCTIC raw")
    processed = None
    if layout.processed is not None:
        p = layout.processed / clip.subject / f"{clip.sequence}.npy"
        processed = p if p.is_file() else None
    if processed is not None:
        files["processed"] = processed
    elif mano_dir:
        files["mano"] = sequence_file(layout.raw, clip, ".mano.npy", "ARCTIC raw hands")
        files["mano_dir"] = Path(mano_dir)
    else:
        raise StageError(
            f"ARCTIC raw: hands for {clip.subject}/{clip.sequence} need either a processed sequence "
            f"(processed[_verts]/seqs/{clip.subject}/{clip.sequence}.npy under data.root, or data.processed_dir) "
            f"or data.mano_dir (folder with MANO_LEFT.pkl, MANO_RIGHT.pkl) to pose "
            f"{layout.raw / clip.subject / (clip.sequence + '.mano.npy')}"
        )
    return files


def read(files: dict[str, Path], clip: Clip, fmt: str) -> SourceSequence:
    """Read the located files into a whole SourceSequence."""
    parts = load_template(files["template"], clip.obj)
    if "object" in files:
        obj = read_object_npy(files["object"])
    if "processed" in files:
        obj_p, hands = read_processed(files["processed"])
        if "object" not in files:
            obj = obj_p
    else:
        hands = read_mano_hands(files["mano"], files["mano_dir"])
    where = files.get("object", files.get("processed"))
    check_lengths(where, object=obj[2], **{f"{s} hand": hands[s].joints for s in SIDES})
    return SourceSequence(
        name=f"{clip.subject}/{clip.sequence}",
        source=fmt,
        fps=ARCTIC_FPS,
        obj_pos=obj[0],
        obj_quat=obj[1],
        obj_hinge=obj[2],
        hands=hands,
        parts=parts,
        files=tuple(str(files[k]) for k in ("object", "processed", "mano") if k in files),
    )
