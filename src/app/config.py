"""The composed Hydra config as typed settings: the one place where config nodes become the typed objects
the library takes (`src.settings.typed`: unknown and missing keys are refused with the key's name).
`SECTIONS` lists every node that has a settings class; tests/test_config.py checks each config group option
against them."""

from __future__ import annotations

from typing import Any, TypeVar

from omegaconf import DictConfig, OmegaConf

from src.contact.pipeline import ContactSettings
from src.data.settings import DataSettings
from src.retarget.settings import RetargetSettings
from src.rl.env import RewardConfig
from src.rl.ppo import PPOConfig
from src.settings import typed
from src.sim.settings import SimSettings

T = TypeVar("T")

SECTIONS: dict[str, type] = {
    "data": DataSettings,
    "sim": SimSettings,
    "retarget": RetargetSettings,
    "contact": ContactSettings,
    "env.rewards": RewardConfig,
    "rl.ppo": PPOConfig,
}


def plain(node: Any) -> Any:
    """A config node as plain containers, interpolations resolved (anything else as it is)."""
    return OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else node


def section(cfg: DictConfig, key: str, cls: type[T] | None = None) -> T:
    """The node `key` of the composed config as its settings class (`SECTIONS[key]` unless given)."""
    return typed(cls or SECTIONS[key], plain(OmegaConf.select(cfg, key)), key)
