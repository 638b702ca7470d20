"""The `data` config node as typed settings (conf/config.yaml holds the values): where demonstrations come
from, how they are played back, and the physics and sampling of the object models built from them."""

from __future__ import annotations

from dataclasses import dataclass

from src.data.objects import CoacdParams, ObjectParams, ObjectPhysics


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
