"""Checks of config values before a stage starts: one line naming the key and what was expected (exit 2).

`RULES` pairs a key pattern with a kind of value. A pattern is dotted; a component may hold `*` (any key of
a mapping, any item of a list) or be a glob such as `*_beta`. Keys that a config does not have are skipped,
so a rule for one method's settings costs nothing for the others. `choices` pairs a pattern the same way
with the names an option may take (src.app.config.CHOICES: the names live with the stages that read them).
"""

from __future__ import annotations

import fnmatch
import math
from collections.abc import Callable, Iterator
from typing import Any

from omegaconf import DictConfig, ListConfig, OmegaConf


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _is_real(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


KINDS: dict[str, tuple[str, Callable[[Any], bool]]] = {
    "int": ("an integer", _is_int),
    "positive int": ("a positive integer", lambda v: _is_int(v) and v > 0),
    "non-negative int": ("an integer >= 0", lambda v: _is_int(v) and v >= 0),
    "positive": ("a positive finite number", lambda v: _is_real(v) and v > 0),
    "non-negative": ("a finite number >= 0", lambda v: _is_real(v) and v >= 0),
    "finite": ("a finite number", _is_real),
    "fraction": ("a number in [0, 1]", lambda v: _is_real(v) and 0 <= v <= 1),
    # above 0.05 s no hand model here is stable (the reference steps at 0.01 s)
    # a controller gain past 1e6 (N/m, N s/m, N) makes every world unstable at the reference's timestep
    "gain": ("a positive finite number up to 1e6", lambda v: _is_real(v) and 0 < v <= 1e6),
    "epochs": ("a positive integer or 'auto'", lambda v: v == "auto" or (_is_int(v) and v > 0)),
    "timestep": ("a number in (0, 0.05] seconds", lambda v: _is_real(v) and 0 < v <= 0.05),
}

RULES: tuple[tuple[str, str], ...] = (
    ("seed", "int"),
    ("sim.timestep", "timestep"),
    ("sim.substeps", "positive int"),
    ("sim.warp.nconmax", "positive int"),
    ("rl.num_envs", "positive int"),
    ("rl.horizon", "positive int"),
    ("rl.max_epochs", "positive int"),
    ("rl.max_minutes", "positive"),
    ("rl.eval_every", "non-negative int"),
    ("rl.checkpoint_every", "positive int"),
    ("rl.ppo.hidden.*", "positive int"),
    ("rl.ppo.lr", "positive"),
    ("rl.ppo.epochs", "epochs"),
    ("rl.ppo.minibatches", "positive int"),
    ("logger.print_every", "positive int"),
    ("retarget.replay.wrist_gain_scale", "positive"),
    ("hand.gains.*.kp", "gain"),
    ("hand.gains.*.kv", "non-negative"),
    ("hand.gains.*.force", "positive"),
    ("rl.ppo.gamma", "fraction"),
    ("rl.ppo.lmbda", "fraction"),
    ("rl.ppo.clip", "positive"),
    ("rl.ppo.kl_target", "positive"),
    ("rl.ppo.max_grad_norm", "positive"),
    ("*.rewards.weights.*", "finite"),
    ("*.rewards.task_betas.*", "finite"),
    ("*.rewards.*_beta", "finite"),
    ("*.rewards.contact_dmax", "finite"),
    ("*.rewards.force_threshold", "finite"),
    ("method.curriculum.kp_init", "gain"),
    ("method.curriculum.kv_init", "gain"),
    ("method.curriculum.force_init", "gain"),
    ("method.curriculum.decay.*", "fraction"),
    ("method.curriculum.lower.*", "fraction"),
    ("method.curriculum.thresholds.*", "finite"),
    ("eval.episodes", "positive int"),
    ("eval.tau_max", "positive"),
    ("eval.thresholds", "positive int"),
    ("data.surface_points", "positive int"),
    ("bench.num_envs", "positive int"),
    ("bench.steps", "positive int"),
    ("bench.epochs", "positive int"),
    ("bench.warmup_epochs", "positive int"),
    ("contact.max_points", "positive int"),
)


class ConfigValueError(ValueError):
    """A config value of the wrong kind; the message is the one line to print."""


def _children(node: Any) -> Iterator[tuple[str, Any]]:
    if isinstance(node, DictConfig):
        for k in node.keys():
            yield str(k), node[k]  # indexing resolves interpolations
    elif isinstance(node, ListConfig):
        for i in range(len(node)):
            yield str(i), node[i]


def matches(cfg: DictConfig, pattern: str) -> Iterator[tuple[str, Any]]:
    """(dotted key, resolved value) of every config entry matching `pattern`."""

    def walk(node: Any, parts: list[str], prefix: str) -> Iterator[tuple[str, Any]]:
        if not parts:
            yield prefix, OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else node
            return
        for key, child in _children(node):
            if fnmatch.fnmatchcase(key, parts[0]):
                yield from walk(child, parts[1:], f"{prefix}.{key}" if prefix else key)

    yield from walk(cfg, pattern.split("."), "")


def check(
    cfg: DictConfig,
    rules: tuple[tuple[str, str], ...] = RULES,
    choices: tuple[tuple[str, tuple[str, ...]], ...] = (),
) -> None:
    """Raise `ConfigValueError` for the first value that breaks a rule or is none of its option's names."""
    for pattern, kind in rules:
        what, ok = KINDS[kind]
        for key, value in matches(cfg, pattern):
            if not ok(value):
                raise ConfigValueError(f"{key}: expected {what}, got {value!r}")
    for pattern, names in choices:
        for key, value in matches(cfg, pattern):
            if not isinstance(value, str) or value not in names:
                raise ConfigValueError(f"{key}: expected one of {', '.join(names)}, got {value!r}")
