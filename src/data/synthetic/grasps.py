"""Grasps of the synthetic hand on a synthetic object: place the palm, then close each finger until it
touches the surface (exact signed distances of the object's primitives).

A grasp is a wrist pose relative to one part frame plus finger parameters q (10,); during a grasp the
hand moves rigidly with that part, so the contacts found here hold for every frame of the grasp.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from src.data.synthetic.hand import FINGERS, PHALANX_RADIUS, HandModel, hand_rotation
from src.data.synthetic.objects import SyntheticObject

Sdf = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Grasp:
    """Wrist pose (pos (3,), rot (3, 3)) in the frame of part `ref`, finger parameters q (10,)."""

    name: str
    side: str
    ref: str
    pos: np.ndarray
    rot: np.ndarray
    q: np.ndarray
    normal: np.ndarray  # palm normal in the ref frame: pre-grasps back off against it
    gaps: dict[str, float] = field(default_factory=dict)  # closest distance of each finger after closing

    def backed_off(self, name: str, distance: float, q: np.ndarray, extra: np.ndarray | None = None) -> Grasp:
        """The same hand orientation `distance` m away from the surface, with finger pose q."""
        shift = -self.normal * distance + (0 if extra is None else extra)
        return Grasp(name, self.side, self.ref, self.pos + shift, self.rot, q, self.normal)


@dataclass(frozen=True)
class GraspSpec:
    """How to build one grasp: the hand's finger direction and palm normal, where to put the palm."""

    name: str
    side: str
    ref: str
    finger_dir: tuple[float, float, float]
    palm_normal: tuple[float, float, float]
    palm_at: tuple[float, float, float]  # palm centre before sliding (or exactly, if approach is None)
    approach: tuple[float, float, float] | None  # slide the palm along this until it touches
    mcp_weight: float = 1.0  # a finger closes along (mcp, curl) = s * (mcp_weight, curl_weight)
    curl_weight: float = 1.0
    thumb_opposition: float = 0.0  # the thumb closes along (opposition, curl) = (this + s, thumb_curl * s)
    thumb_curl: float = 0.6
    rest_close: float = 0.35  # fingers that find no surface stop at this s
    hinges: tuple[float, ...] = (0.0,)  # hinge angles the grasp is held at: stay clear of the top at all
    table: bool = False  # the grasp is used while the object rests on the table


@dataclass(frozen=True)
class Solver:
    """Closing fingers: clearance to keep, the deepest overlap accepted, and the search ranges."""

    hand: HandModel
    clearance: float = 0.0015
    max_overlap: float = 0.0015
    s_lo: float = -0.2
    s_hi: float = 1.6
    steps: int = 361


def object_sdf(obj: SyntheticObject, spec: GraspSpec) -> Sdf:
    """Signed distance in the canonical frame to everything this grasp must not enter."""

    def sdf(p: np.ndarray) -> np.ndarray:
        d = np.min(np.stack([obj.sdf(p, h) for h in spec.hinges]), axis=0)
        if spec.table:
            d = np.minimum(d, p[..., 1] + obj.height)  # the table top is the bottom face's plane
        return d

    return sdf


def _capsule_gap(solver: Solver, side: str, q: np.ndarray, pos: np.ndarray, rot: np.ndarray, sdf: Sdf) -> np.ndarray:
    """Distance of each of the 15 bone capsules to the surface, for poses q (B, 10): (B, 15)."""
    axis, radii = solver.hand.capsules(side, q, pos, rot)
    return sdf(axis).min(axis=-1) - radii


def _palm_gap(solver: Solver, side: str, pos: np.ndarray, rot: np.ndarray, sdf: Sdf) -> float:
    pts = rot @ (solver.hand.palm_points() * (np.array([-1.0, 1, 1]) if side == "left" else 1)).T
    return float(sdf(pts.T + pos).min())


def place_palm(solver: Solver, spec: GraspSpec, rot: np.ndarray, sdf: Sdf) -> np.ndarray:
    """Wrist position whose palm centre starts at `palm_at` and slides along `approach` to a touch."""
    centre = rot @ solver.hand.palm_centre(spec.side)
    start = np.asarray(spec.palm_at, dtype=np.float64) - centre
    if spec.approach is None:
        return start
    a = np.asarray(spec.approach, dtype=np.float64)
    a = a / np.linalg.norm(a)
    gap = lambda d: _palm_gap(solver, spec.side, start + d * a, rot, sdf) - solver.clearance  # noqa: E731
    if gap(0.0) <= 0:
        raise ValueError(f"grasp {spec.name}: the palm starts inside the object")
    steps = np.arange(0.0, 0.3, 0.002)  # march to the first touch (the object may be thin), then bisect
    hit = next((i for i, d in enumerate(steps) if gap(d) <= 0), None)
    if hit is None:
        raise ValueError(f"grasp {spec.name}: the palm never reaches the object")
    lo, hi = steps[hit - 1], steps[hit]
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if gap(mid) > 0 else (lo, mid)
    return start + lo * a


def _close(
    solver: Solver,
    side: str,
    q0: np.ndarray,
    idx: tuple[int, int],
    w: tuple[float, float],
    seg: slice,
    pos: np.ndarray,
    rot: np.ndarray,
    sdf: Sdf,
    rest: float,
) -> tuple[float, float]:
    """Close one finger (parameters q[idx] = s * w) to its first touch; return (s, gap)."""
    s = np.linspace(solver.s_lo, solver.s_hi, solver.steps)
    q = np.repeat(q0[None], len(s), axis=0)
    q[:, idx[0]] = q0[idx[0]] + s * w[0]
    q[:, idx[1]] = q0[idx[1]] + s * w[1]
    gap = _capsule_gap(solver, side, q, pos, rot, sdf)[:, seg].min(axis=1)  # (S,)
    ok = (gap >= -solver.max_overlap) & (gap <= solver.clearance)
    zero = int(np.searchsorted(s, 0.0))
    touching = np.flatnonzero(ok[zero:])
    if len(touching):
        i = zero + int(touching[0])
    elif (gap[zero:] > solver.clearance).all():
        i = int(np.searchsorted(s, rest))  # reaches nothing: a relaxed, half-closed finger
    else:  # already overlapping at s = 0: open (extend) the finger until it is clear
        clear = np.flatnonzero(gap[: zero + 1] >= -solver.max_overlap)
        i = int(clear[-1]) if len(clear) else int(np.argmax(gap))
    return float(s[i]), float(gap[i])


def solve_grasp(solver: Solver, obj: SyntheticObject, spec: GraspSpec) -> Grasp:
    """Place the palm, then close the four fingers and the thumb one by one."""
    sdf = object_sdf(obj, spec)
    rot = hand_rotation(spec.side, np.asarray(spec.finger_dir), np.asarray(spec.palm_normal))
    pos = place_palm(solver, spec, rot, sdf)
    q = np.zeros(10)
    gaps = {}
    w = (spec.mcp_weight, spec.curl_weight)
    for i, f in enumerate(FINGERS):
        s, g = _close(
            solver, spec.side, q, (2 * i, 2 * i + 1), w, slice(3 * i, 3 * i + 3), pos, rot, sdf, spec.rest_close
        )
        q[2 * i], q[2 * i + 1] = s * w[0], s * w[1]
        gaps[f] = g
    q_t = q.copy()
    q_t[8] = spec.thumb_opposition
    s, g = _close(solver, spec.side, q_t, (8, 9), (1.0, spec.thumb_curl), slice(12, 15), pos, rot, sdf, spec.rest_close)
    q[8], q[9] = spec.thumb_opposition + s, spec.thumb_curl * s
    gaps["thumb"] = g
    normal = np.asarray(spec.palm_normal, dtype=np.float64)
    return Grasp(spec.name, spec.side, spec.ref, pos, rot, q, normal / np.linalg.norm(normal), gaps)


def open_pose(grasp: Grasp, amount: float = 0.15) -> np.ndarray:
    """A relaxed, open hand with the grasp's thumb opposition (for pre-grasps and free motion)."""
    q = np.full(10, amount)
    q[8] = 0.5 * grasp.q[8]
    q[9] = 0.1
    return q


def grasp_specs(obj: SyntheticObject, lid_max: float, hand: HandModel) -> dict[str, GraspSpec]:
    """The grasps the scripted demonstration uses on this object (canonical frame).

    end_<side>: both hands hold the two ends, palm on the end face (tilted toward the top face for thin
        objects), fingers pointing to the back and closing around the back edge, thumb along the end.
    under_left: the left hand holds the object alone from below, palm up, fingers around the back edge,
        thumb toward the left end; it keeps clear of the lid at every angle of the opening.
    lip_right: palm up in front of the object, fingertips under the lid's front lip.
    """
    w, d = obj.half_width, obj.depth
    rest, _ = hand.segments(np.zeros(10))
    palm = -hand.palm_centre("right")[0]  # wrist to palm centre along the fingers
    knuckles = -rest[4, 0]  # wrist to the middle MCP
    reach = -rest[17, 0]  # wrist to the index fingertip, fingers straight
    beta = np.radians(obj.end_tilt_deg)
    specs = {}
    for side, sgn in (("left", -1.0), ("right", 1.0)):
        normal = (0.0, -np.sin(beta), -sgn * np.cos(beta))
        # knuckles 1.2 cm before the back face, so the fingers reach past the back edge and wrap it;
        # the palm starts 6 cm out and slides in until it touches
        specs[f"end_{side}"] = GraspSpec(
            f"end_{side}", side, "bottom", (1.0, 0.0, 0.0), normal,
            palm_at=(-0.012 - (knuckles - palm), obj.palm_height, sgn * (w + 0.06)), approach=(0.0, 0.0, -sgn),
            table=True,
        )  # fmt: skip
    # palm centre under the object with the knuckles at the back edge (or under the front half of deep
    # objects), 4.5 cm in from the left end so the thumb reaches it; the palm rises from 5 cm below
    specs["under_left"] = GraspSpec(
        "under_left", "left", "bottom", (1.0, 0.0, 0.0), (0.0, 1.0, 0.0),
        palm_at=(-(knuckles - palm) - max(0.0, d - 0.09), -obj.height - 0.05, -w + 0.045), approach=(0.0, 1.0, 0.0),
        hinges=tuple(np.linspace(0.0, lid_max, 5)),
    )  # fmt: skip
    # straight index fingertip 4 mm in front of the bottom's front face; finger axes 2.5 mm under the
    # lip's underside (y = 0), the palm (thicker than the fingers) in front of the lip
    finger_y = -(float(hand._s(PHALANX_RADIUS["middle"])[1]) + 0.0025)
    palm_y = finger_y - float(hand.palm_centre("right")[1])
    specs["lip_right"] = GraspSpec(
        "lip_right", "right", "top", (1.0, 0.0, 0.0), (0.0, 1.0, 0.0),
        palm_at=(-d - 0.004 - reach + palm, palm_y, 0.0), approach=None,
        mcp_weight=0.3, curl_weight=1.0,
    )  # fmt: skip
    return specs
