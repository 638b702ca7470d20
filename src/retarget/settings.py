"""The `retarget` config node as typed settings (conf/config.yaml holds the values): the kinematic
optimisation, the object-aware replay and what runs where."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from src.retarget.solver import LMSettings

GROUPS = ("finger", "wrist_rot", "wrist_trans")


@dataclass(frozen=True)
class JointGroups:
    """A value per joint group (rad or m)."""

    finger: float
    wrist_rot: float
    wrist_trans: float

    def as_dict(self) -> dict[str, float]:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class PositionWeights:
    """`retarget.position_weights`: robot keypoints against the unscaled human ones."""

    wrist: float
    tips: float
    other: float


@dataclass(frozen=True)
class ReplaySettings:
    """`retarget.replay`."""

    steps: int  # physics steps with the object pinned at each frame's state
    backend: str | None  # None: sim.backend


@dataclass(frozen=True)
class RetargetSettings:
    """`retarget`."""

    demo: str | None  # a demo artifact to use instead of preparing the clip
    device: str  # torch device of the optimisation
    threads: int | None  # torch CPU threads while optimising
    iterations: int  # Levenberg-Marquardt steps at most
    tol: float
    damping: float
    huber_delta: float  # m
    vector_weight: float
    position_weights: PositionWeights
    smooth: JointGroups
    prior: JointGroups
    finger_init: str  # mid | rest
    wrist_init: str  # mano | palm
    replay: ReplaySettings
    tracking: bool

    @property
    def lm(self) -> LMSettings:
        return LMSettings(iterations=self.iterations, tol=self.tol, damping=self.damping)
