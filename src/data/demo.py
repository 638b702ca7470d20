"""Reading a demo artifact and posing its object parts: the conventions every later stage relies on.

Object state per frame (the `demo` schema in src/artifacts.py):
    obj_pos (T, 3) m and obj_quat (T, 4) wxyz are the world pose of the object's canonical frame, which
    is the frame of the bottom part (ARCTIC's canonical object frame). obj_hinge (T,) rad is the hinge
    angle: the top part is the canonical frame rotated by obj_hinge about its -z axis through the origin.
    So a top-part point p (canonical coordinates at hinge 0) is in the world at
        obj_pos + R(obj_quat) @ R_z(-obj_hinge) @ p,
    and a bottom-part point at obj_pos + R(obj_quat) @ p. part_points (2, P, 3) are [bottom, top] surface
    points in canonical coordinates at hinge 0.

Hands: `<side>/joints` (T, 21, 3) world positions in ARCTIC/MANO order (0 wrist; 1-3 index; 4-6 middle;
7-9 pinky; 10-12 ring; 13-15 thumb; tips 16 thumb, 17 index, 18 middle, 19 ring, 20 pinky);
`<side>/wrist_quat` (T, 4) is the MANO global orientation: the rotation from the MANO hand frame to the
world, about the wrist joint (see src/data/synthetic/hand.py for what the axes of that frame mean).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import torch

from src import artifacts, quat
from src.data.rotations import hinge_quat, quat_mul

PART_NAMES = ("bottom", "top")
HINGE_AXIS = (0.0, 0.0, -1.0)  # canonical frame, ARCTIC convention
# ARCTIC/MANO joint order (see the module docstring); the tip indices per finger.
JOINT_NAMES = (
    "wrist",
    "index1",
    "index2",
    "index3",
    "middle1",
    "middle2",
    "middle3",
    "pinky1",
    "pinky2",
    "pinky3",
    "ring1",
    "ring2",
    "ring3",
    "thumb1",
    "thumb2",
    "thumb3",
    "thumb_tip",
    "index_tip",
    "middle_tip",
    "ring_tip",
    "pinky_tip",
)
FINGER_CHAINS = {  # wrist -> ... -> tip, as joint indices
    "thumb": (0, 13, 14, 15, 16),
    "index": (0, 1, 2, 3, 17),
    "middle": (0, 4, 5, 6, 18),
    "ring": (0, 10, 11, 12, 19),
    "pinky": (0, 7, 8, 9, 20),
}


def object_xml(demo: artifacts.Artifact) -> Path:
    """The object model a demo was made with. `meta.object_asset` is relative to the demo's folder (so a
    cache can move between machines); absolute paths of older artifacts work too."""
    folder = Path(str(demo.meta.get("object_asset", "")))
    if not folder.is_absolute() and demo.path is not None:
        folder = demo.path.parent / folder
    return folder / "object.xml"


def load_demo(path: str | os.PathLike) -> artifacts.Artifact:
    """Load and validate a demo artifact (same as `src.artifacts.load(path, "demo")`)."""
    return artifacts.load(path, "demo")


def part_poses(obj_pos: np.ndarray, obj_quat: np.ndarray, obj_hinge: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World poses of [bottom, top]: positions (T, 2, 3) and quaternions (T, 2, 4) wxyz."""
    obj_pos = np.asarray(obj_pos, dtype=np.float64)
    bottom_q = np.asarray(obj_quat, dtype=np.float64)
    top_q = quat_mul(bottom_q, hinge_quat(obj_hinge))
    pos = np.stack([obj_pos, obj_pos], axis=-2)  # the hinge passes through the canonical origin
    return pos, np.stack([bottom_q, top_q], axis=-2)


def pose_parts(
    obj_pos: torch.Tensor, obj_quat: torch.Tensor, hinge: torch.Tensor, part_points: torch.Tensor
) -> torch.Tensor:
    """World positions of the part surface points.

    obj_pos (..., 3), obj_quat (..., 4) wxyz, hinge (...,) rad, part_points (N=2, P, 3) canonical frame
    -> (..., N, P, 3). Part 0 is the bottom (rigid with the base), part 1 the top (on the hinge).
    """
    axis = part_points.new_tensor(HINGE_AXIS)
    q_top = quat.mul(obj_quat, quat.about_axis(axis, hinge))  # (..., 4)
    q_parts = torch.stack((obj_quat, q_top), dim=-2)  # (..., N, 4)
    pts = quat.rotate(q_parts[..., None, :], part_points)  # (..., N, P, 3)
    return pts + obj_pos[..., None, None, :]


def posed_parts(demo: artifacts.Artifact) -> np.ndarray:
    """(T, N, P, 3) world surface points of both parts at every frame (`pose_parts`)."""
    f = lambda a: torch.as_tensor(np.asarray(a), dtype=torch.float64)  # noqa: E731
    pts = pose_parts(f(demo["obj_pos"]), f(demo["obj_quat"]), f(demo["obj_hinge"]), f(demo["part_points"]))
    return pts.numpy()
