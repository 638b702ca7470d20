"""Typed settings from the composed config: `typed(cls, values, where)` builds a frozen dataclass from a plain
mapping (a config node as containers) and refuses an unknown or missing key with one line naming it."""

from __future__ import annotations

import dataclasses
from typing import Any, TypeVar

T = TypeVar("T")


class SettingsError(ValueError):
    """A config node does not match its settings class; the message names the key."""


def typed(cls: type[T], values: dict[str, Any], where: str) -> T:
    """`cls(**values)`, lists turned into tuples; `where` is the node's dotted path, e.g. `rl.ppo`."""
    fields = [f for f in dataclasses.fields(cls) if f.init]
    names = {f.name for f in fields}
    unknown = sorted(set(values) - names)
    if unknown:
        raise SettingsError(f"{where}.{unknown[0]} is not a setting (expected one of {', '.join(sorted(names))})")
    required = {f.name for f in fields if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING}
    missing = sorted(required - set(values))
    if missing:
        raise SettingsError(f"{where}.{missing[0]} is missing")
    return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in values.items()})
