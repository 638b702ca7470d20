"""The `retarget` config node as typed settings (conf/config.yaml holds the values): the kinematic
optimisation, the object-aware replay and what runs where."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass


@dataclass(frozen=True)
class LMSettings:
    """The solver's own constants besides what `retarget.*` sets (iterations, tol, damping)."""

    iterations: int  # at most this many accepted or rejected steps (retarget.iterations)
    tol: float  # stop when an accepted step lowers the total cost by less than this, relative (retarget.tol)
    damping: float  # initial Marquardt damping, times diag(H) + floor (retarget.damping)
    damping_floor: float = 1e-6  # added to diag(H) in the damping, so joints without influence stay put
    damping_up: float = 10.0
    damping_down: float = 0.3
    max_damping: float = 1e8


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
    wrist_gain_scale: float  # the wrist servos' kp and kv times this during the replay

    def backend_for(self, sim_backend: str) -> str:
        """The replay's simulation backend: its own, or the scene's (`sim.backend`)."""
        return self.backend or sim_backend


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
