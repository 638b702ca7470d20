"""Run-directory names from the command line: every override that can change the trained policy and is not
already part of the path names the directory, so any Hydra sweep gets one directory per job.

A run lives in `<paths.outputs>/runs/<rl>/<hand>/<clip>/<method>/seed<seed><run.tag><run.variant>`.
`run.variant` is made here from the overrides, sorted by key, each `<key>_<value>` after a `-`:

    rl.ppo.lr=1e-3                  ->  seed0-rl.ppo.lr_0.001
    rl.ppo.lr=1e-3 sim=cpu          ->  seed0-rl.ppo.lr_0.001-sim_cpu
    "rl.ppo.hidden=[64,64]"         ->  seed0-h6f1c0a9b2e   (not a plain value: a hash; overrides.yaml says)

Numbers are written as Python reads them (`1e-3` and `0.001` name one directory). A value that is not a
plain word or number, or a name longer than `MAX_READABLE` characters, becomes `-h<10 hex digits>`; the run
directory's `overrides.yaml` (and `config.yaml`'s `run.overrides`) list what it stands for.

Keys that cannot change the trained policy do not split directories (`UNNAMED_KEYS`): where files live,
logging, evaluation, other stages' settings, the torch device. The keys of the path itself (`hand`, `clip`,
`method`, `seed`, `rl` as a group, `run.*`) are already in it. Giving `run.variant=...` yourself (or
`run.dir=...`) replaces the automatic name.
"""

from __future__ import annotations

import hashlib
import re
from collections.abc import Iterable
from typing import Any

# Keys (and the trees under them) that never change the trained policy; a run may also resume with other
# values of them (src/rl/checkpoint.py RESUMABLE_KEYS includes these).
UNNAMED_KEYS = (
    "dry_run",
    "device",
    "paths",
    "data.root",  # where the demonstrations are read from; the clip (in the path) says which
    "data.mano_dir",
    "data.processed_dir",
    "logger",
    "eval",
    "bench",
    "prebuild",
    "rl.checkpoint_every",
    "rl.profile",
    "rl.capture",
    "rl.max_minutes",  # a wall-clock safety net: a later call with more minutes continues the same run
    "rl.unstable_fraction",
    "rl.unstable_epochs",
    "hydra",
)
PATH_KEYS = ("hand", "clip", "method", "seed", "rl", "run")  # `rl` only as the group choice (rl=smoke)
MAX_READABLE = 120
DELETED = ("deleted",)  # the value of a `~key` override (never a plain word: it names the run by hash)
_PLAIN = re.compile(r"^[A-Za-z0-9_.+-]+$")


def _under(key: str, roots: Iterable[str]) -> bool:
    return any(key == r or key.startswith(r + ".") or key.startswith(r + "/") for r in roots)


def names_the_run(key: str) -> bool:
    """Whether an override of `key` (dotted, or a group like `hydra/launcher`) belongs in the run's name."""
    if _under(key, UNNAMED_KEYS):
        return False
    if key in PATH_KEYS or key.startswith("run."):
        return False
    return True


def _word(value: Any) -> str | None:
    """The value as it appears in a directory name, or None when it is not a plain word or number."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, str) and _PLAIN.match(value) and "${" not in value:
        return value
    return None


def parse(overrides: Iterable[str]) -> list[tuple[str, Any, str]]:
    """(key, value, the override as written) per override; Hydra's grammar (+key, ~key, quoting, lists)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    out = []
    for o in OverridesParser.create().parse_overrides(list(overrides)):
        value = DELETED if o.is_delete() else o.value()
        out.append((o.key_or_group, value, o.input_line or f"{o.key_or_group}={value}"))
    return out


def naming_overrides(overrides: Iterable[str]) -> list[tuple[str, Any, str]]:
    """The overrides that name the run: the last one per key, sorted by key."""
    last: dict[str, tuple[str, Any, str]] = {}
    for key, value, text in parse(overrides):
        if names_the_run(key):
            last[key] = (key, value, text)
    return [last[k] for k in sorted(last)]


def variant(overrides: Iterable[str]) -> str:
    """The `run.variant` suffix for these command-line overrides ('' when none names the run)."""
    named = naming_overrides(overrides)
    if not named:
        return ""
    words = [_word(v) for _, v, _ in named]
    readable = "".join(f"-{k}_{w}" for (k, _, _), w in zip(named, words, strict=True))
    if all(w is not None for w in words) and len(readable) <= MAX_READABLE:
        return readable
    digest = hashlib.sha1("\n".join(f"{k}={v!r}" for k, v, _ in named).encode()).hexdigest()[:10]
    return f"-h{digest}"


def name_run(cfg: Any, overrides: Iterable[str]) -> None:
    """Fill `cfg.run.variant` and `cfg.run.overrides` from the overrides of this command (in place).

    Nothing changes when the command sets `run.variant` itself or the config has no `run` node."""
    overrides = list(overrides)
    if "run" not in cfg or any(k == "run.variant" for k, _, _ in parse(overrides)):
        return
    cfg.run.variant = variant(overrides)
    cfg.run.overrides = [text for _, _, text in naming_overrides(overrides)]
