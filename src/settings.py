"""Typed settings from the composed config.

`typed(cls, values, where)` builds a (frozen) dataclass from a plain mapping, a config node turned into
containers by the entry module. A field whose type is itself a dataclass is built from the nested mapping
the same way, so a settings class mirrors its YAML node key for key. An unknown or missing key is refused
with one line naming it (`where` is the node's dotted path, e.g. `sim.scene.support`), and so is a value
that is not of its field's annotated type: `bool` takes only true or false (Hydra's and YAML's booleans, so
`no`, `off` or `1` are refused, not read as true), `int` an integer, `float` a number, `str` a string,
`tuple[X, ...]` and `tuple[X, Y]` lists of those, `dict[str, X]` mappings, `X | None` null too. Lists
become tuples (values are not converted otherwise: provenance keys hash them as the config gives them). The
values live once, in `conf/`; settings classes hold no defaults of their own.
"""

from __future__ import annotations

import dataclasses
import functools
import types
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


def _describe(annotation: Any) -> str:
    """What a value of `annotation` is, in the words of an error message."""
    if annotation is bool:
        return "true or false"
    if annotation is int:
        return "an integer"
    if annotation is float:
        return "a number"
    if annotation is str:
        return "a string"
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin in (typing.Union, types.UnionType):
        return " or ".join("null" if a is type(None) else _describe(a) for a in args)
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return f"a list of {_plural(args[0])}"
        return f"a list of {len(args)} {_plural(args[0])}" if len(set(args)) == 1 else f"a list ({len(args)} items)"
    if origin is dict:
        return f"a mapping of {_plural(args[1])}" if args and args[1] is not Any else "a mapping"
    return getattr(annotation, "__name__", str(annotation))


def _plural(annotation: Any) -> str:
    words = {bool: "true/false values", int: "integers", float: "numbers", str: "strings"}
    return words.get(annotation, _describe(annotation))


def _fits(v: Any, annotation: Any) -> bool:
    """Whether config value `v` (plain containers) is of the annotated type."""
    if annotation is Any:
        return True
    if annotation is bool:
        return isinstance(v, bool)
    if annotation is int:
        return isinstance(v, int) and not isinstance(v, bool)
    if annotation is float:
        return isinstance(v, int | float) and not isinstance(v, bool)
    if annotation is str:
        return isinstance(v, str)
    if annotation is type(None):
        return v is None
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin in (typing.Union, types.UnionType):
        return any(_fits(v, a) for a in args)
    if origin is tuple:
        if not isinstance(v, list | tuple):
            return False
        if len(args) == 2 and args[1] is Ellipsis:
            return all(_fits(x, args[0]) for x in v)
        return len(v) == len(args) and all(_fits(x, a) for x, a in zip(v, args, strict=True))
    if origin is dict:
        return isinstance(v, dict) and all(_fits(k, args[0]) and _fits(x, args[1]) for k, x in v.items())
    return True  # an annotation these rules do not cover is the reader's to check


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
            if not _fits(v, hints[k]):
                raise SettingsError(f"{where}.{k}: expected {_describe(hints[k])}, got {v!r}")
            out[k] = _value(v)
        elif v is None and not optional:
            raise SettingsError(f"{where}.{k} must be a mapping of settings, got null")
        else:
            out[k] = None if v is None else typed(sub, v, f"{where}.{k}")
    return cls(**out)
