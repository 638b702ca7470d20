"""Reader for DexMachina's processed ARCTIC demonstrations (the files DexMachina users already have).

Layout under `data.root` (DexMachina's assets/arctic/):
    processed/sXX/<obj>_use_NN.npy   pickled dict:
        params: obj_trans (T,3) m, obj_quat (T,4) wxyz, obj_arti (T,) rad, [left_quat/right_quat (T,4) wxyz
                or rot_l/rot_r (T,3) axis-angle: MANO global orientation]
        world_coord: joints.left/right (T,21,3) m, contacts.left/right (T,50,4) object-surface points
                (xyz, part id: 1 top, 2 bottom, 0 empty), valid_contacts.left/right (T,50) bool
    <obj>/bottom_watertight_tiny.obj, <obj>/top_watertight_tiny.obj   part meshes, metres, canonical frame
    <obj>/decomp/*_part<i>.obj       convex parts (file names containing `top` or `bottom`), used instead of
                                     CoACD when present
    <obj>/decomp/<obj>_decomp.urdf   links `bottom` and `top` with their <inertial> (mass, centre of mass and
                                     inertia in the part frame), the revolute joint's <limit>: the object's
                                     physics as the reference simulates it (`data.object.masses`,
                                     `data.object.hinge_limits`)
Frames are ARCTIC's (30 fps), world frame z up.
"""

from __future__ import annotations

import re
from pathlib import Path
from xml.etree import ElementTree

import numpy as np

from src.data.arctic import ARCTIC_FPS, SIDE_KEY, load_pickled_dict, sequence_file
from src.data.clips import Clip
from src.data.meshes import Mesh, read_obj
from src.data.objects import Inertial, PartMeshes
from src.data.rotations import aa_to_quat, rpy_to_mat
from src.data.sequence import SIDES, HandTrack, SourceSequence, check_lengths, checked, normalised
from src.errors import StageError

PART_MESH = "{part}_watertight_tiny.obj"
DECOMP_RE = re.compile(r"_part(\d+)$")
CONTACT_PART = {1: 1, 2: 0}  # DexMachina part id -> ours (0 bottom, 1 top); anything else -> -1


def object_dir(root: Path, obj: str) -> Path:
    folder = root / obj
    if not (folder / PART_MESH.format(part="bottom")).is_file():
        found = sorted(p.parent.name for p in root.glob("*/" + PART_MESH.format(part="bottom")))
        raise StageError(
            f"DexMachina: unknown object '{obj}': no {folder / PART_MESH.format(part='bottom')} "
            f"(objects found: {', '.join(found) or 'none'})"
        )
    return folder


def _decomposition(folder: Path) -> dict[str, list[Mesh]] | None:
    decomp = folder / "decomp"
    if not decomp.is_dir():
        return None
    out: dict[str, list[Mesh]] = {"bottom": [], "top": []}
    for f in sorted(decomp.glob("*.obj"), key=lambda p: (p.stem.split("_part")[0], _part_index(p))):
        if not DECOMP_RE.search(f.stem):
            continue
        part = "top" if "top" in f.stem else "bottom" if "bottom" in f.stem else None
        if part:
            out[part].append(read_obj(f))
    return out if out["bottom"] and out["top"] else None


def _part_index(p: Path) -> int:
    m = DECOMP_RE.search(p.stem)
    return int(m.group(1)) if m else -1


def _floats(el: ElementTree.Element | None, key: str, n: int, path: Path, where: str) -> np.ndarray:
    """`n` numbers of attribute `key` of `el` (0 when the element or attribute is absent: URDF's default)."""
    text = el.get(key) if el is not None else None
    if text is None:
        return np.zeros(n)
    try:
        values = np.array([float(x) for x in text.split()])
    except ValueError:
        values = np.array([])
    if values.shape != (n,) or not np.isfinite(values).all():
        raise StageError(f"{path}: {where} {key}='{text}' is not {n} finite numbers")
    return values


def read_decomp_urdf(path: Path) -> tuple[dict[str, Inertial], tuple[float, float]]:
    """The parts' mass properties (centre of mass and inertia in the part frame, canonical axes) and the
    hinge's (lower, upper) range from DexMachina's decomp URDF."""
    try:
        root = ElementTree.parse(path).getroot()
    except (ElementTree.ParseError, OSError) as e:
        raise StageError(f"{path}: not a readable URDF ({e})") from None
    inertials = {}
    for part in ("bottom", "top"):
        link = root.find(f"link[@name='{part}']")
        ine = link.find("inertial") if link is not None else None
        mass = ine.find("mass") if ine is not None else None
        if mass is None:
            raise StageError(f"{path}: link '{part}' has no <inertial> with a <mass>")
        (m,) = _floats(mass, "value", 1, path, f"link '{part}' mass")
        if m <= 0:
            raise StageError(f"{path}: link '{part}' mass {m} is not positive")
        origin, tensor = ine.find("origin"), ine.find("inertia")
        if tensor is None:
            raise StageError(f"{path}: link '{part}' has no <inertia>")
        keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
        xx, xy, xz, yy, yz, zz = (_floats(tensor, k, 1, path, f"link '{part}' inertia")[0] for k in keys)
        rot = rpy_to_mat(_floats(origin, "rpy", 3, path, f"link '{part}' inertial origin"))
        local = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
        com = _floats(origin, "xyz", 3, path, f"link '{part}' inertial origin")
        inertials[part] = Inertial(float(m), com, rot @ local @ rot.T)
    limit = root.find("joint[@type='revolute']/limit")
    if limit is None:
        raise StageError(f"{path}: no revolute joint with a <limit> (the hinge)")
    lo, hi = (float(_floats(limit, k, 1, path, "hinge limit")[0]) for k in ("lower", "upper"))
    if not lo < hi:
        raise StageError(f"{path}: hinge limit lower={lo} is not below upper={hi}")
    return inertials, (lo, hi)


def load_template(folder: Path, name: str) -> PartMeshes:
    paths = {part: folder / PART_MESH.format(part=part) for part in ("bottom", "top")}
    meshes = {part: read_obj(p) for part, p in paths.items()}
    urdf = folder / "decomp" / f"{name}_decomp.urdf"
    inertials, limits = read_decomp_urdf(urdf) if urdf.is_file() else (None, None)
    return PartMeshes(
        name,
        meshes["bottom"],
        meshes["top"],
        convex=_decomposition(folder),
        source=tuple(str(p) for p in paths.values()) + ((str(urdf),) if inertials else ()),
        inertials=inertials,
        hinge_limits=limits,
    )


def locate(root: Path, clip: Clip) -> dict[str, Path]:
    processed = root / "processed"
    if not processed.is_dir():
        raise StageError(f"data.root: no processed/ folder under {root} (DexMachina's assets/arctic)")
    return {
        "processed": sequence_file(processed, clip, ".npy", "DexMachina processed"),
        "template": object_dir(root, clip.obj),
    }


def _contacts(world: dict, side: str, path: Path, n: int) -> tuple[np.ndarray | None, np.ndarray | None]:
    raw = world.get(f"contacts.{side}")
    if raw is None:
        return None, None
    c = checked(raw, (n, None, 4), path, f"world_coord.contacts.{side}")
    valid = world.get(f"valid_contacts.{side}")
    valid = np.ones(c.shape[:2], bool) if valid is None else np.asarray(valid).astype(bool)
    if valid.shape != c.shape[:2]:
        raise StageError(
            f"{path}: field 'world_coord.valid_contacts.{side}' has shape {valid.shape}, expected {c.shape[:2]}"
        )
    part = np.full(c.shape[:2], -1, dtype=np.int8)
    ids = np.rint(c[..., 3]).astype(int)
    for theirs, ours in CONTACT_PART.items():
        part[(ids == theirs) & valid] = ours
    pts = np.where((part >= 0)[..., None], c[..., :3], 0.0)
    return pts, part


def _wrist(params: dict, side: str, path: Path) -> np.ndarray:
    if f"{side}_quat" in params:
        return normalised(checked(params[f"{side}_quat"], (None, 4), path, f"params.{side}_quat"))
    k = f"rot_{SIDE_KEY[side]}"
    if k in params:
        return normalised(aa_to_quat(checked(params[k], (None, 3), path, f"params.{k}")))
    raise StageError(f"{path}: field 'params.{side}_quat' (or 'params.{k}') is missing")


def read(files: dict[str, Path], clip: Clip) -> SourceSequence:
    path = files["processed"]
    d = load_pickled_dict(path, "DexMachina processed demonstration")
    for key in ("params", "world_coord"):
        if key not in d:
            raise StageError(f"{path}: field '{key}' is missing")
    params, world = d["params"], d["world_coord"]
    for key in ("obj_trans", "obj_quat", "obj_arti"):
        if key not in params:
            raise StageError(f"{path}: field 'params.{key}' is missing")
    pos = checked(params["obj_trans"], (None, 3), path, "params.obj_trans")
    quat = normalised(checked(params["obj_quat"], (None, 4), path, "params.obj_quat"))
    hinge = checked(params["obj_arti"], (None,), path, "params.obj_arti")
    n = check_lengths(path, obj_trans=pos, obj_quat=quat, obj_arti=hinge)
    hands = {}
    for side in SIDES:
        if f"joints.{side}" not in world:
            raise StageError(f"{path}: field 'world_coord.joints.{side}' is missing")
        joints = checked(world[f"joints.{side}"], (n, 21, 3), path, f"world_coord.joints.{side}")
        wrist = _wrist(params, side, path)
        check_lengths(path, obj_arti=hinge, **{f"{side}_quat": wrist})
        pts, part = _contacts(world, side, path, n)
        hands[side] = HandTrack(joints, wrist, None, pts, part)
    return SourceSequence(
        name=f"{clip.subject}/{clip.sequence}",
        source="dexmachina",
        fps=ARCTIC_FPS,
        obj_pos=pos,
        obj_quat=quat,
        obj_hinge=hinge,
        hands=hands,
        parts=load_template(files["template"], clip.obj),
        files=(str(path),),
    )
