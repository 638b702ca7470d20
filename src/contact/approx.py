"""Contact approximation (paper appendix "Contact Approximation") as small pure functions.

Per frame and hand: object surface points within gamma of the human hand surface are contacts; at most
N_c are kept by farthest-point sampling; each is assigned to the nearest robot collision-link centre
(of the replayed hand); per (object part, link) the assigned points are averaged into the contact tensor
C (T, N, K, 3), and a pair with none is invalid in the mask M (T, N, K). When the source already has
object-surface contact points (the DexMachina format), those are the starting set. Points are then
expressed in the object base (canonical) frame, where the environment compares its sensed contacts.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation


def farthest_points(points: np.ndarray, k: int) -> np.ndarray:
    """Indices of at most k farthest-point samples of points (n, 3), starting from the first point."""
    n = len(points)
    if n <= k:
        return np.arange(n)
    chosen = np.zeros(k, np.int64)
    dist = np.linalg.norm(points - points[0], axis=-1)
    for i in range(1, k):
        chosen[i] = int(np.argmax(dist))
        dist = np.minimum(dist, np.linalg.norm(points - points[chosen[i]], axis=-1))
    return chosen


def near_surface(object_points: np.ndarray, hand_points: np.ndarray, gamma: float) -> np.ndarray:
    """Mask (n,) of object points (n, 3) whose nearest hand point (V, 3) is closer than gamma."""
    d, _ = cKDTree(hand_points).query(object_points, distance_upper_bound=gamma)
    return d < gamma


def aggregate(points: np.ndarray, parts: np.ndarray, links: np.ndarray, n_parts: int = 2):
    """Mean contact per (part, nearest link): points (c, 3), parts (c,), link centres (K, 3)
    -> pos (N, K, 3) (zeros where invalid) and valid (N, K) bool."""
    K = len(links)
    pos, count = np.zeros((n_parts, K, 3)), np.zeros((n_parts, K))
    if len(points):
        nearest = np.argmin(np.linalg.norm(points[:, None] - links[None], axis=-1), axis=1)  # (c,)
        np.add.at(pos, (parts, nearest), points)
        np.add.at(count, (parts, nearest), 1.0)
    valid = count > 0
    pos[valid] /= count[valid][:, None]
    return pos, valid


def to_base_frame(points: np.ndarray, obj_pos: np.ndarray, obj_quat: np.ndarray) -> np.ndarray:
    """World points (..., 3) -> object base frame, pose pos (3,), quat wxyz (4,)."""
    R = Rotation.from_quat(np.asarray(obj_quat, np.float64), scalar_first=True).as_matrix()
    return (np.asarray(points) - obj_pos) @ R


def frame_contacts_from_verts(
    part_world: np.ndarray, hand_verts: np.ndarray, gamma: float, max_points: int
) -> tuple[np.ndarray, np.ndarray]:
    """Raw contacts of one frame: part_world (N, P, 3) posed surface points, hand_verts (V, 3)
    -> contact points (c, 3) with c <= max_points and their parts (c,)."""
    N, P, _ = part_world.shape
    flat = part_world.reshape(-1, 3)
    mask = near_surface(flat, hand_verts, gamma)
    pts, parts = flat[mask], np.repeat(np.arange(N), P)[mask]
    keep = farthest_points(pts, max_points)
    return pts[keep], parts[keep]


def frame_contacts_given(points: np.ndarray, part: np.ndarray, max_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Raw contacts of one frame from a source's own points (C, 3) and parts (C,) (-1 = none)."""
    ok = part >= 0
    pts, parts = points[ok], part[ok].astype(np.int64)
    keep = farthest_points(pts, max_points)
    return pts[keep], parts[keep]


def contact_tensor(
    raw: list[tuple[np.ndarray, np.ndarray]], link_pos: np.ndarray, obj_pos: np.ndarray, obj_quat: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per frame raw contacts (world), link centres (T, K, 3), object poses -> pos (T, N, K, 3) in the base
    frame, valid (T, N, K), raw counts per part (T, N)."""
    T, K = link_pos.shape[:2]
    pos, valid, counts = np.zeros((T, 2, K, 3)), np.zeros((T, 2, K), bool), np.zeros((T, 2), np.int64)
    for t, (pts, parts) in enumerate(raw):
        p, v = aggregate(pts, parts, link_pos[t])
        pos[t] = np.where(v[..., None], to_base_frame(p, obj_pos[t], obj_quat[t]), 0.0)
        valid[t] = v
        counts[t] = np.bincount(parts, minlength=2)[:2]
    return pos, valid, counts
