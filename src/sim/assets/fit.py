"""Fit collision primitives (box, capsule, sphere) to a link's collision mesh.

Primitives are what makes the hands cheap to simulate on MuJoCo Warp: sphere and capsule pairs are analytic,
and every primitive against an object hull is a small GJK problem. Each candidate primitive encloses the mesh
(no contact is missed), so "best fit" is simply the enclosing primitive of least volume. When even the best
one wastes a lot of volume (an L-shaped palm, a bent phalanx), the mesh is cut in two across its longest
axis and each half is fitted again, if that removes enough of the excess.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

KINDS = ("box", "capsule", "sphere", "cylinder")


@dataclass(frozen=True)
class Primitive:
    """A MuJoCo primitive geom in its link's frame.

    `size` follows MuJoCo: box half-extents (3,), capsule/cylinder (radius, half-length), sphere (radius,).
    The capsule and cylinder axis is the local z axis of `quat`.
    """

    kind: str
    size: tuple[float, ...]
    pos: np.ndarray  # (3,) m
    quat: np.ndarray  # (4,) wxyz
    fit: float = 1.0  # convex-hull volume / primitive volume (1 is a perfect fit)

    @property
    def volume(self) -> float:
        return primitive_volume(self.kind, self.size)

    def corners(self) -> np.ndarray:
        """(8, 3) corners of the primitive's bounding box, link frame (for AABB centres)."""
        if self.kind == "box":
            half = np.asarray(self.size)
        elif self.kind == "sphere":
            half = np.full(3, self.size[0])
        else:
            r, h = self.size
            half = np.array([r, r, h + (r if self.kind == "capsule" else 0.0)])
        signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
        return self.pos + (signs * half) @ quat_to_mat(self.quat).T


def primitive_volume(kind: str, size: tuple[float, ...]) -> float:
    if kind == "box":
        return float(8 * np.prod(size))
    if kind == "sphere":
        return float(4 / 3 * np.pi * size[0] ** 3)
    r, h = size
    if kind == "capsule":
        return float(np.pi * r**2 * 2 * h + 4 / 3 * np.pi * r**3)
    return float(np.pi * r**2 * 2 * h)


def quat_to_mat(q: np.ndarray) -> np.ndarray:
    """(3, 3) rotation matrix of a wxyz quaternion."""
    w, x, y, z = np.asarray(q, float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def mat_to_quat(R: np.ndarray) -> np.ndarray:
    """wxyz quaternion (w >= 0) of a (3, 3) rotation matrix; a reflection is made proper first."""
    R = np.asarray(R, float)
    if np.linalg.det(R) < 0:
        R = R.copy()
        R[:, 2] *= -1
    tr = np.trace(R)
    if tr > 0:
        s = np.sqrt(tr + 1.0) * 2
        q = np.array([0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s])
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = np.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k]) * 2
        q = np.empty(4)
        q[0] = (R[k, j] - R[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (R[j, i] + R[i, j]) / s
        q[1 + k] = (R[k, i] + R[i, k]) / s
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def _frame_with_z(axis: np.ndarray) -> np.ndarray:
    """(3, 3) rotation whose third column is `axis` (unit)."""
    z = axis / np.linalg.norm(axis)
    helper = np.array([1.0, 0, 0]) if abs(z[0]) < 0.9 else np.array([0, 1.0, 0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.stack([x, np.cross(z, x), z], axis=1)


def _hull(points: np.ndarray) -> trimesh.Trimesh | None:
    try:
        hull = trimesh.convex.convex_hull(points)
    except Exception:  # qhull raises its own error types on flat or tiny point sets
        return None
    return hull if hull.volume > 0 else None


def _fit_box(pts: np.ndarray) -> Primitive:
    to_origin, extents = trimesh.bounds.oriented_bounds(pts)
    pose = np.linalg.inv(to_origin)  # box frame -> link frame
    return Primitive("box", tuple(float(e) / 2 for e in extents), pose[:3, 3], mat_to_quat(pose[:3, :3]))


def _fit_sphere(pts: np.ndarray) -> Primitive:
    centre, radius = trimesh.nsphere.minimum_nsphere(pts)
    return Primitive("sphere", (float(radius),), np.asarray(centre, float), np.array([1.0, 0, 0, 0]))


def _capsule_along(pts: np.ndarray, axis: np.ndarray) -> Primitive:
    """The least-volume enclosing capsule with its axis parallel to `axis`."""
    R = _frame_with_z(axis)
    local = pts @ R  # (V, 3) in a frame whose z is the axis
    centre_xy, r_min = trimesh.nsphere.minimum_nsphere(local[:, :2])
    d = np.linalg.norm(local[:, :2] - centre_xy, axis=1)  # (V,) radial distances
    t = local[:, 2]
    best = None
    # A fatter capsule can be shorter; scan radii a little above the smallest enclosing one.
    for r in r_min * np.linspace(1.0, 1.6, 25) + 1e-9:
        reach = np.sqrt(np.maximum(r * r - d * d, 0.0))  # how far past a point the cap still covers it
        top, bottom = np.max(t - reach), np.min(t + reach)
        half = max((top - bottom) / 2, 0.0)
        vol = primitive_volume("capsule", (r, half))
        if best is None or vol < best[0]:
            best = (vol, r, half, (top + bottom) / 2)
    _, r, half, mid = best
    pos = R @ np.array([centre_xy[0], centre_xy[1], mid])
    return Primitive("capsule", (float(r), float(half)), pos, mat_to_quat(R))


def _fit_capsule(pts: np.ndarray, box: Primitive) -> Primitive:
    axes = quat_to_mat(box.quat).T  # rows: the box axes, natural capsule directions
    cands = [_capsule_along(pts, a) for a in axes]
    return min(cands, key=lambda p: p.volume)


def fit_single(points: np.ndarray) -> Primitive:
    """The enclosing box, capsule or sphere of least volume for a point cloud (V, 3)."""
    hull = _hull(points)
    if hull is None:  # flat or degenerate: a thin box around the points
        lo, hi = points.min(0), points.max(0)
        size = tuple(float(max(s, 1e-4)) for s in (hi - lo) / 2)
        return Primitive("box", size, (lo + hi) / 2, np.array([1.0, 0, 0, 0]), 0.0)
    pts = hull.vertices
    box = _fit_box(pts)
    cands = [box, _fit_capsule(pts, box), _fit_sphere(pts)]
    best = min(cands, key=lambda p: p.volume)
    return Primitive(best.kind, best.size, best.pos, best.quat, float(hull.volume / best.volume))


def _halves(mesh: trimesh.Trimesh, normal: np.ndarray, origin: np.ndarray) -> list[np.ndarray]:
    """Vertices of the two halves of `mesh` cut by a plane (cut points included)."""
    out = []
    for n in (normal, -normal):
        try:
            part = trimesh.intersections.slice_mesh_plane(mesh, n, origin, cap=False)
            verts = np.asarray(part.vertices)
        except Exception:  # a broken mesh: fall back to splitting the vertex set
            verts = mesh.vertices[(mesh.vertices - origin) @ n >= 0]
        out.append(verts)
    return out


def fit_mesh(
    mesh: trimesh.Trimesh, max_depth: int = 1, split_below: float = 0.55, gain: float = 0.8
) -> list[Primitive]:
    """Primitives enclosing `mesh` (link frame): one, or a few when one is a poor fit.

    A fit below `split_below` (hull volume / primitive volume) is cut in two across its longest box axis;
    the cut is kept when the halves' primitives total less than `gain` times the single primitive's volume.
    """
    single = fit_single(np.asarray(mesh.vertices))
    if max_depth <= 0 or single.fit >= split_below:
        return [single]
    box = _fit_box(np.asarray(mesh.vertices))
    axes = quat_to_mat(box.quat)
    normal = axes[:, int(np.argmax(box.size))]
    parts = []
    for verts in _halves(mesh, normal, box.pos):
        if len(verts) < 4:
            return [single]
        sub = trimesh.Trimesh(verts, process=False) if len(verts) else None
        parts.extend(fit_mesh(sub, max_depth - 1, split_below, gain) if sub is not None else [])
    if sum(p.volume for p in parts) < gain * single.volume:
        return parts
    return [single]
