"""A small human hand model of our own: 21 joints in ARCTIC/MANO order and surface points, by forward
kinematics from a wrist pose and ten finger parameters.

Hand frame (the MANO wrist convention; `wrist_quat` in a demo is the rotation from this frame to the world,
about the wrist joint, like MANO's global orientation):
    right hand: origin at the wrist joint, fingers extend along -x, the palm faces -y (so +y is the back
        of the hand), the thumb is on the +z side. This is the axis layout of MANO's right template
        (its wrist at x = +0.096 m, finger joints at smaller x, index at +z, pinky at -z, thumb slightly -y).
    left hand: the mirror image through the x = 0 plane, as MANO's left template: fingers along +x,
        palm faces -y, thumb on +z.
Everything is built for the right hand and mirrored (x -> -x in the hand frame) for the left.

Pose parameters q (..., 10), radians:
    [index_mcp, index_curl, middle_mcp, middle_curl, ring_mcp, ring_curl, pinky_mcp, pinky_curl,
     thumb_opposition, thumb_curl]
A finger's MCP flexes by `mcp`, its PIP by `curl` and its DIP by 0.7 * curl (the DIP follows the PIP in
real fingers); flexion turns the finger toward the palm. The thumb rotates about the palm's long axis
by `opposition` (toward the palm side) and flexes its three joints by 0.3, 0.7, 1.0 times `curl`.

Proportions are an average adult hand: 9.3 cm from the wrist to the middle MCP, 7.8 cm palm width,
2.4 cm palm thickness, 18.9 cm hand length, phalanges with decreasing length and radius.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SIDES = ("left", "right")
FINGERS = ("index", "middle", "ring", "pinky")
# ARCTIC/MANO joint indices of each finger: MCP, PIP, DIP, tip.
FINGER_JOINTS = {"index": (1, 2, 3, 17), "middle": (4, 5, 6, 18), "ring": (10, 11, 12, 19), "pinky": (7, 8, 9, 20)}
THUMB_JOINTS = (13, 14, 15, 16)
NQ = 10

# Right-hand geometry in the hand frame, metres (scaled by HandModel.scale).
MCP = {
    "index": (-0.088, 0.0, 0.024),
    "middle": (-0.093, 0.0, 0.003),
    "ring": (-0.087, 0.0, -0.016),
    "pinky": (-0.078, -0.002, -0.033),
}
PHALANX_LENGTH = {  # proximal, middle, distal (to the fingertip surface)
    "index": (0.041, 0.024, 0.021),
    "middle": (0.045, 0.028, 0.023),
    "ring": (0.042, 0.027, 0.022),
    "pinky": (0.034, 0.020, 0.020),
}
PHALANX_RADIUS = {
    "index": (0.0090, 0.0080, 0.0072),
    "middle": (0.0093, 0.0083, 0.0074),
    "ring": (0.0088, 0.0078, 0.0070),
    "pinky": (0.0080, 0.0071, 0.0064),
}
SPREAD = {"index": 0.10, "middle": 0.0, "ring": -0.07, "pinky": -0.13}  # rad about y, + toward the thumb
THUMB_BASE = (-0.024, -0.003, 0.022)  # CMC joint (MANO joint 13)
THUMB_DIR = (-0.70, -0.25, 0.67)  # rest direction of the first thumb bone: distal, radial, a little palmar
THUMB_FLEX = (0.0, -1.0, -0.6)  # where flexion moves the thumb tip at rest: palmar and toward the fingers
THUMB_LENGTH = (0.040, 0.032, 0.029)
THUMB_RADIUS = (0.0110, 0.0098, 0.0085)
THUMB_SHARE = (0.3, 0.7, 1.0)  # share of `curl` per thumb joint (cumulative angles below)
DIP_SHARE = 0.7
PALM_LO = (-0.090, -0.013, -0.042)  # palm box: x from the MCP row to just behind the wrist,
PALM_HI = (0.008, 0.011, 0.036)  # y from the palmar skin to the back of the hand, z pinky to index side
PALM_CENTRE = (-0.045, -0.013, -0.003)  # centre of the palmar skin
MIRROR = np.array([-1.0, 1.0, 1.0])  # right -> left in the hand frame


def side_sign(side: str) -> np.ndarray:
    return MIRROR if side == "left" else np.ones(3)


def hand_rotation(side: str, finger_dir: np.ndarray, palm_normal: np.ndarray) -> np.ndarray:
    """Hand-frame rotation (3, 3) whose fingers point along `finger_dir` and whose palm faces `palm_normal`."""
    n = np.asarray(palm_normal, dtype=np.float64)
    n = n / np.linalg.norm(n)
    f = np.asarray(finger_dir, dtype=np.float64)
    f = f - np.dot(f, n) * n
    f = f / np.linalg.norm(f)
    x = -f if side == "right" else f
    y = -n
    return np.stack([x, y, np.cross(x, y)], axis=1)


def _rot_z(a: np.ndarray) -> np.ndarray:
    """Rotations about +z, (..., 3, 3)."""
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def _rot_axis(axis: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Rotations about a fixed unit axis by angles a (...), (..., 3, 3) (Rodrigues)."""
    k = np.asarray(axis, dtype=np.float64) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    a = np.asarray(a, dtype=np.float64)[..., None, None]
    return np.eye(3) + np.sin(a) * kx + (1 - np.cos(a)) * (kx @ kx)


def _rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _thumb_rest() -> np.ndarray:
    """Rotation taking a bone along -x (flexing toward -y) to the thumb's rest direction and flexion plane."""
    d = np.asarray(THUMB_DIR) / np.linalg.norm(THUMB_DIR)
    fl = np.asarray(THUMB_FLEX, dtype=np.float64)
    fl = fl - np.dot(fl, d) * d
    fl = fl / np.linalg.norm(fl)
    ex, ey = -d, -fl
    return np.stack([ex, ey, np.cross(ex, ey)], axis=1)


@dataclass(frozen=True)
class Segment:
    """One bone of a pose batch: start (..., 3), end of its capsule axis (..., 3), radius, rotation."""

    start: np.ndarray
    end: np.ndarray
    radius: float
    rot: np.ndarray  # (..., 3, 3) bone frame (bone along -x) in the hand frame


@dataclass(frozen=True)
class HandModel:
    """The hand at a given scale; all methods work in the right-hand frame unless they take a side."""

    scale: float = 1.0
    rings: int = 4  # surface sampling of each bone capsule
    around: int = 8

    def _s(self, v: tuple[float, ...]) -> np.ndarray:
        return np.asarray(v, dtype=np.float64) * self.scale

    # ------------------------------------------------------------------------------------ kinematics
    def segments(self, q: np.ndarray) -> tuple[np.ndarray, list[Segment]]:
        """Joints (..., 21, 3) and the 15 bone capsules of poses q (..., 10), right-hand frame."""
        q = np.asarray(q, dtype=np.float64)
        batch = q.shape[:-1]
        joints = np.zeros((*batch, 21, 3))
        segs: list[Segment] = []
        bone = np.array([-1.0, 0.0, 0.0])
        for i, f in enumerate(FINGERS):
            spread = _rot_y(SPREAD[f])
            mcp, curl = q[..., 2 * i], q[..., 2 * i + 1]
            angles = (mcp, mcp + curl, mcp + curl * (1 + DIP_SHARE))
            pos = np.broadcast_to(self._s(MCP[f]), (*batch, 3))
            ids = FINGER_JOINTS[f]
            joints[..., ids[0], :] = pos
            lengths, radii = self._s(PHALANX_LENGTH[f]), self._s(PHALANX_RADIUS[f])
            for k in range(3):
                rot = spread @ _rot_z(angles[k])
                d = rot @ bone
                nxt = pos + lengths[k] * d
                end = nxt - radii[k] * d if k == 2 else nxt  # the fingertip is the apex of the end cap
                segs.append(Segment(pos, end, float(radii[k]), rot))
                joints[..., ids[k + 1], :] = nxt
                pos = nxt
        rest = _thumb_rest()
        opp = _rot_axis(np.array([1.0, 0.0, 0.0]), q[..., 8])
        cum = np.cumsum(np.asarray(THUMB_SHARE))
        pos = np.broadcast_to(self._s(THUMB_BASE), (*batch, 3))
        joints[..., THUMB_JOINTS[0], :] = pos
        lengths, radii = self._s(THUMB_LENGTH), self._s(THUMB_RADIUS)
        for k in range(3):
            rot = opp @ rest @ _rot_z(q[..., 9] * cum[k])
            d = rot @ bone
            nxt = pos + lengths[k] * d
            end = nxt - radii[k] * d if k == 2 else nxt
            segs.append(Segment(pos, end, float(radii[k]), rot))
            joints[..., THUMB_JOINTS[k + 1], :] = nxt
            pos = nxt
        return joints, segs

    def _capsule_local(self, length: float, radius: float, cap: bool) -> np.ndarray:
        """Surface points of a bone capsule in its bone frame (bone along -x from the origin), (n, 3)."""
        u = np.linspace(0.0, 1.0, self.rings)
        phi = np.linspace(0, 2 * np.pi, self.around, endpoint=False)
        ring = np.stack([np.zeros_like(phi), radius * np.cos(phi), radius * np.sin(phi)], -1)
        pts = [ring + np.array([-length * t, 0.0, 0.0]) for t in u]
        if cap:  # a hemisphere beyond the axis end; its apex is the fingertip
            for el in (np.pi / 5, 2 * np.pi / 5):
                r, x = radius * np.cos(el), radius * np.sin(el)
                sub = phi[::2] if el > 1.0 else phi
                pts.append(np.stack([np.full_like(sub, -length - x), r * np.cos(sub), r * np.sin(sub)], -1))
            pts.append(np.array([[-length - radius, 0.0, 0.0]]))
        return np.concatenate(pts)

    def palm_points(self, per_cm: float = 0.7) -> np.ndarray:
        """Points on the palm box surface, right-hand frame, (n, 3)."""
        lo, hi = self._s(PALM_LO), self._s(PALM_HI)
        pts = []
        for axis in range(3):
            a, b = [i for i in range(3) if i != axis]
            na = max(2, int(round((hi[a] - lo[a]) * 100 * per_cm)) + 1)
            nb = max(2, int(round((hi[b] - lo[b]) * 100 * per_cm)) + 1)
            ga, gb = np.meshgrid(np.linspace(lo[a], hi[a], na), np.linspace(lo[b], hi[b], nb), indexing="ij")
            for val in (lo[axis], hi[axis]):
                p = np.zeros((ga.size, 3))
                p[:, a], p[:, b], p[:, axis] = ga.ravel(), gb.ravel(), val
                pts.append(p)
        return np.unique(np.round(np.concatenate(pts), 9), axis=0)

    def surface(self, q: np.ndarray) -> np.ndarray:
        """Hand surface points (..., V, 3) in the right-hand frame: bone capsules plus the palm box."""
        _, segs = self.segments(q)
        batch = np.asarray(q).shape[:-1]
        out = [np.broadcast_to(self.palm_points(), (*batch, *self.palm_points().shape))]
        for k, s in enumerate(segs):
            length = float(np.linalg.norm((s.end - s.start).reshape(-1, 3)[0]))
            local = self._capsule_local(length, s.radius, cap=(k % 3 == 2))
            out.append(s.start[..., None, :] + np.einsum("...ij,nj->...ni", s.rot, local))
        return np.concatenate(out, axis=-2)

    def palm_centre(self, side: str) -> np.ndarray:
        return self._s(PALM_CENTRE) * side_sign(side)

    # ------------------------------------------------------------------------------------ placing
    def world(
        self, side: str, q: np.ndarray, wrist_pos: np.ndarray, wrist_rot: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Joints (..., 21, 3) and surface points (..., V, 3) of `side` at wrist poses (..., 3), (..., 3, 3)."""
        joints, _ = self.segments(q)
        pts = self.surface(q)
        m = side_sign(side)
        place = lambda p: np.einsum("...ij,...nj->...ni", wrist_rot, p * m) + wrist_pos[..., None, :]  # noqa: E731
        return place(joints), place(pts)

    def capsules(
        self, side: str, q: np.ndarray, wrist_pos: np.ndarray, wrist_rot: np.ndarray, samples: int = 7
    ) -> tuple[np.ndarray, np.ndarray]:
        """Axis samples (..., 15, samples, 3) and radii (15,) of the bone capsules, placed in the world."""
        _, segs = self.segments(q)
        m = side_sign(side)
        u = np.linspace(0.0, 1.0, samples)[:, None]
        axis = np.stack([s.start[..., None, :] * (1 - u) + s.end[..., None, :] * u for s in segs], axis=-3)
        axis = np.einsum("...ij,...ksj->...ksi", wrist_rot, axis * m) + wrist_pos[..., None, None, :]
        return axis, np.array([s.radius for s in segs])
