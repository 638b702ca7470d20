"""The `data` config node as typed settings (conf/config.yaml holds the values): where demonstrations come
from, how they are played back, and the physics and sampling of the object models built from them."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class CoacdParams:
    """`data.coacd` (conf/config.yaml holds the values): CoACD settings, chosen to finish in seconds on 2 cores."""

    threshold: float
    max_convex_hull: int
    max_ch_vertex: int
    preprocess_mode: str
    preprocess_resolution: int
    resolution: int
    mcts_nodes: int
    mcts_iterations: int
    mcts_max_depth: int
    seed: int
    timeout_s: float

    def run_kwargs(self) -> dict[str, Any]:
        kw = dataclasses.asdict(self)
        kw.pop("timeout_s")
        return {**kw, "decimate": True}


OBJECT_MASSES = ("source", "density")  # data.object.masses (src/data/objects.py)
HINGE_LIMITS = ("source", "clip")  # data.object.hinge_limits (src/data/pipeline.py)


@dataclass(frozen=True)
class ObjectPhysics:
    """`data.object`: physics of a generated object model."""

    density: float  # kg/m^3
    min_part_mass: float  # kg
    friction: float
    hinge_damping: float  # N m s / rad
    hinge_armature: float  # kg m^2
    masses: str  # source: the source's own masses and inertias where it has them | density: from `density`
    hinge_limits: str  # source: the source's own hinge range where it has one | clip: the clip's +- margin


@dataclass(frozen=True)
class ObjectParams:
    """What a generated object model depends on besides its meshes (from conf `data`)."""

    physics: ObjectPhysics
    coacd: CoacdParams
    surface_points: int  # P per part
    seed: int  # of the surface point sampling


@dataclass(frozen=True)
class SyntheticSettings:
    """`data.synthetic`: the built-in demonstrations (docs/data.md)."""

    hand_scale: float
    clearance: float  # m
    pregrasp: float  # m
    lift: tuple[float, float]  # m
    rotate_deg: tuple[float, float]
    tilt_deg: tuple[float, float]
    lid_deg: tuple[float, float]


@dataclass(frozen=True)
class DataSettings:
    """`data`."""

    format: str  # auto | synthetic | arctic_raw | arctic_processed | dexmachina
    root: str | None
    mano_dir: str | None
    processed_dir: str | None
    playback: str  # demo | realtime
    seed: int
    surface_points: int  # P per part
    hinge_margin: float  # rad
    object: ObjectPhysics
    coacd: CoacdParams
    synthetic: SyntheticSettings

    @property
    def object_params(self) -> ObjectParams:
        """What a generated object model depends on besides its meshes."""
        return ObjectParams(self.object, self.coacd, self.surface_points, self.seed)
