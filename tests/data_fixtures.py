"""Small demonstration fixtures written in the real source formats (same keys, shapes and units).

Object `boxy`: a bottom box x in [-90, 0], y in [-60, 0], z in [-50, 50] mm and a top slab y in [0, 10] mm
(canonical frame, hinge along z through the origin). Its state over T frames is known in closed form
(`boxy_state`), as are the hand joints (`boxy_joints`), so tests can compare the loaded demo with them.
"""

from __future__ import annotations

import json
import pickle
import sys
import types
from pathlib import Path

import numpy as np
import trimesh

T = 40
BOTTOM_MM = ((-90.0, -60.0, -50.0), (0.0, 0.0, 50.0))
TOP_MM = ((-90.0, 0.0, -50.0), (0.0, 10.0, 50.0))


def box_mesh(lo, hi) -> trimesh.Trimesh:
    lo, hi = np.asarray(lo), np.asarray(hi)
    m = trimesh.creation.box(extents=hi - lo)
    m.apply_translation((lo + hi) / 2)
    return m


def write_obj(path: Path, vertices: np.ndarray, faces: np.ndarray) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in vertices]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    path.write_text("\n".join(lines) + "\n")


def write_arctic_template(root: Path, obj: str = "boxy") -> Path:
    """meta/object_vtemplates/<obj>/mesh.obj (mm) + parts.json, top vertices listed first (as a real
    mesh would interleave them, the order must not matter)."""
    folder = root / "meta" / "object_vtemplates" / obj
    top, bottom = box_mesh(*TOP_MM), box_mesh(*BOTTOM_MM)
    verts = np.concatenate([top.vertices, bottom.vertices])
    faces = np.concatenate([top.faces, bottom.faces + len(top.vertices)])
    write_obj(folder / "mesh.obj", verts, faces)
    (folder / "parts.json").write_text(json.dumps([1] * len(top.vertices) + [0] * len(bottom.vertices)))
    return folder


def boxy_state(t: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Known object state: hinge rad, axis-angle about z, translation mm, per frame."""
    t = np.arange(T) if t is None else t
    hinge = 1.2 * t / (T - 1)
    aa = np.stack([np.zeros_like(hinge), np.zeros_like(hinge), 0.5 * np.pi * t / (T - 1)], -1)
    trans_mm = np.stack([100.0 + 2.0 * t, -200.0 + 0 * t, 950.0 + 3.0 * t], -1)
    return {"hinge": hinge, "aa": aa, "trans_mm": trans_mm}


def boxy_joints(side: str) -> np.ndarray:
    """(T, 21, 3) m: joint j of frame t at (j cm, side offset, t mm) so order and slicing are checkable."""
    off = -0.3 if side == "left" else 0.3
    j = np.arange(21)[None, :, None]
    t = np.arange(T)[:, None, None]
    return np.concatenate([0.01 * j + 0 * t, off + 0 * j + 0 * t, 1.0 + 0.001 * t + 0 * j], axis=2).astype(np.float32)


def write_object_npy(root: Path, obj: str = "boxy", subject: str = "s01", table: np.ndarray | None = None) -> Path:
    s = boxy_state()
    if table is None:
        table = np.concatenate([s["hinge"][:, None], s["aa"], s["trans_mm"]], axis=1).astype(np.float32)
    path = root / "raw_seqs" / subject / f"{obj}_use_01.object.npy"
    path.parent.mkdir(parents=True, exist_ok=True)
    np.save(path, table)
    return path


def processed_dict(with_verts: bool = True) -> dict:
    s = boxy_state()
    world = {f"joints.{side}": boxy_joints(side) for side in ("left", "right")}
    if with_verts:
        for side in ("left", "right"):
            world[f"verts.{side}"] = np.repeat(boxy_joints(side)[:, :1], 778, axis=1)
        world["verts.object"] = np.zeros((T, 3580, 3), np.float32)
    params = {
        "obj_arti": s["hinge"].astype(np.float32),
        "obj_rot": s["aa"].astype(np.float32),
        "obj_trans": s["trans_mm"].astype(np.float32),
        "rot_l": np.tile([0.0, 0.0, 0.3], (T, 1)).astype(np.float32),
        "rot_r": np.tile([0.0, 0.0, -0.3], (T, 1)).astype(np.float32),
        "pose_l": np.zeros((T, 45), np.float32),
        "pose_r": np.zeros((T, 45), np.float32),
    }
    return {"world_coord": world, "params": params, "cam_coord": {}, "2d": {}, "bbox": {}}


def write_processed(root: Path, obj: str = "boxy", with_verts: bool = True, data: dict | None = None) -> Path:
    folder = root / ("processed_verts" if with_verts else "processed") / "seqs" / "s01"
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{obj}_use_01.npy"
    np.save(path, np.array(data or processed_dict(with_verts), dtype=object), allow_pickle=True)
    return path


def make_arctic_raw(root: Path, hands: str = "processed") -> Path:
    write_arctic_template(root)
    write_object_npy(root)
    if hands == "processed":
        write_processed(root, with_verts=False)
    return root


# --------------------------------------------------------------------------------------------- MANO
PARENTS = [-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14]


def fake_mano(seed: int = 0) -> dict:
    """A MANO-like model: 16 joints on a fan, every vertex skinned rigidly to one joint."""
    rng = np.random.default_rng(seed)
    joint = np.repeat(np.arange(16), 49)[:778]  # vertex -> joint
    joint = np.concatenate([joint, np.full(778 - len(joint), 15)])
    centres = np.zeros((16, 3))
    for j in range(1, 16):
        finger, level = (j - 1) // 3, (j - 1) % 3
        centres[j] = [-0.08 - 0.025 * level, 0.0, 0.03 - 0.015 * finger]
    v_template = centres[joint] + rng.normal(scale=0.004, size=(778, 3))
    jreg = np.zeros((16, 778))
    for j in range(16):
        idx = np.flatnonzero(joint == j)
        jreg[j, idx] = 1.0 / len(idx)
    weights = np.zeros((778, 16))
    weights[np.arange(778), joint] = 1.0
    return {
        "v_template": v_template,
        "shapedirs": rng.normal(scale=0.001, size=(778, 3, 10)),
        "posedirs": rng.normal(scale=0.0005, size=(778, 3, 135)),
        "J_regressor": jreg,
        "weights": weights,
        "kintree_table": np.array([[4294967295, *PARENTS[1:]], list(range(16))], dtype=np.int64),
        "hands_mean": rng.normal(scale=0.1, size=45),
        "hands_components": np.eye(45),
        "f": rng.integers(0, 778, size=(1538, 3)),
    }


def write_mano_pkl(path: Path, model: dict, chumpy: bool = True) -> Path:
    """Pickle `model` like MANO's files: arrays wrapped in chumpy objects, J_regressor scipy sparse."""
    import scipy.sparse

    data = dict(model)
    data["J_regressor"] = scipy.sparse.csc_matrix(model["J_regressor"])
    if chumpy:
        mod, sub = types.ModuleType("chumpy"), types.ModuleType("chumpy.ch")

        class Ch:  # what MANO's pkls hold; pickled by reference to chumpy.ch.Ch
            def __init__(self, x):
                self.x = x

        Ch.__module__, Ch.__qualname__ = "chumpy.ch", "Ch"
        sub.Ch = Ch
        mod.ch = sub
        sys.modules["chumpy"], sys.modules["chumpy.ch"] = mod, sub
        try:
            for k in ("v_template", "shapedirs", "weights", "hands_mean"):
                data[k] = Ch(np.asarray(model[k]))
            blob = pickle.dumps(data, protocol=2)
        finally:  # loading must work without chumpy
            del sys.modules["chumpy"], sys.modules["chumpy.ch"]
    else:
        blob = pickle.dumps(data, protocol=2)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(blob)
    return path


def write_mano_npy(root: Path, obj: str = "boxy") -> Path:
    rng = np.random.default_rng(1)
    d = {}
    for side in ("left", "right"):
        d[side] = {
            "rot": rng.normal(scale=0.3, size=(T, 3)),
            "pose": rng.normal(scale=0.2, size=(T, 45)),
            "trans": np.tile([0.1 if side == "right" else -0.1, -0.1, 1.0], (T, 1)),
            "shape": rng.normal(size=10),
            "fitting_err": np.zeros(T),
        }
    path = root / "raw_seqs" / "s01" / f"{obj}_use_01.mano.npy"
    np.save(path, np.array(d, dtype=object), allow_pickle=True)
    return path


# ------------------------------------------------------------------------------------------ DexMachina
BOXY_URDF = {  # the decomp URDF of make_dexmachina(urdf=True): per link mass, inertial origin xyz and rpy, inertia
    "bottom": (0.57, (-0.01, 0.012, -0.003), (0.3, 0.0, 0.2), (3.3e-4, -1.6e-5, 2e-7, 1.9e-3, -6e-6, 1.8e-3)),
    "top": (0.09, (0.007, 0.026, 0.0), (0.0, 0.1, 0.0), (2.2e-5, 1.6e-7, 0.0, 1.1e-5, 9e-8, 1.2e-5)),
}
BOXY_HINGE = (0.0, 2.85)


def boxy_urdf(obj: str = "boxy") -> str:
    links = []
    for name, (m, xyz, rpy, (ixx, ixy, ixz, iyy, iyz, izz)) in BOXY_URDF.items():
        links.append(
            f'  <link name="{name}"><inertial><origin xyz="{" ".join(map(str, xyz))}" rpy="{" ".join(map(str, rpy))}"/>'
            f'<mass value="{m}"/><inertia ixx="{ixx}" ixy="{ixy}" ixz="{ixz}" iyy="{iyy}" iyz="{iyz}" izz="{izz}"/>'
            "</inertial></link>"
        )
    lo, hi = BOXY_HINGE
    joint = (
        '  <joint name="rotation" type="revolute"><origin xyz="0 0 0"/><axis xyz="0 0 -1"/>'
        f'<parent link="bottom"/><child link="top"/><limit effort="1000" velocity="200" lower="{lo}" upper="{hi}"/>'
        "</joint>"
    )
    return "\n".join([f'<robot name="{obj}">', joint, *links, "</robot>", ""])


def make_dexmachina(root: Path, obj: str = "boxy", decomp: bool = True, urdf: bool = False) -> Path:
    s = boxy_state()
    from src.data.rotations import aa_to_quat

    quat = aa_to_quat(s["aa"]).astype(np.float32)
    contacts = {}
    for side in ("left", "right"):
        c = np.zeros((T, 50, 4))
        c[:, :10, :3] = [0.01, 0.02, 0.03]
        c[:, :5, 3] = 1  # top
        c[:, 5:10, 3] = 2  # bottom
        valid = np.zeros((T, 50), bool)
        valid[:, :10] = True
        valid[:, 9] = False  # an invalid point keeps no part
        contacts[f"contacts.{side}"] = c
        contacts[f"valid_contacts.{side}"] = valid
    d = {
        "params": {
            "obj_trans": (s["trans_mm"] / 1000.0).astype(np.float32),
            "obj_rot": s["aa"].astype(np.float32),
            "obj_quat": quat,
            "obj_arti": s["hinge"].astype(np.float32),
            "left_quat": np.tile([1.0, 0, 0, 0], (T, 1)).astype(np.float32),
            "right_quat": np.tile([0.0, 0, 0, 1.0], (T, 1)).astype(np.float32),
        },
        "world_coord": {**{f"joints.{sd}": boxy_joints(sd) for sd in ("left", "right")}, **contacts},
        "configs_left": {},
        "configs_right": {},
    }
    path = root / "processed" / "s01" / f"{obj}_use_01.npy"
    path.parent.mkdir(parents=True, exist_ok=True)
    np.save(path, np.array(d, dtype=object), allow_pickle=True)
    folder = root / obj
    for part, (lo, hi) in (("bottom", BOTTOM_MM), ("top", TOP_MM)):
        m = box_mesh(np.asarray(lo) / 1000, np.asarray(hi) / 1000)
        write_obj(folder / f"{part}_watertight_tiny.obj", m.vertices, m.faces)
    if decomp:  # the bottom as two convex halves, the top as one
        lo, hi = np.asarray(BOTTOM_MM) / 1000
        mid = 0.5 * (lo[0] + hi[0])
        for i, (a, b) in enumerate(((lo[0], mid), (mid, hi[0]))):
            m = box_mesh((a, lo[1], lo[2]), (b, hi[1], hi[2]))
            write_obj(folder / "decomp" / f"bottom_part{i}.obj", m.vertices, m.faces)
        m = box_mesh(*(np.asarray(TOP_MM) / 1000))
        write_obj(folder / "decomp" / "top_part0.obj", m.vertices, m.faces)
    if urdf:  # DexMachina's decomp URDF: the parts' masses and inertias, the hinge's range
        (folder / "decomp").mkdir(parents=True, exist_ok=True)
        (folder / "decomp" / f"{obj}_decomp.urdf").write_text(boxy_urdf(obj))
    return root
