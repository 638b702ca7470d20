"""`show`: a picture of both hands in three poses (rest, fist, spread) and the numbers of each side.

Each side's MJCF is posed on its own and seen from its palm side. Rendering uses MuJoCo's offscreen
Renderer (EGL without a display); where no OpenGL backend works, a matplotlib drawing of the collision
geometry and the kinematic chain stands in, so the command always writes a PNG.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from src.sim.handmodel import HandModel, SideModel  # noqa: E402

log = logging.getLogger("hands")
POSES = ("rest", "fist", "spread")
SIZE = 360  # pixels per panel


@dataclass(frozen=True)
class SideStats:
    """The numbers `show` prints for one side."""

    dof: int
    actions: int
    mimic: int
    K: int
    geoms: int  # collision geoms
    mass: float  # kg, the hand without the virtual wrist links

    def line(self, hand: str, side: str) -> str:
        return (
            f"hand={hand} side={side} dof={self.dof} actions={self.actions} mimic={self.mimic} "
            f"K={self.K} geoms={self.geoms} mass={self.mass:.3f}"
        )


def side_stats(side: SideModel, m: mujoco.MjModel) -> SideStats:
    wrist = m.body(side.wrist_link).id
    return SideStats(
        dof=side.dof,
        actions=side.num_actions,
        mimic=len(side.mimic),
        K=len(side.collision_bodies),
        geoms=int(np.count_nonzero(m.geom_contype)),
        mass=float(m.body_subtreemass[wrist]),
    )


# -------------------------------------------------------------------------------------------------- poses


def _tips(m: mujoco.MjModel, d: mujoco.MjData, side: SideModel, q_act: np.ndarray) -> np.ndarray:
    """(F, 3) fingertip positions for actuated values q_act (A,)."""
    d.qpos[:] = side.expand_mimic(q_act)
    mujoco.mj_kinematics(m, d)
    return np.array([d.site(s).xpos for s in side.tip_sites])


def _palm_centre(m: mujoco.MjModel, d: mujoco.MjData, side: SideModel) -> np.ndarray:
    return d.site(f"{side.collision_bodies[0]}_centre").xpos.copy()


def _palm_normal(pts: np.ndarray) -> np.ndarray:
    """The least-spread direction of points (N, 3): the normal of a roughly flat open hand."""
    return np.linalg.svd(pts - pts.mean(0), full_matrices=False)[2][-1]


def _abduction_joints(side: SideModel, m: mujoco.MjModel, d: mujoco.MjData, rest: np.ndarray) -> np.ndarray:
    """(A,) True for joints that turn a finger within the palm plane (axis near the palm normal)."""
    _tips(m, d, side, rest)
    normal = _palm_normal(np.array([d.site(s).xpos for s in side.link_centre_sites]))
    out = np.zeros(side.num_actions, bool)
    for i, name in enumerate(side.actuated):
        j = m.joint(name).id
        out[i] = i >= 6 and abs(d.xaxis[j] @ normal) > 0.7
    return out


def poses(side: SideModel, m: mujoco.MjModel) -> dict[str, np.ndarray]:
    """Actuated targets (A,) for rest, fist and spread, chosen joint by joint from the tips' geometry.

    fist: each finger joint goes to the limit that brings the fingertips nearer the palm (by > 5 mm);
    spread: each side-to-side joint (axis along the palm normal) to the value among (lower, rest, upper)
    that puts the tips farthest apart; flexion joints stay at rest.
    """
    d = mujoco.MjData(m)
    rest = side.rest_act
    _tips(m, d, side, rest)
    palm = _palm_centre(m, d, side)
    fist, spread = rest.copy(), rest.copy()

    def closeness(q: np.ndarray) -> float:
        return float(np.linalg.norm(_tips(m, d, side, q) - palm, axis=1).sum())

    def spread_of(q: np.ndarray) -> float:
        t = _tips(m, d, side, q)
        return float(np.linalg.norm(t[:, None] - t[None], axis=-1).sum())

    in_plane = _abduction_joints(side, m, d, rest)
    for i in range(6, side.num_actions):  # fingers only; the wrist stays at the origin
        lo, hi = side.act_lower[i], side.act_upper[i]
        trial = rest.copy()
        costs = []
        for v in (rest[i], lo, hi):
            trial[i] = v
            costs.append(closeness(trial))
        # A joint that hardly closes the hand (a twist) stays at rest rather than at an arbitrary limit.
        best = int(np.argmin(costs))
        fist[i] = (rest[i], lo, hi)[best] if costs[0] - costs[best] > 0.005 else rest[i]
        if in_plane[i]:  # flexion joints stay open; only side-to-side joints spread the fingers
            scores = []
            for v in (lo, rest[i], hi):
                trial[i] = v
                scores.append(spread_of(trial))
            spread[i] = (lo, rest[i], hi)[int(np.argmax(scores))]
    return {"rest": rest, "fist": fist, "spread": spread}


# ------------------------------------------------------------------------------------------------- camera


def _view(
    side: SideModel, m: mujoco.MjModel, rest: np.ndarray, fist: np.ndarray
) -> tuple[np.ndarray, np.ndarray, float]:
    """(lookat (3,), direction from the hand to the camera (3,), distance) showing the palm."""
    d = mujoco.MjData(m)
    open_tips = _tips(m, d, side, rest)
    pts = np.array([d.site(s).xpos for s in side.link_centre_sites])  # (K, 3)
    centre = np.concatenate([pts, open_tips]).mean(0)
    normal = _palm_normal(pts)
    # Fingers start closing toward the palm side, where the camera goes (a full fist curls back).
    closing = _tips(m, d, side, rest + 0.3 * (fist - rest))
    if (closing - open_tips).mean(0) @ normal < 0:
        normal = -normal
    reach = np.linalg.norm(np.concatenate([pts, open_tips]) - centre, axis=1).max()
    return centre, normal, float(2.6 * reach + 0.05)


def _camera(lookat: np.ndarray, toward: np.ndarray, distance: float) -> mujoco.MjvCamera:
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = lookat
    forward = -toward / np.linalg.norm(toward)
    cam.azimuth = float(np.degrees(np.arctan2(forward[1], forward[0])))
    cam.elevation = float(np.clip(np.degrees(np.arcsin(forward[2])), -80, 80))
    cam.distance = distance
    return cam


# ------------------------------------------------------------------------------------------------- render


def _render_gl(m: mujoco.MjModel, qpos_list: list[np.ndarray], cam: mujoco.MjvCamera) -> list[np.ndarray]:
    opt = mujoco.MjvOption()
    opt.geomgroup[:] = 0
    opt.geomgroup[2] = 1  # the visual primitives
    d = mujoco.MjData(m)
    images = []
    with mujoco.Renderer(m, SIZE, SIZE) as r:
        for q in qpos_list:
            d.qpos[:] = q
            mujoco.mj_forward(m, d)
            r.update_scene(d, camera=cam, scene_option=opt)
            images.append(r.render().copy())
    return images


def _draw_fallback(ax, m: mujoco.MjModel, q: np.ndarray, toward: np.ndarray, lookat: np.ndarray, dist: float) -> None:
    """Matplotlib stand-in: the kinematic chain as lines, collision geoms as dots sized by their radius."""
    d = mujoco.MjData(m)
    d.qpos[:] = q
    mujoco.mj_kinematics(m, d)
    for b in range(1, m.nbody):
        p = m.body_parentid[b]
        if p > 0:
            seg = np.stack([d.xpos[p], d.xpos[b]])
            ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color="0.3", lw=1.5)
    sel = m.geom_contype > 0
    xyz = d.geom_xpos[sel]
    ax.scatter(xyz[:, 0], xyz[:, 1], xyz[:, 2], s=3e5 * m.geom_rbound[sel] ** 2, c="tab:orange", alpha=0.5)
    half = dist / 3
    for i, setter in enumerate((ax.set_xlim, ax.set_ylim, ax.set_zlim)):
        setter(lookat[i] - half, lookat[i] + half)
    ax.view_init(
        elev=float(np.degrees(np.arcsin(np.clip(toward[2], -1, 1)))),
        azim=float(np.degrees(np.arctan2(toward[1], toward[0]))),
    )
    ax.set_axis_off()


def _picture_model(side: SideModel) -> mujoco.MjModel:
    """The side's model with a light gradient background (a skybox texture) for the pictures."""
    spec = mujoco.MjSpec.from_file(str(side.mjcf))
    spec.add_texture(
        type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
        rgb1=[0.95, 0.95, 0.97],
        rgb2=[0.75, 0.78, 0.82],
        width=64,
        height=64,
    )
    return spec.compile()


def show_hand(hand: HandModel, out: Path) -> tuple[list[str], Path]:
    """Render both sides in the three poses to `out` (PNG); return the per-side lines and the path."""
    models = {s.side: _picture_model(s) for s in hand.sides}
    lines = [side_stats(s, models[s.side]).line(hand.name, s.side) for s in hand.sides]
    panels: dict[str, list] = {}
    views = {}
    for s in hand.sides:
        m = models[s.side]
        targets = poses(s, m)
        views[s.side] = _view(s, m, targets["rest"], targets["fist"])
        panels[s.side] = [s.expand_mimic(targets[p]) for p in POSES]
    images = None
    try:
        images = {side: _render_gl(models[side], qs, _camera(*views[side])) for side, qs in panels.items()}
    except Exception as e:  # no OpenGL backend on this machine: EGL/OSMesa missing or failing
        log.warning("OpenGL rendering failed (%s); drawing with matplotlib instead", e)
    fig = plt.figure(figsize=(3 * len(POSES), 6.3))
    for r, s in enumerate(hand.sides):
        for c, pose in enumerate(POSES):
            title = f"{hand.name} {s.side}: {pose}"
            if images is not None:
                ax = fig.add_subplot(2, len(POSES), r * len(POSES) + c + 1)
                ax.imshow(images[s.side][c])
                ax.set_axis_off()
            else:
                ax = fig.add_subplot(2, len(POSES), r * len(POSES) + c + 1, projection="3d")
                lookat, toward, dist = views[s.side]
                _draw_fallback(ax, models[s.side], panels[s.side][c], toward, lookat, dist)
            ax.set_title(title, fontsize=9)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return lines, out
