"""The composed Hydra config as typed settings: the one place where config nodes become the typed objects
the library takes (`src.settings.typed`: unknown and missing keys are refused with the key's name).
`SECTIONS` lists every node that has a settings class; tests/test_config.py checks each config group option
against them."""

from __future__ import annotations

from typing import Any, TypeVar

from omegaconf import DictConfig, OmegaConf

from src.contact.pipeline import ContactSettings
from src.data.settings import DataSettings
from src.eval.settings import EvalSettings
from src.retarget.settings import RetargetSettings
from src.rl.curriculum import make_curriculum
from src.rl.settings import EnvSettings, MethodSettings, RLSettings
from src.settings import typed
from src.sim.settings import SimSettings

T = TypeVar("T")

SECTIONS: dict[str, type] = {
    "data": DataSettings,
    "sim": SimSettings,
    "retarget": RetargetSettings,
    "contact": ContactSettings,
    "env": EnvSettings,
    "method": MethodSettings,
    "rl": RLSettings,
    "eval": EvalSettings,
}


def plain(node: Any) -> Any:
    """A config node as plain containers, interpolations resolved (anything else as it is)."""
    return OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else node


def section(cfg: DictConfig, key: str, cls: type[T] | None = None) -> T:
    """The node `key` of the composed config as its settings class (`SECTIONS[key]` unless given)."""
    return typed(cls or SECTIONS[key], plain(OmegaConf.select(cfg, key)), key)


def validate(cfg: DictConfig) -> None:
    """Type every section of a composed config once, as each stage starts: a key that no settings class
    has (`+rl.foo=1` included) or one that is missing fails here, by name, before anything is built."""
    for key in SECTIONS:
        section(cfg, key)
    make_curriculum(section(cfg, "method").curriculum, section(cfg, "rl").max_epochs, 1)


LEGACY_METHOD_ENV_KEYS = ("actions", "rewards", "terminations", "virtual_controller")


def upgrade_run_config(cfg: DictConfig) -> DictConfig:
    """A run's saved config.yaml as the current layout reads it. Runs written before method presets set
    `env.*` themselves (before 2026-12-23) kept a method's own actions, rewards, terminations and virtual
    controller under `method`, merged into `env` when the environment was built: merge them now."""
    own = {k: cfg.method[k] for k in LEGACY_METHOD_ENV_KEYS if k in cfg.method}
    if not own and "name" in cfg.env:
        return cfg
    cfg = cfg.copy()
    for k in own:
        del cfg.method[k]
    cfg.env = OmegaConf.merge({"name": "default"}, cfg.env, own)
    return cfg
