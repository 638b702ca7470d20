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


def demo_artifact(path: Path, object_dir: Path, T: int = 60, **traj) -> Path:
    pos, quat, hinge = lift_trajectory(T, **traj)
    arrays = {"obj_pos": pos, "obj_quat": quat, "obj_hinge": hinge, "part_points": box_points()}
    for i, side in enumerate(SIDES):
        x = -0.15 if i == 0 else 0.15
        arrays[f"{side}/joints"] = np.tile(np.array([x, -0.1, 1.1], np.float32), (T, 21, 1))
        arrays[f"{side}/wrist_quat"] = np.tile(np.array([1, 0, 0, 0], np.float32), (T, 1))
    meta = {
        "clip": f"testbox-0-{T}",
        "object": "testbox",
        "source": "test",
        "fps": 60,
        "playback": "demo",
        "object_asset": str(object_dir),
        "hinge_range": [0.0, 2.5],
        "part_names": ["bottom", "top"],
    }
    return artifacts.save(path, "demo", arrays, Provenance("data", {"T": T, **traj}), meta)


def rest_retarget(path: Path, hand: HandModel, model: mujoco.MjModel, T: int) -> Path:
    """Both hands held at their rest pose (wrists at the world origin, away from the object)."""
    data = mujoco.MjData(model)
    arrays = {}
    for sm in hand.sides:
        q = sm.rest_qpos.astype(np.float32)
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
                f"{s}/qpos_kin": np.tile(sm.rest_qpos, (T, 1)).astype(np.float32),
                f"{s}/qpos": np.tile(sm.rest_qpos, (T, 1)).astype(np.float32),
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
