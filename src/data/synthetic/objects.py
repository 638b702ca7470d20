"""The project's own articulated objects: `lidbox`, `booklet`, `clamshell`, each a bottom and a top part.

Canonical frame (ARCTIC's convention, shared with real data): the hinge is the z axis through the origin,
and the top opens by rotating about -z. Our objects put the hinge at the back top edge of the bottom
part: the bottom occupies x <= 0 (front toward -x), y <= 0 (its top face at y = 0), z symmetric; the top
sits on y >= 0 and overhangs the bottom at the front by a small lip, so a finger can lift it.
A positive hinge angle lifts the lid's front edge (+y). At rest on the table the canonical frame is
turned so that canonical y is world up, canonical -x faces the person (world -y) and canonical z points
to the person's right (world +x).

Each part is one convex primitive (box or cylinder with its axis along canonical y), so signed distances
are exact and cheap for placing fingers, and the penetration test can use the convex hull.
Sizes are in metres (8-16 cm objects). Part masses (`MASSES`, used with `data.object.masses: source`) are in
ARCTIC's range: the lidbox weighs as ARCTIC's box (0.96 + 0.13 kg in DexMachina's URDF), the clamshell as its
laptop (0.90 + 0.15 kg); the booklet's follow from `data.object.density` (about 0.2 kg at 500 kg/m^3).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from src.data.meshes import Mesh, write_obj
from src.data.rotations import hinge_quat, quat_to_mat


@dataclass(frozen=True)
class Primitive:
    """A box (half extents) or a cylinder (radius, half height; axis along y) in a part frame."""

    kind: str
    centre: tuple[float, float, float]
    size: tuple[float, ...]

    def sdf(self, p: np.ndarray) -> np.ndarray:
        """Signed distance (...) of points p (..., 3) in the part frame; negative inside."""
        d = np.asarray(p, dtype=np.float64) - np.asarray(self.centre)
        if self.kind == "box":
            q = np.abs(d) - np.asarray(self.size)
            outside = np.linalg.norm(np.maximum(q, 0.0), axis=-1)
            return outside + np.minimum(q.max(axis=-1), 0.0)
        r, h = self.size
        q = np.stack([np.hypot(d[..., 0], d[..., 2]) - r, np.abs(d[..., 1]) - h], axis=-1)
        return np.linalg.norm(np.maximum(q, 0.0), axis=-1) + np.minimum(q.max(axis=-1), 0.0)

    def mesh(self, sections: int = 40) -> Mesh:
        if self.kind == "box":
            t = trimesh.creation.box(extents=2 * np.asarray(self.size))
        else:
            r, h = self.size
            t = trimesh.creation.cylinder(radius=r, height=2 * h, sections=sections)
            t.apply_transform(trimesh.transformations.rotation_matrix(-np.pi / 2, [1, 0, 0]))  # z axis -> y
        t.apply_translation(self.centre)
        return Mesh(np.asarray(t.vertices, dtype=np.float64), np.asarray(t.faces, dtype=np.int64))

    @property
    def lo(self) -> np.ndarray:
        ext = np.asarray(self.size) if self.kind == "box" else np.array([self.size[0], self.size[1], self.size[0]])
        return np.asarray(self.centre) - ext

    @property
    def hi(self) -> np.ndarray:
        ext = np.asarray(self.size) if self.kind == "box" else np.array([self.size[0], self.size[1], self.size[0]])
        return np.asarray(self.centre) + ext


@dataclass(frozen=True)
class SyntheticObject:
    """One synthetic object and the few numbers that shape its grasps."""

    name: str
    bottom: Primitive
    top: Primitive
    end_tilt_deg: float  # the end grasps' palm tilt toward the top face (0: palm flat on the end face)
    palm_height: float  # palm centre height of the end grasps, canonical y

    def sdf(self, p: np.ndarray, hinge: float | np.ndarray = 0.0) -> np.ndarray:
        """Signed distance to the union of both parts, points in the canonical frame."""
        return np.minimum(self.bottom.sdf(p), self.top.sdf(to_top_frame(p, hinge)))

    @property
    def depth(self) -> float:
        return float(-self.bottom.lo[0])

    @property
    def height(self) -> float:
        return float(-self.bottom.lo[1])

    @property
    def half_width(self) -> float:
        return float(self.bottom.hi[2])

    @property
    def lip(self) -> float:
        return float(self.bottom.lo[0] - self.top.lo[0])

    def centre(self) -> np.ndarray:
        """Centre of the closed object's bounding box, canonical frame (its rotation centre)."""
        lo = np.minimum(self.bottom.lo, self.top.lo)
        hi = np.maximum(self.bottom.hi, self.top.hi)
        return 0.5 * (lo + hi)


def to_top_frame(p: np.ndarray, hinge: float | np.ndarray) -> np.ndarray:
    """Canonical points -> coordinates in the top part frame at the given hinge angle."""
    rot = quat_to_mat(hinge_quat(np.asarray(hinge, dtype=np.float64)))
    return np.einsum("...ji,...j->...i", rot, np.asarray(p, dtype=np.float64))


def _box(lo: tuple[float, float, float], hi: tuple[float, float, float]) -> Primitive:
    lo_, hi_ = np.asarray(lo), np.asarray(hi)
    return Primitive("box", tuple((0.5 * (lo_ + hi_)).tolist()), tuple((0.5 * (hi_ - lo_)).tolist()))


def _cyl(radius: float, y0: float, y1: float) -> Primitive:
    return Primitive("cylinder", (-radius, 0.5 * (y0 + y1), 0.0), (radius, 0.5 * (y1 - y0)))


OBJECTS: dict[str, SyntheticObject] = {
    # A 12 x 9 x 6 cm box with a 1.2 cm lid that overhangs the front by 1.5 cm.
    "lidbox": SyntheticObject(
        "lidbox",
        bottom=_box((-0.090, -0.060, -0.060), (0.0, 0.0, 0.060)),
        top=_box((-0.105, 0.0, -0.060), (0.0, 0.012, 0.060)),
        end_tilt_deg=0.0,
        palm_height=-0.010,
    ),
    # A 16 x 11 cm notebook of two plates (1.2 and 1.0 cm); the cover overhangs the front by 1 cm.
    "booklet": SyntheticObject(
        "booklet",
        bottom=_box((-0.110, -0.012, -0.080), (0.0, 0.0, 0.080)),
        top=_box((-0.120, 0.0, -0.080), (0.0, 0.010, 0.080)),
        end_tilt_deg=45.0,
        palm_height=0.024,
    ),
    # A waffle-iron-like clamshell: two discs (radius 6.5 and 7.1 cm, 3.5 and 2.5 cm thick), back rims
    # on the hinge, so the lid overhangs the base by 1.2 cm at the front.
    "clamshell": SyntheticObject(
        "clamshell",
        bottom=_cyl(0.065, -0.035, 0.0),
        top=_cyl(0.071, 0.0, 0.025),
        end_tilt_deg=0.0,
        palm_height=0.014,
    ),
}


# kg per part (bottom, top); None: from data.object.density
MASSES: dict[str, tuple[float, float] | None] = {"lidbox": (0.96, 0.13), "booklet": None, "clamshell": (0.90, 0.15)}


def write_template(obj: SyntheticObject, folder: Path) -> None:
    """ARCTIC template layout: `mesh.obj` in millimetres and `parts.json` (1 top, 0 bottom per vertex)."""
    folder.mkdir(parents=True, exist_ok=True)
    bottom, top = obj.bottom.mesh(), obj.top.mesh()
    verts = np.concatenate([bottom.vertices, top.vertices]) * 1000.0
    faces = np.concatenate([bottom.faces, top.faces + len(bottom.vertices)])
    write_obj(folder / "mesh.obj", Mesh(verts, faces), precision=9)
    labels = [0] * len(bottom.vertices) + [1] * len(top.vertices)
    (folder / "parts.json").write_text(json.dumps(labels))
