"""Typed settings from the composed config.

`typed(cls, values, where)` builds a (frozen) dataclass from a plain mapping, a config node turned into
containers by the entry module. A field whose type is itself a dataclass is built from the nested mapping
the same way, so a settings class mirrors its YAML node key for key. An unknown or missing key is refused
with one line naming it (`where` is the node's dotted path, e.g. `sim.scene.support`); lists become
tuples (values are not converted otherwise: provenance keys hash them as the config gives them). The values
live once, in `conf/`; settings classes hold no defaults of their own.
"""

from __future__ import annotations

import dataclasses
import functools
import typing
from typing import Any, TypeVar

from omegaconf import OmegaConf

T = TypeVar("T")


class SettingsError(ValueError):
    """A config node does not match its settings class; the message names the key."""


@functools.cache
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _nested(annotation: Any) -> tuple[type | None, bool]:
    """(the dataclass a field holds, whether it may be None): `X` -> (X, False), `X | None` -> (X, True)."""
    if dataclasses.is_dataclass(annotation):
        return annotation, False
    args = typing.get_args(annotation)
    classes = [a for a in args if a is not type(None)]
    if len(classes) == 1 and dataclasses.is_dataclass(classes[0]) and type(None) in args:
        return classes[0], True
    return None, False


def plain(node: Any) -> Any:
    """A config node as plain containers, interpolations resolved (anything else, a YAML mapping read as
    dicts and lists included, as it is)."""
    return OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else node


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
        sub, optional = _nested(hints[k])
        if sub is None:
            out[k] = _value(v)
        elif v is None and not optional:
            raise SettingsError(f"{where}.{k} must be a mapping of settings, got null")
        else:
            out[k] = None if v is None else typed(sub, v, f"{where}.{k}")
    return cls(**out)
