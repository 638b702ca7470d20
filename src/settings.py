"""Typed settings from the composed config.

`typed(cls, values, where)` builds a (frozen) dataclass from a plain mapping, a config node turned into
containers by the entry module. A field whose type is itself a dataclass is built from the nested mapping
the same way, so a settings class mirrors its YAML node key for key. An unknown or missing key is refused
with one line naming it (`where` is the node's dotted path, e.g. `sim.scene.support`); lists become
tuples. The values live once, in `conf/`; settings classes hold no defaults of their own.
"""

from __future__ import annotations

import dataclasses
import functools
import typing
from typing import Any, TypeVar

T = TypeVar("T")


class SettingsError(ValueError):
    """A config node does not match its settings class; the message names the key."""


@functools.cache
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _nested(annotation: Any) -> type | None:
    """The dataclass a field holds (`X` or `X | None`), else None."""
    if dataclasses.is_dataclass(annotation):
        return annotation
    args = [a for a in typing.get_args(annotation) if a is not type(None)]
    if len(args) == 1 and dataclasses.is_dataclass(args[0]) and type(None) in typing.get_args(annotation):
        return args[0]
    return None


def _value(v: Any) -> Any:
    return tuple(_value(x) for x in v) if isinstance(v, list | tuple) else v


def typed(cls: type[T], values: dict[str, Any], where: str) -> T:
    """`cls(**values)`, nested dataclasses built from nested mappings, lists turned into tuples."""
    if not isinstance(values, dict):
        raise SettingsError(f"{where} must be a mapping of settings, got {type(values).__name__}")
    fields = [f for f in dataclasses.fields(cls) if f.init]
    names = {f.name for f in fields}
    unknown = sorted(set(values) - names)
    if unknown:
        raise SettingsError(f"{where}.{unknown[0]} is not a setting (expected one of {', '.join(sorted(names))})")
    required = {f.name for f in fields if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING}
    missing = sorted(required - set(values))
    if missing:
        raise SettingsError(f"{where}.{missing[0]} is missing")
    hints = _hints(cls)
    out = {}
    for k, v in values.items():
        sub = _nested(hints[k])
        out[k] = typed(sub, v, f"{where}.{k}") if sub is not None and v is not None else _value(v)
    return cls(**out)


def plain(settings: Any) -> dict[str, Any]:
    """A settings object as nested dicts and lists again (for provenance keys and saved configs)."""
    return dataclasses.asdict(settings)
