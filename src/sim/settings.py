"""The `sim` config node as typed settings (conf/sim/*.yaml holds the values; `src.settings.typed` builds
them): physics options shared by both backends, the scene around the hands, extra collision pairs and
MuJoCo Warp's per-world buffers."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SupportSettings:
    """`sim.scene.support`: the fixed box the object starts on."""

    enabled: bool
    xy: tuple[float, float]  # m, centre of the footprint
    top: float  # m, height of the top face
    size: tuple[float, float, float]  # m, full extents
    friction: float


@dataclass(frozen=True)
class SceneSettings:
    """`sim.scene`."""

    floor: bool
    support: SupportSettings
    object_pos: tuple[float, float, float]  # m, where the object's free joint starts
    hand_gravcomp: float  # body gravity compensation of the hands (0-1)


@dataclass(frozen=True)
class CollisionSettings:
    """`sim.collision`: contact pairs beyond hand-object."""

    hand_self: bool
    hand_hand: bool


@dataclass(frozen=True)
class WarpSettings:
    """`sim.warp`: MuJoCo Warp's buffers per world and its compile workers."""

    nconmax: int
    njmax: int | None  # None: sized from the model
    compile_workers: int | str  # a count, or auto


@dataclass(frozen=True)
class SimSettings:
    """`sim`."""

    name: str
    backend: str  # auto | cpu | warp
    timestep: float  # s
    substeps: int  # physics steps per control step
    integrator: str
    solver: str
    cone: str
    iterations: int
    ls_iterations: int
    scene: SceneSettings
    collision: CollisionSettings
    warp: WarpSettings

    @property
    def control_dt(self) -> float:
        """s, one control step."""
        return self.timestep * self.substeps


@dataclass(frozen=True)
class BenchSettings:
    """`bench`: python -m src.sim.bench."""

    num_envs: int
    steps: int  # control steps timed
    warmup: int
    profile: bool


@dataclass(frozen=True)
class PrebuildSettings:
    """`prebuild`: python -m src.sim.prebuild."""

    arch: int  # CUDA compute capability, e.g. 90
    sm_count: int
    format: str  # cubin | ptx
    cache: str | None
    threads: int
