"""Where everything lives in a compiled two-hand scene: qpos/qvel/actuator indices and sensor slices.

`add_sensors(scene)` adds, before compiling, the sensors the environment reads (per hand side):
    keypoints   framepos of each keypoint site                      (Kp, 3)  world
    wrist       framepos + framequat of the wrist site              (7,)     world, wxyz
    contacts    one `contact` sensor per (object part, robot collision link), data found/force/pos reduced
                to the net force at its force-weighted centroid     (N, K, 7)
`SceneLayout.from_model(model, hand)` then turns names into index tensors, so per-step code only gathers.
Contact sensors are MuJoCo's own (C and Warp alike), so both backends report the same quantities.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
import torch

from src.artifacts import SIDES
from src.sim.handmodel import HandModel
from src.sim.scene import Scene
from src.sim.virtual_controller import ObjectDofs

PARTS = ("bottom", "top")
CONTACT_DATA = 1 | 2 | 16  # found, force, pos (mjtConDataType bits)
CONTACT_NETFORCE = 3  # mjtConReduce: net force at the force-weighted centroid
CONTACT_WIDTH = 7  # found (1) + force (3) + pos (3)


def _sensor_name(side: str, kind: str, *parts: str) -> str:
    return "/".join(("sensor", side, kind, *parts))


def add_sensors(scene: Scene) -> None:
    """Add the environment's sensors to the uncompiled scene spec (keypoints, wrist, contacts)."""
    spec, S, O = scene.spec, mujoco.mjtSensor, mujoco.mjtObj
    for side_model in scene.hand.sides:
        side = side_model.side
        for site in side_model.keypoint_sites:
            spec.add_sensor(
                name=_sensor_name(side, "kp", site),
                type=S.mjSENS_FRAMEPOS,
                objtype=O.mjOBJ_SITE,
                objname=scene.name(side, site),
            )
        wrist = scene.name(side, side_model.wrist_site)
        spec.add_sensor(
            name=_sensor_name(side, "wrist_pos"), type=S.mjSENS_FRAMEPOS, objtype=O.mjOBJ_SITE, objname=wrist
        )
        spec.add_sensor(
            name=_sensor_name(side, "wrist_quat"), type=S.mjSENS_FRAMEQUAT, objtype=O.mjOBJ_SITE, objname=wrist
        )
        if not scene.has_object:
            continue
        for part in PARTS:
            for link in side_model.collision_bodies:
                spec.add_sensor(
                    name=_sensor_name(side, "contact", part, link),
                    type=S.mjSENS_CONTACT,
                    objtype=O.mjOBJ_BODY,
                    objname=f"object/{part}",
                    reftype=O.mjOBJ_BODY,
                    refname=scene.name(side, link),
                    intprm=[CONTACT_DATA, CONTACT_NETFORCE, 1],
                )


def _adr(model: mujoco.MjModel, name: str) -> int:
    return int(model.sensor_adr[model.sensor(name).id])


def _index(values) -> torch.Tensor:
    return torch.as_tensor(np.asarray(values, dtype=np.int64))


@dataclass
class SceneLayout:
    """Index tensors (on CPU until `.to(device)`) for gathering from backend views; sides stacked left, right."""

    qpos: torch.Tensor  # (2, J) hand joint qpos indices, HandModel joint order
    qvel: torch.Tensor  # (2, J)
    act_qpos: torch.Tensor  # (2, A) qpos index of each actuated joint, action order
    act_qvel: torch.Tensor  # (2, A)
    ctrl: torch.Tensor  # (2, A) actuator index of each actuated joint
    keypoints: torch.Tensor  # (2, Kp, 3) sensordata indices
    wrist: torch.Tensor  # (2, 7) sensordata indices: pos, quat wxyz
    contacts: torch.Tensor | None  # (2, N, K, 7) sensordata indices, None without an object
    obj: ObjectDofs | None
    obj_qpos: torch.Tensor | None = None  # (8,) the object's DoFs as index tensors (no per-step host copies)
    obj_qvel: torch.Tensor | None = None  # (7,)
    obj_bodies: torch.Tensor | None = None  # (2,) bottom, top

    def __post_init__(self) -> None:
        if self.obj is not None and self.obj_qpos is None:
            self.obj_qpos, self.obj_qvel = _index(self.obj.qpos), _index(self.obj.qvel)
            self.obj_bodies = _index(self.obj.bodies)

    @classmethod
    def from_model(cls, model: mujoco.MjModel, hand: HandModel) -> SceneLayout:
        qpos, qvel, aq, av, ctrl, kp, wrist, con = [], [], [], [], [], [], [], []
        for sm in hand.sides:
            side = sm.side
            joints = [model.joint(f"{side}/{j}") for j in sm.joints]
            qpos.append([int(j.qposadr[0]) for j in joints])
            qvel.append([int(j.dofadr[0]) for j in joints])
            aq.append([qpos[-1][i] for i in sm.actuated_idx])
            av.append([qvel[-1][i] for i in sm.actuated_idx])
            ctrl.append([model.actuator(f"{side}/{a}").id for a in sm.actuators])
            kp.append([[_adr(model, _sensor_name(side, "kp", s)) + k for k in range(3)] for s in sm.keypoint_sites])
            p, q = _adr(model, _sensor_name(side, "wrist_pos")), _adr(model, _sensor_name(side, "wrist_quat"))
            wrist.append([p, p + 1, p + 2, q, q + 1, q + 2, q + 3])
            if con is None:  # no object: no contact sensors on either side
                continue
            try:
                con.append(
                    [
                        [
                            [_adr(model, _sensor_name(side, "contact", part, link)) + k for k in range(CONTACT_WIDTH)]
                            for link in sm.collision_bodies
                        ]
                        for part in PARTS
                    ]
                )
            except KeyError:
                con = None
        has_object = con is not None and model.njnt > 0 and _has_joint(model, "object/root")
        return cls(
            qpos=_index(qpos),
            qvel=_index(qvel),
            act_qpos=_index(aq),
            act_qvel=_index(av),
            ctrl=_index(ctrl),
            keypoints=_index(kp),
            wrist=_index(wrist),
            contacts=_index(con) if has_object else None,
            obj=ObjectDofs.from_model(model) if has_object else None,
        )

    def to(self, device: torch.device) -> SceneLayout:
        moved = {k: (v.to(device) if isinstance(v, torch.Tensor) else v) for k, v in self.__dict__.items()}
        return SceneLayout(**moved)


def object_states(demo: Any) -> np.ndarray:
    """(T, 8) the object's qpos block per frame of a demo: position, quaternion wxyz, hinge."""
    return np.concatenate([demo["obj_pos"], demo["obj_quat"], demo["obj_hinge"][:, None]], axis=1).astype(np.float64)


def initial_qpos(model: mujoco.MjModel, layout: SceneLayout, q_hands: np.ndarray, obj: np.ndarray | None) -> np.ndarray:
    """(T, nq) states: hands at q_hands (T, 2, J), the object (if any) at obj (T, 8), the rest at qpos0."""
    T = q_hands.shape[0]
    qpos = np.tile(model.qpos0, (T, 1))
    qpos[:, layout.qpos.cpu().numpy().ravel()] = q_hands.reshape(T, -1)
    if obj is not None and layout.obj is not None:
        qpos[:, list(layout.obj.qpos)] = obj
    return qpos


def _has_joint(model: mujoco.MjModel, name: str) -> bool:
    try:
        model.joint(name)
    except KeyError:
        return False
    return True


__all__ = ["PARTS", "SIDES", "SceneLayout", "add_sensors", "initial_qpos", "object_states"]
