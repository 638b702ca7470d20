"""The `sim` config node as typed settings (conf/sim/*.yaml holds the values; `src.settings.typed` builds
them): physics options shared by both backends, the scene around the hands, extra collision pairs and
MuJoCo Warp's per-world buffers; and the keys a hand yaml (conf/hand/<name>.yaml) may hold."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from src.artifacts import SIDES
from src.settings import SettingsError


@dataclass(frozen=True)
class SupportSettings:
    """`sim.scene.support`: the fixed box the object starts on."""

    enabled: bool
    xy: tuple[float, float]  # m, centre of the footprint
    top: float  # m, height of the top face
    size: tuple[float, float, float]  # m, full extents
    friction: float
    sizes: dict[str, tuple[float, float, float]]  # m, full extents for the objects named (instead of `size`)

    def size_for(self, obj: str | None) -> tuple[float, float, float]:
        return tuple(self.sizes.get(obj, self.size)) if obj else tuple(self.size)


@dataclass(frozen=True)
class SceneSettings:
    """`sim.scene`."""

    floor: bool
    support: SupportSettings
    object_pos: tuple[float, float, float]  # m, where the object's free joint starts
    hand_gravcomp: float  # body gravity compensation of the hands (0-1)
    hand_armature: float | None  # kg m^2 (or kg) on every hand DoF; None: the hand model's own
    hand_damping: float | None  # N m s / rad (or N s / m) on every hand DoF; None: the hand model's own


@dataclass(frozen=True)
class CollisionSettings:
    """`sim.collision`: contact pairs beyond hand-object."""

    hand_self: bool
    hand_hand: bool
    hand_world: bool  # the hands touch the floor and the support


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
    """`bench`: python -m src.sim.bench, and the training benchmark python -m src.rl.bench."""

    num_envs: int
    steps: int  # control steps timed
    warmup: int
    profile: bool
    epochs: int  # src.rl.bench: training epochs timed
    warmup_epochs: int  # src.rl.bench: epochs trained before those


@dataclass(frozen=True)
class PrebuildSettings:
    """`prebuild`: python -m src.sim.prebuild."""

    arch: int  # CUDA compute capability, e.g. 90
    sm_count: int
    format: str  # cubin | ptx
    cache: str | None
    threads: int


# the options that take one of a few names (checked before a stage starts: src.app.config.CHOICES)
BACKENDS = ("auto", "warp", "cpu")  # sim.backend: auto = warp when a CUDA device is visible, else cpu
CONTROLLERS = ("pd", "weld")  # env.virtual_controller.kind (src.sim.world)
# sim.integrator, sim.solver, sim.cone -> MuJoCo's enum names (src.sim.scene)
INTEGRATORS = {
    "euler": "mjINT_EULER",
    "implicit": "mjINT_IMPLICIT",
    "implicitfast": "mjINT_IMPLICITFAST",
    "rk4": "mjINT_RK4",
}
SOLVERS = {"newton": "mjSOL_NEWTON", "cg": "mjSOL_CG", "pgs": "mjSOL_PGS"}
CONES = {"pyramidal": "mjCONE_PYRAMIDAL", "elliptic": "mjCONE_ELLIPTIC"}

GROUPS = ("finger", "wrist_rot", "wrist_trans")  # a hand's actuator groups, each with its gains
# The keys a hand yaml may hold (conf/hand/<name>.yaml), nested nodes with theirs (None: a leaf, or a node
# checked by its own reader: a side's `mimic` by mimic_of, `build` by src.sim.assets.build.build_settings).
SIDE_KEYS: dict[str, Any] = {
    **dict.fromkeys(("mjcf", "urdf", "add_wrist", "wrist_link", "wrist_trans", "wrist_rot", "finger_joints")),
    **dict.fromkeys(("mimic", "tip_links", "keypoint_links", "collision_links")),
    "retarget": dict.fromkeys(("origin_link", "target_links", "human_idx")),
}
HAND_KEYS: dict[str, Any] = {
    "name": None,
    "source": dict.fromkeys(("root", "dir")),
    "gains": {g: dict.fromkeys(("kp", "kv", "force")) for g in GROUPS},
    "retarget": dict.fromkeys(("scaling", "low_pass_alpha")),
    "build": None,
    **dict.fromkeys(SIDES, SIDE_KEYS),
}


def check_keys(hand_cfg: Mapping, where: str = "hand") -> None:
    """Refuse a key that no reader of a hand yaml knows (a typo such as `hand.gain` or `+hand.foo=1`), by its
    dotted name and the file it would come from."""

    def walk(node: Any, schema: dict[str, Any], path: str) -> None:
        if not isinstance(node, Mapping):
            return
        for key, value in node.items():
            if key not in schema:
                raise SettingsError(
                    f"{path}.{key} is not a hand setting (conf/hand/{hand_cfg.get('name')}.yaml; expected one of "
                    f"{', '.join(schema)})"
                )
            if schema[key] is not None:
                walk(value, schema[key], f"{path}.{key}")

    walk(hand_cfg, HAND_KEYS, where)
