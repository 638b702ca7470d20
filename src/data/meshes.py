"""Triangle meshes as plain (V, 3) float / (F, 3) int arrays: OBJ reading and writing, splitting a mesh by
per-vertex part labels, closing open seams, and dense surface sampling.

Our own OBJ reader keeps the vertex order of the file exactly (ARCTIC's parts.json labels vertices by
their index in mesh.obj), which general loaders do not promise once normals or texture coordinates split
vertices.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from src.errors import StageError


@dataclass(frozen=True)
class Mesh:
    """A triangle mesh: vertices (V, 3) float64 and faces (F, 3) int64."""

    vertices: np.ndarray
    faces: np.ndarray

    def digest(self) -> str:
        h = hashlib.sha256()
        h.update(np.ascontiguousarray(self.vertices, dtype=np.float64).tobytes())
        h.update(np.ascontiguousarray(self.faces, dtype=np.int64).tobytes())
        return h.hexdigest()

    def scaled(self, s: float) -> Mesh:
        return Mesh(self.vertices * s, self.faces)

    def trimesh(self) -> trimesh.Trimesh:
        return trimesh.Trimesh(self.vertices, self.faces, process=False)


def read_obj(path: str | os.PathLike) -> Mesh:
    """Read the vertices and faces of an OBJ file (polygons fan-triangulated); StageError if unusable."""
    path = Path(path)
    if not path.is_file():
        raise StageError(f"{path}: mesh file not found")
    verts: list[list[float]] = []
    faces: list[list[int]] = []
    lineno = 0
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                lineno += 1
                if line.startswith("v "):
                    xyz = [float(x) for x in line.split()[1:4]]
                    if len(xyz) != 3:
                        raise ValueError("a vertex needs three coordinates")
                    verts.append(xyz)
                elif line.startswith("f "):
                    idx = [int(tok.split("/")[0]) for tok in line.split()[1:]]
                    idx = [i - 1 if i > 0 else len(verts) + i for i in idx]  # OBJ is 1-based; negatives are relative
                    faces.extend([idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1))
    except (ValueError, IndexError) as e:
        raise StageError(f"{path}: not a readable OBJ mesh (line {lineno}: {e})") from None
    v = np.asarray(verts, dtype=np.float64).reshape(-1, 3)
    fa = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    if len(v) < 4 or len(fa) < 4:
        raise StageError(f"{path}: mesh has {len(v)} vertices and {len(fa)} faces, expected a closed surface")
    if not np.isfinite(v).all():
        raise StageError(f"{path}: mesh has non-finite vertex coordinates (NaN or inf)")
    if fa.min() < 0 or fa.max() >= len(v):
        raise StageError(f"{path}: a face refers to a vertex that does not exist")
    return Mesh(v, fa)


def write_obj(path: str | os.PathLike, mesh: Mesh, precision: int = 7) -> Path:
    """Write vertices and faces as OBJ (no normals or texture)."""
    path = Path(path)
    lines = [f"v {x:.{precision}g} {y:.{precision}g} {z:.{precision}g}" for x, y, z in mesh.vertices]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in mesh.faces]
    path.write_text("\n".join(lines) + "\n")
    return path


def submesh(mesh: Mesh, keep_vertex: np.ndarray) -> Mesh:
    """The faces whose three vertices are all kept, with unreferenced vertices removed."""
    keep_face = keep_vertex[mesh.faces].all(axis=1)
    faces = mesh.faces[keep_face]
    used = np.unique(faces)
    remap = -np.ones(len(mesh.vertices), dtype=np.int64)
    remap[used] = np.arange(len(used))
    return Mesh(mesh.vertices[used], remap[faces])


def cap_holes(mesh: Mesh) -> Mesh:
    """Close every boundary loop by a fan around its centroid.

    Splitting ARCTIC's mesh.obj by part labels leaves the seam open; CoACD is slow and erratic on open
    shells (it treats them as thin concave walls), and a closed surface also has a volume for the mass.
    """
    f = mesh.faces
    edges = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    present = set(map(tuple, edges.tolist()))
    nxt: dict[int, int] = {}
    for a, b in edges.tolist():
        if (b, a) not in present:
            nxt[b] = a  # walk boundary edges backwards so the caps face outward
    verts = [*mesh.vertices]
    new_faces: list[tuple[int, int, int]] = []
    seen: set[int] = set()
    for start in list(nxt):
        if start in seen:
            continue
        loop, cur = [start], nxt[start]
        seen.add(start)
        while cur is not None and cur != start and cur not in seen:
            loop.append(cur)
            seen.add(cur)
            cur = nxt.get(cur)
        if len(loop) < 3:
            continue
        centre = len(verts)
        verts.append(mesh.vertices[loop].mean(axis=0))
        new_faces += [(loop[i], loop[(i + 1) % len(loop)], centre) for i in range(len(loop))]
    if not new_faces:
        return mesh
    faces = np.concatenate([f, np.asarray(new_faces, dtype=np.int64)])
    return Mesh(np.asarray(verts, dtype=np.float64), faces)


def is_closed(mesh: Mesh) -> bool:
    return bool(mesh.trimesh().is_watertight)


def farthest_point_sample(points: np.ndarray, k: int, start: int = 0) -> np.ndarray:
    """Indices of k points chosen greedily farthest from those already chosen (deterministic)."""
    n = len(points)
    if k >= n:
        return np.arange(n)
    chosen = np.empty(k, dtype=np.int64)
    chosen[0] = start
    dist = np.linalg.norm(points - points[start], axis=1)
    for i in range(1, k):
        chosen[i] = int(np.argmax(dist))
        dist = np.minimum(dist, np.linalg.norm(points - points[chosen[i]], axis=1))
    return chosen


def surface_points(mesh: Mesh, count: int, seed: int, oversample: int = 8) -> np.ndarray:
    """`count` well-spread surface points (count, 3): area-weighted samples thinned by farthest-point."""
    rng = np.random.default_rng(seed)
    tri = mesh.vertices[mesh.faces]  # (F, 3, 3)
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    if not area.sum() > 0:
        raise ValueError("mesh has zero surface area")
    n = count * oversample
    face = rng.choice(len(tri), size=n, p=area / area.sum())
    u, v = rng.random(n), rng.random(n)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    t = tri[face]
    pts = t[:, 0] + u[:, None] * (t[:, 1] - t[:, 0]) + v[:, None] * (t[:, 2] - t[:, 0])
    return pts[farthest_point_sample(pts, count)]
