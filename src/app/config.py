"""The composed Hydra config as typed settings: the one place where config nodes become the typed objects
the library takes (`src.settings.typed`: unknown and missing keys are refused with the key's name).
`SECTIONS` lists every node that has a settings class; tests/test_config.py checks each config group option
against them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TypeVar

from omegaconf import DictConfig, OmegaConf

from src.contact.settings import ContactSettings
from src.data.settings import HINGE_LIMITS, OBJECT_MASSES, DataSettings
from src.eval.settings import EvalSettings
from src.retarget.settings import RetargetSettings
from src.rl.curriculum import make_curriculum
from src.rl.settings import (
    ACTION_MODES,
    ADVANTAGE_NORMS,
    BEST_BY,
    CAPTURE,
    CURRICULUM_TYPES,
    DISTANCE_LINKS,
    LOGGERS,
    WRIST_LIMITS,
    CsvLoggerSettings,
    EnvSettings,
    MethodSettings,
    RLSettings,
    WandbLoggerSettings,
)
from src.settings import SettingsError, plain, typed
from src.sim.settings import (
    BACKENDS,
    CONES,
    CONTROLLERS,
    INTEGRATORS,
    SOLVERS,
    BenchSettings,
    PrebuildSettings,
    SimSettings,
)
from src.sim.settings import check_keys as check_hand_keys

T = TypeVar("T")


@dataclass(frozen=True)
class PathSettings:
    """`paths`."""

    outputs: str
    cache: str  # stage artifacts and generated assets


@dataclass(frozen=True)
class RunSettings:
    """`run`: where a training run lives (src/rundir.py names it)."""

    tag: str
    variant: str
    overrides: tuple[str, ...]
    dir: str


SECTIONS: dict[str, type] = {
    "data": DataSettings,
    "sim": SimSettings,
    "retarget": RetargetSettings,
    "contact": ContactSettings,
    "env": EnvSettings,
    "method": MethodSettings,
    "rl": RLSettings,
    "eval": EvalSettings,
    "bench": BenchSettings,
    "prebuild": PrebuildSettings,
    "paths": PathSettings,
    "run": RunSettings,
}
# the top level: the sections, the groups typed by their own code (a hand yaml by src.sim.handmodel, a clip
# string by src.data.clips, the logger by src.rl.logger) and three values
TOP_LEVEL = (*SECTIONS, "hand", "clip", "logger", "seed", "dry_run", "device")

# the options that take one of a few names, with the names (defined by the stages that read them): a value
# that is none of them fails before a stage starts (src/config_checks.py), not when its stage reaches it
CHOICES: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("data.object.masses", OBJECT_MASSES),
    ("data.object.hinge_limits", HINGE_LIMITS),
    ("sim.backend", BACKENDS),
    ("sim.integrator", tuple(INTEGRATORS)),
    ("sim.solver", tuple(SOLVERS)),
    ("sim.cone", tuple(CONES)),
    ("env.virtual_controller.kind", CONTROLLERS),
    ("env.actions.mode", ACTION_MODES),
    ("env.actions.wrist_limits", WRIST_LIMITS),
    ("env.observations.distance_links", DISTANCE_LINKS),
    ("method.curriculum.type", CURRICULUM_TYPES),
    ("rl.best_by", BEST_BY),
    ("rl.capture", CAPTURE),
    ("rl.ppo.advantage_norm", ADVANTAGE_NORMS),
)


def section(cfg: DictConfig, key: str, cls: type[T] | None = None) -> T:
    """The node `key` of the composed config as its settings class (`SECTIONS[key]` unless given)."""
    return typed(cls or SECTIONS[key], plain(OmegaConf.select(cfg, key)), key)


def validate(cfg: DictConfig, own: tuple[str, ...] = ()) -> None:
    """Type every section of a composed config once, as each stage starts: a key that no settings class
    has (`+rl.foo=1` included) or one that is missing fails here, by name, before anything is built (the
    method's curriculum is typed by `src.rl.curriculum.make_curriculum` as training starts). `own`:
    top-level nodes a stage adds for its own options (e.g. `add` of python -m src.sim.hands add). The hand
    yaml's keys are checked against the ones its readers know (src.sim.settings.check_keys)."""
    unknown = sorted(set(cfg) - set(TOP_LEVEL) - set(own))
    if unknown:
        raise SettingsError(f"{unknown[0]} is not a setting (expected one of {', '.join(sorted({*TOP_LEVEL, *own}))})")
    for key in SECTIONS:
        section(cfg, key)
    logger_settings(cfg)
    if OmegaConf.select(cfg, "method.curriculum") is not None:  # typed as training will (a typo'd key fails now)
        make_curriculum(plain(cfg.method.curriculum), int(cfg.rl.max_epochs), 100)
    hand = plain(cfg.get("hand"))
    if isinstance(hand, dict):
        check_hand_keys(hand)


def logger_settings(cfg: DictConfig) -> CsvLoggerSettings | WandbLoggerSettings:
    """The `logger` group typed by its name (csv or wandb)."""
    node = plain(cfg.get("logger"))
    name = node.get("name") if isinstance(node, dict) else None
    if name not in LOGGERS:
        raise SettingsError(f"logger.name: expected one of {', '.join(LOGGERS)}, got {name!r}")
    return typed(LOGGERS[name], node, "logger")


LEGACY_METHOD_ENV_KEYS = ("actions", "rewards", "terminations", "virtual_controller")


# what a run trained with before these were settings (2026-12-25): TorchRL's loss, an eager rollout; the wrist
# clamped to its joints' range, fingertip distances only, the hand models' own joint dynamics, hands touching
# only the object (and themselves), one support size, object masses from density, the clip's hinge range
LEGACY = {
    "rl.ppo.shuffle": True,
    "rl.ppo.advantage_norm": "minibatch",
    "rl.capture": "off",
    "env.actions.wrist_limits": "joint",
    "env.observations.distance_links": "tips",
    "sim.scene.hand_armature": None,
    "sim.scene.hand_damping": None,
    "sim.scene.support.sizes": {},
    "sim.collision.hand_world": False,
    "data.object.masses": "density",
    "data.object.hinge_limits": "clip",
}
_ABSENT = object()


def upgrade_run_config(cfg: DictConfig) -> DictConfig:
    """A run's saved config.yaml as the current layout reads it.
    - Runs written before method presets set `env.*` themselves (before 2026-12-23) kept a method's own
      actions, rewards, terminations and virtual controller under `method`, merged into `env` when the
      environment was built: merge them now.
    - Runs written before the settings of `LEGACY` (before 2026-12-25) trained as those values say (e.g.
      shuffled minibatches, eager steps, the hands' own joint dynamics): say so where the key is absent."""
    own = {k: cfg.method[k] for k in LEGACY_METHOD_ENV_KEYS if k in cfg.method}

    def absent(key: str) -> bool:  # from a node the run has (a stage's config may hold some sections only)
        return (
            OmegaConf.select(cfg, key.rsplit(".", 1)[0]) is not None
            and OmegaConf.select(cfg, key, default=_ABSENT) is _ABSENT
        )

    missing = {k: v for k, v in LEGACY.items() if absent(k)}
    if not own and "name" in cfg.env and not missing:
        return cfg
    cfg = cfg.copy()
    if own or "name" not in cfg.env:
        for k in own:
            del cfg.method[k]
        cfg.env = OmegaConf.merge({"name": "default"}, cfg.env, own)
    for key, value in missing.items():
        OmegaConf.update(cfg, key, value, force_add=True)
    return cfg
