"""Entry-point plumbing shared by the stages: Hydra over conf/, one-line errors, the output path last.

A stage is a function `task(cfg) -> Path` wrapped by `stage_main`. The wrapper
- checks group options on the command line first, so an unknown hand, method, ... is one line that lists
  the valid names;
- logs to stderr, so that the last line of stdout is the path of what the stage wrote;
- turns the project's own errors into one line and a non-zero exit (2: bad input, 3: not built yet);
  inside a multirun it re-raises instead, so the sweeper can report the job and go on.
"""

from __future__ import annotations

import functools
import logging
import sys
from collections.abc import Callable
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig

from src.artifacts import ArtifactError
from src.data.clips import parse_clip
from src.settings import SettingsError

CONF_DIR = Path(__file__).resolve().parent.parent / "conf"
FILE_GROUPS = ("hand", "method", "sim", "rl", "eval", "logger")


class StageError(Exception):
    """Bad input or configuration: the message says what and where; exits with code 2."""


class NotBuiltError(StageError):
    """A stage or feature that a later issue builds; exits with code 3."""


def group_options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF_DIR / group).glob("*.yaml"))


def check_group_overrides(argv: list[str]) -> str | None:
    """Return a one-line error for the first unknown group option in `argv`, or None."""
    for arg in argv:
        key, eq, value = arg.partition("=")
        key = key.lstrip("+~")
        if not eq or "(" in value or "[" in value:
            continue
        for v in value.split(","):
            v = v.strip()
            if key in FILE_GROUPS:
                options = group_options(key)
                if v not in options:
                    return f"unknown {key} '{v}'; valid: {', '.join(options)}"
            elif key == "clip":
                try:
                    parse_clip(v)
                except ValueError as e:
                    return str(e)
    return None


def _in_multirun() -> bool:
    return HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN


def stage_main(
    name: str, description: str, positional: str | None = None, aliases: dict[str, str] | None = None
) -> Callable[[Callable[[DictConfig], object]], Callable[[], None]]:
    """Make `task` the Hydra main of stage `name`; its return value (a path) is printed last.

    `positional`: a config key that takes the first bare command-line argument, e.g. `eval.target` for
    `python -m src.eval.evaluate <run dir>`. `aliases`: short option names, e.g. {"steps": "bench.steps"}.
    """

    def deco(task: Callable[[DictConfig], object]) -> Callable[[], None]:
        @functools.wraps(task)
        def run(cfg: DictConfig) -> object:
            logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="[%(name)s] %(message)s", force=True)
            try:
                out = task(cfg)
            except (StageError, ArtifactError, SettingsError) as e:
                if _in_multirun():
                    raise
                code = 3 if isinstance(e, NotBuiltError) else 2
                print(f"{name}: {e}", file=sys.stderr)
                sys.exit(code)
            if out is not None:
                print(out, flush=True)
            return out

        hydra_main = hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="config")(run)

        def main() -> None:
            argv = sys.argv[1:]
            bare = [a for a in argv if "=" not in a and not a.startswith("-")]
            if positional and bare:
                argv = [a for a in argv if a != bare[0]] + [f"{positional}={bare[0]}"]
            for short, full in (aliases or {}).items():
                argv = [full + a[len(short) :] if a.startswith(short + "=") else a for a in argv]
            if "--help" in argv or "-h" in argv:
                print(f"{name}: {description}\n")
            else:
                err = check_group_overrides([a for a in argv if not a.startswith("-")])
                if err:
                    print(f"{name}: {err}", file=sys.stderr)
                    sys.exit(2)
            sys.argv = [sys.argv[0], *argv, f"hydra.job.name={name}"]
            hydra_main()

        return main

    return deco
