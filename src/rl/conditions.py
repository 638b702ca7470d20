"""The task's conditions: what a curriculum or the evaluation changes about the task, in one object that the
environment reads (`BimanualEnv.set_conditions`).

Nothing else pokes the environment: the virtual-controller curriculum sets `gains`, the ManipTrans schedule
sets `gravity`, `friction` and `limits`, and the evaluation sets `Conditions.evaluation(...)`.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from src.sim.virtual_controller import Gains


@dataclass(frozen=True)
class Conditions:
    gains: Gains | None = None  # the virtual object controller's, per world and DoF; None: off (all zero)
    gravity: tuple[float, float, float] | None = None  # m/s^2; None: the scene's own
    friction: float = 1.0  # scale on every geom's friction
    # error limits (finger keypoints m, object position m, object rotation rad) that end an episode; None:
    # env.terminations.max_* (off unless set); a 0 turns one limit off
    limits: tuple[float, float, float] | None = None
    early_reset: bool = True  # the early reset (env.terminations.early_task); False: whole episodes

    @classmethod
    def evaluation(cls, num_worlds: int, device: torch.device | str = "cpu") -> Conditions:
        """Virtual controller off, nominal gravity and friction, no error limits and no early reset: episodes
        end only when the object falls, a world fails or the clip ends."""
        return cls(gains=Gains.zeros(num_worlds, device), limits=(0.0, 0.0, 0.0), early_reset=False)

    def state_dict(self) -> dict:
        g = self.gains
        return {
            "gains": None if g is None else {k: getattr(g, k).cpu().clone() for k in ("kp", "kv", "force", "strength")},
            "gravity": self.gravity,
            "friction": self.friction,
            "limits": self.limits,
            "early_reset": self.early_reset,
        }

    @classmethod
    def from_state_dict(cls, state: dict, device: torch.device | str) -> Conditions:
        g = state["gains"]
        gains = None if g is None else Gains(**{k: v.to(device) for k, v in g.items()})
        return cls(gains, state["gravity"], state["friction"], state["limits"], state["early_reset"])
