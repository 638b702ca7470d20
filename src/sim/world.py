"""The environment's compiled world: both hands, the support and the object, the sensors the environment
reads, and (only for the legacy weld controller) the controller's welds; with its layout of indices."""

from __future__ import annotations

from pathlib import Path

import mujoco

from src.sim.handmodel import HandModel
from src.sim.layout import SceneLayout, add_sensors
from src.sim.scene import build_scene
from src.sim.settings import CONTROLLERS, SimSettings
from src.sim.weld_controller import add_controller_welds


def compile_scene(
    hand: HandModel, object_xml: Path | str | None, sim: SimSettings, controller: str = "pd", torque_scale: float = 1.0
) -> tuple[mujoco.MjModel, SceneLayout]:
    """Scene with the environment's sensors (and, for `controller="weld"`, the welds), compiled, and its layout."""
    if controller not in CONTROLLERS:
        raise ValueError(f"env.virtual_controller.kind '{controller}' is not one of {', '.join(CONTROLLERS)}")
    scene = build_scene(hand, object_xml, sim)
    add_sensors(scene)
    if scene.has_object and controller == "weld":
        add_controller_welds(scene.spec, torque_scale=torque_scale)
    model = scene.compile()
    return model, SceneLayout.from_model(model, hand)
