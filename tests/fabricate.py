"""Small, real inputs that tests build themselves: a hinged-box object model and artifacts around it.

Used until (and besides) the real pipeline: the object follows the project's object-model conventions,
the artifacts pass the artifact contract, and the hands' reference motion is computed with MuJoCo.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from src import artifacts
from src.artifacts import SIDES, Provenance
from src.sim.handmodel import HandModel

BOX_XML = """<mujoco model="testbox">
  <compiler angle="radian"/>
  <worldbody>
    <body name="bottom">
      <freejoint name="root"/>
      <geom name="bottom_hull0" type="box" size="0.05 0.04 0.04" pos="0 0 0" mass="0.3"
            contype="1" conaffinity="7" friction="1 0.005 0.0001" group="3"/>
      <body name="top">
        <joint name="hinge" type="hinge" axis="0 0 -1" range="0 2.5" damping="0.02"/>
        <geom name="top_hull0" type="box" size="0.05 0.04 0.004" pos="0 0 0.044" mass="0.05"
              contype="1" conaffinity="7" group="3"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""

SUPPORT_TOP = 0.95


def write_box_object(folder: Path) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "object.xml"
    path.write_text(BOX_XML)
    return path


def box_points(n: int = 200, seed: int = 0) -> np.ndarray:
    """(2, n, 3) points on the bottom box and the lid, canonical frame."""
    rng = np.random.default_rng(seed)
    bottom = rng.uniform(-1, 1, (n, 3)) * [0.05, 0.04, 0.04]
    top = rng.uniform(-1, 1, (n, 3)) * [0.05, 0.04, 0.004] + [0, 0, 0.044]
    return np.stack([bottom, top]).astype(np.float32)


def lift_trajectory(T: int, lift: float = 0.08, yaw: float = 0.3, hinge: float = 0.5, start_z: float | None = None):
    """Object pos (T, 3), quat (T, 4) and hinge (T,) for a smooth lift, yaw and lid opening."""
    s = np.clip(np.arange(T) / max(1, T - 1), 0, 1)
    s = 3 * s**2 - 2 * s**3
    z0 = SUPPORT_TOP + 0.04 if start_z is None else start_z
    pos = np.stack([np.zeros(T), np.full(T, -0.08), z0 + lift * s], -1)
    half = 0.5 * yaw * s
    quat = np.stack([np.cos(half), np.zeros(T), np.zeros(T), np.sin(half)], -1)
    return pos.astype(np.float32), quat.astype(np.float32), (hinge * s).astype(np.float32)


def demo_meta(object_dir: Path, T: int) -> dict:
    """The demo meta the pipeline reads, for the test box."""
    return {
        "clip": f"testbox-0-{T}",
        "object": "testbox",
        "source": "test",
        "fps": 60,
        "playback": "demo",
        "object_asset": str(object_dir),
        "hinge_range": [0.0, 2.5],
        "part_names": ["bottom", "top"],
    }


def demo_artifact(path: Path, object_dir: Path, T: int = 60, **traj) -> Path:
    pos, quat, hinge = lift_trajectory(T, **traj)
    arrays = {"obj_pos": pos, "obj_quat": quat, "obj_hinge": hinge, "part_points": box_points()}
    for i, side in enumerate(SIDES):
        x = -0.15 if i == 0 else 0.15
        arrays[f"{side}/joints"] = np.tile(np.array([x, -0.1, 1.1], np.float32), (T, 21, 1))
        arrays[f"{side}/wrist_quat"] = np.tile(np.array([1, 0, 0, 0], np.float32), (T, 1))
    meta = demo_meta(object_dir, T)
    return artifacts.save(path, "demo", arrays, Provenance("data", {"T": T, **traj}), meta)


def rest_retarget(path: Path, hand: HandModel, model: mujoco.MjModel, T: int) -> Path:
    """Both hands held at their rest pose, 0.3 m to either side of the world origin and 0.5 m up: away from
    the object, from each other and from the floor."""
    data = mujoco.MjData(model)
    arrays, rest = {}, {}
    for sm in hand.sides:
        q = rest[sm.side] = sm.rest_qpos.astype(np.float32).copy()
        for name, v in zip(sm.wrist_trans, (-0.3 if sm.side == "left" else 0.3, 0.0, 0.5), strict=True):
            q[sm.joints.index(name)] = v
        for j, name in enumerate(sm.joints):
            data.qpos[model.joint(f"{sm.side}/{name}").qposadr[0]] = q[j]
    mujoco.mj_kinematics(model, data)
    for sm in hand.sides:
        s = sm.side

        def site(n: str, s: str = s) -> np.ndarray:
            return data.site_xpos[model.site(f"{s}/{n}").id].astype(np.float32)

        kp = np.stack([site(n) for n in sm.keypoint_sites])
        wid = model.site(f"{s}/{sm.wrist_site}").id
        wq = np.zeros(4)
        mujoco.mju_mat2Quat(wq, data.site_xmat[wid])
        wrist = np.concatenate([data.site_xpos[wid], wq]).astype(np.float32)
        centres = np.stack([site(n) for n in sm.link_centre_sites])
        arrays.update(
            {
                f"{s}/qpos_kin": np.tile(rest[s], (T, 1)),
                f"{s}/qpos": np.tile(rest[s], (T, 1)),
                f"{s}/keypoints": np.tile(kp, (T, 1, 1)),
                f"{s}/wrist_pose": np.tile(wrist, (T, 1)),
                f"{s}/link_pos": np.tile(centres, (T, 1, 1)),
            }
        )
    return artifacts.save(path, "retarget", arrays, Provenance("retarget", {"rest": True, "T": T}))


def empty_contacts(path: Path, hand: HandModel, T: int) -> Path:
    arrays = {}
    for sm in hand.sides:
        K = len(sm.collision_bodies)
        arrays[f"{sm.side}/pos"] = np.zeros((T, 2, K, 3), np.float32)
        arrays[f"{sm.side}/valid"] = np.zeros((T, 2, K), bool)
    return artifacts.save(path, "contacts", arrays, Provenance("contact", {"empty": True, "T": T}))


# ------------------------------------------------------------------ a human-proportioned hand (tests only)
# Right hand in the MANO wrist frame (origin at the wrist joint): fingers along -x, palm facing -y, thumb
# on +z; the left hand is its mirror image through x = 0 (as MANO's templates). ARCTIC/MANO joint order.
_MCP = {1: (-0.088, 0.0, 0.024), 4: (-0.093, 0.0, 0.003), 10: (-0.087, 0.0, -0.016), 7: (-0.078, -0.002, -0.033)}
_FINGERS = {
    1: (0.041, 0.024, 0.021, 17),
    4: (0.045, 0.028, 0.023, 18),
    10: (0.042, 0.027, 0.022, 19),
    7: (0.034, 0.020, 0.020, 20),
}  # MCP index -> phalanx lengths, tip index
_THUMB_BASE, _THUMB_DIR, _THUMB_LEN = (-0.024, -0.012, 0.022), (-0.70, -0.25, 0.67), (0.040, 0.032, 0.029)


def _rot(axis, angle: float) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    axis = np.asarray(axis, np.float64)
    return Rotation.from_rotvec(axis / np.linalg.norm(axis) * angle).as_matrix()


def hand_local(curl: float, thumb: float) -> np.ndarray:
    """(21, 3) right-hand joints in the MANO wrist frame; curl, thumb in [0, 1] close the fingers."""
    J = np.zeros((21, 3))
    for mcp, (l1, l2, l3, tip) in _FINGERS.items():
        p, d = np.array(_MCP[mcp]), np.array([-1.0, 0.0, 0.0])
        J[mcp] = p
        for k, (length, ang) in enumerate(zip((l1, l2, l3), (0.8 * curl, 1.2 * curl, 0.8 * curl), strict=True)):
            d = _rot((0, 0, 1), ang) @ d  # flexion turns -x toward -y (the palm)
            p = p + length * d
            J[(mcp + k + 1) if k < 2 else tip] = p
    p, d = np.array(_THUMB_BASE), np.array(_THUMB_DIR) / np.linalg.norm(_THUMB_DIR)
    J[13] = p
    for k, length in enumerate(_THUMB_LEN):
        d = _rot((1, 0, 0), 0.5 * thumb) @ d  # toward the palm side (-y) and the fingers (-z)
        p = p + length * d
        J[14 + k if k < 2 else 16] = p
    return J


def hand_surface(J: np.ndarray, per_bone: int = 12, radius: float = 0.008) -> np.ndarray:
    """(V, 3) points on capsules around the bones of joints J (..., 21, 3), a stand-in for MANO verts."""
    bones = [
        (0, 1),
        (0, 4),
        (0, 10),
        (0, 7),
        (0, 13),
        (1, 2),
        (2, 3),
        (3, 17),
        (4, 5),
        (5, 6),
        (6, 18),
        (10, 11),
        (11, 12),
        (12, 19),
        (7, 8),
        (8, 9),
        (9, 20),
        (13, 14),
        (14, 15),
        (15, 16),
    ]
    rng = np.random.default_rng(0)
    pts = []
    for a, b in bones:
        s = rng.uniform(0, 1, per_bone)
        offs = rng.normal(size=(per_bone, 3))
        offs = radius * offs / np.linalg.norm(offs, axis=-1, keepdims=True)
        pts.append(J[..., a, None, :] + s[:, None] * (J[..., b, None, :] - J[..., a, None, :]) + offs)
    return np.concatenate(pts, axis=-2)


def grasp_demo(path: Path, object_dir: Path, T: int = 40, verts: bool = True) -> Path:
    """A demo whose two human hands approach the test box from its sides and close on it while it lifts."""
    from scipy.spatial.transform import Rotation

    pos, quat, hinge = lift_trajectory(T, lift=0.04, yaw=0.2, hinge=0.3)
    arrays = {"obj_pos": pos, "obj_quat": quat, "obj_hinge": hinge, "part_points": box_points()}
    s = np.clip(np.arange(T) / max(1, T - 1) * 2.0, 0, 1)  # approach and close over the first half
    for side in SIDES:
        sign = -1.0 if side == "left" else 1.0
        mirror = np.array([-1.0, 1.0, 1.0]) if side == "left" else np.ones(3)
        # hand frame -> world: fingers point at the box from the side (world -sign x), palm faces it
        fingers_world, palm_world = np.array([-sign, 0.0, 0.0]), np.array([-sign, 0.0, -0.3])
        f_local = mirror * np.array([-1.0, 0.0, 0.0])
        # rotation taking local fingers (-x or +x) to world fingers and local palm (-y) toward the box side
        R = Rotation.align_vectors([fingers_world, palm_world], [f_local, [0.0, -1.0, 0.0]])[0].as_matrix()
        J, Q = [], []
        for t in range(T):
            local = hand_local(0.9 * s[t], 0.8 * s[t]) * mirror
            wrist = pos[t] + np.array([sign * (0.05 + 0.16 - 0.06 * s[t]), 0.0, 0.03])
            Rt = Rotation.from_rotvec([0, 0, 0.5 * 0.2 * (t / max(1, T - 1))]).as_matrix() @ R
            J.append(local @ Rt.T + wrist)
            Q.append(Rotation.from_matrix(Rt).as_quat(scalar_first=True))
        J = np.asarray(J, np.float32)
        arrays[f"{side}/joints"] = J
        arrays[f"{side}/wrist_quat"] = np.asarray(Q, np.float32)
        if verts:
            arrays[f"{side}/verts"] = hand_surface(J).astype(np.float32)
    meta = demo_meta(object_dir, T)
    return artifacts.save(path, "demo", arrays, Provenance("data", {"T": T, "grasp": True, "verts": verts}), meta)
