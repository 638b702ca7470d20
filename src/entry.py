"""Entry-point plumbing shared by the stages: Hydra over conf/, one-line errors, the output path last.

A stage is a function `task(cfg) -> Path` wrapped by `stage_main`. The wrapper
- answers `--help` itself: usage, positional arguments, the stage's main settings with their current
  values, an example, and how to print the whole config (`STAGES` holds the per-stage part);
- checks group options on the command line first, so an unknown hand, method, ... is one line that lists
  the valid names; an unknown key or an override Hydra cannot parse is one line too (exit 2);
- names the run directory after the command's overrides (src/rundir.py) and checks config values
  (src/config_checks.py) before the task starts;
- logs to stderr, so that the last line of stdout is the path of what the stage wrote;
- turns the project's own errors into one line and a non-zero exit (2: bad input, 3: not built yet,
  130/143: stopped by SIGINT/SIGTERM); inside a multirun it re-raises instead, so the sweeper can report
  the job and go on (a stop signal ends the whole sweep).
"""

from __future__ import annotations

import contextlib
import errno
import functools
import logging
import os
import signal
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.errors import ConfigCompositionException, MissingConfigException, OverrideParseException
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from src.app.config import CHOICES, LEGACY_METHOD_ENV_KEYS, validate
from src.artifacts import ArtifactError
from src.config_checks import ConfigValueError, check
from src.data.clips import parse_clip
from src.errors import StageError
from src.rundir import name_run
from src.settings import SettingsError

CONF_DIR = Path(__file__).resolve().parent.parent / "conf"
FILE_GROUPS = ("hand", "env", "method", "sim", "rl", "eval", "logger")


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


def compose(overrides: list[str]) -> DictConfig:
    """conf/config.yaml with `overrides` through Hydra's compose API, the run named as `stage_main` names it."""
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir

    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = hydra_compose(config_name="config", overrides=list(overrides))
    name_run(cfg, overrides)
    return cfg


# ------------------------------------------------------------------------------------------------ --help
@dataclass(frozen=True)
class StageHelp:
    """The per-stage part of `--help`: module, positional arguments, main settings, an example."""

    module: str
    settings: tuple[tuple[str, str], ...]  # (key, what it does); the current value is shown
    example: str
    positional: tuple[tuple[str, str], ...] = ()  # (name, what it is)
    options: tuple[tuple[str, str], ...] = ()  # the stage's own key=value arguments, outside the config
    hydra: bool = True  # a Hydra main (-m sweeps, --cfg job); False: a plain command over the same config


_HAND = ("hand", "robot hand (both sides)")
_CLIP = ("clip", "<obj>-<start>-<end>[-sXX][-uYY]: object and frames of the demonstration")
_RUN = ("<run dir or checkpoint>", "sets eval.target; default: the run of this command's settings (run.dir)")
STAGES: dict[str, StageHelp] = {
    "prepare": StageHelp(
        "src.data.prepare",
        (
            _CLIP,
            ("data.format", "auto | synthetic | arctic_raw | arctic_processed | dexmachina"),
            ("data.root", "folder of ARCTIC or DexMachina data (not used for the synthetic objects)"),
            ("data.playback", "demo: one frame per control step | realtime: resampled"),
            ("paths.cache", "where artifacts are cached"),
        ),
        "python -m src.data.prepare clip=booklet-0-300",
    ),
    "show": StageHelp(
        "src.data.show",
        (
            _CLIP,
            ("data.format", "source format"),
            ("data.root", "source folder"),
            ("paths.outputs", "PNG goes to <outputs>/figures"),
        ),
        "python -m src.data.show clip=lidbox-0-300",
    ),
    "retarget": StageHelp(
        "src.retarget",
        (
            _HAND,
            _CLIP,
            ("retarget.iterations", "Levenberg-Marquardt steps at most"),
            ("retarget.device", "torch device of the optimisation"),
            ("retarget.replay.steps", "physics steps per frame of the object-aware replay"),
        ),
        "python -m src.retarget hand=schunk clip=lidbox-0-100",
    ),
    "retarget-show": StageHelp(
        "src.retarget.show",
        (_HAND, _CLIP, ("paths.outputs", "PNG goes to <outputs>/show unless out=...")),
        "python -m src.retarget.show hand=inspire clip=lidbox-0-100 frames=0,50,99",
        options=(("frames=a,b,c", "frames to draw (default 0,40,80)"), ("out=<png>", "where the picture goes")),
        hydra=False,
    ),
    "retarget-bench": StageHelp(
        "src.retarget.bench",
        (_HAND, _CLIP, ("retarget.device", "torch device of ours"), ("sim.backend", "backend of the replay")),
        "python -m src.retarget.bench hand=allegro clip=lidbox-0-300 dex=false",
        options=(
            ("repeats=<n>", "timed runs of ours (default 3)"),
            ("replay=true|false", "also time the replay"),
            ("dex=true|false", "also run dex-retargeting (pip install -e '.[bench]')"),
        ),
        hydra=False,
    ),
    "contact": StageHelp(
        "src.contact",
        (
            _HAND,
            _CLIP,
            ("contact.gamma", "m: object points this close to the human hand are in contact"),
            ("contact.max_points", "contact points kept per frame and hand"),
            ("paths.cache", "where artifacts are cached"),
        ),
        "python -m src.contact hand=inspire clip=booklet-0-300",
    ),
    "train": StageHelp(
        "src.rl.train",
        (
            _HAND,
            _CLIP,
            ("method", "ours (virtual-controller curriculum) or a baseline"),
            ("rl.num_envs", "parallel worlds"),
            ("rl.max_epochs", "the budget: epochs of rl.horizon steps of every world"),
        ),
        "python -m src.rl.train hand=schunk method=objdex seed=1       # sweep: -m method=ours,objdex seed=0-4",
    ),
    "evaluate": StageHelp(
        "src.eval.evaluate",
        (
            ("eval.target", "run directory or checkpoint"),
            ("eval.checkpoint", "best | last, for a run directory"),
            ("eval.episodes", "deterministic rollouts"),
            ("eval.tau_max", "m, upper end of the ADD thresholds"),
            ("device", "torch device"),
        ),
        "python -m src.eval.evaluate outputs/runs/smoke/allegro/lidbox-0-100/ours/seed0 eval.checkpoint=last",
        positional=(_RUN,),
    ),
    "render": StageHelp(
        "src.eval.render",
        (
            ("eval.target", "run directory or checkpoint"),
            ("eval.checkpoint", "best | last"),
            ("device", "torch device"),
        ),
        "python -m src.eval.render outputs/runs/smoke/allegro/lidbox-0-100/ours/seed0",
        positional=(_RUN,),
    ),
    "squeeze": StageHelp(
        "src.eval.squeeze",
        (
            _HAND,
            _CLIP,
            ("eval.squeeze", "m each wrist is pushed toward the object, one world each"),
            ("sim", "physics backend"),
        ),
        "python -m src.eval.squeeze hand=schunk clip=lidbox-0-100 eval.squeeze=[0,0.04,0.08]",
    ),
    "terms": StageHelp(
        "src.eval.terms",
        (
            _HAND,
            _CLIP,
            ("method", "whose training conditions, reward weights and gates the replay meets"),
            ("eval.target", "a trained run (or checkpoint): its policy's mean and sampled actions instead"),
            ("eval.terms_gains", "a policy's conditions: first (training's first epoch) or checkpoint (its own)"),
        ),
        "python -m src.eval.terms method=ours clip=lidbox-0-300",
    ),
    "touch": StageHelp(
        "src.eval.touch",
        (_HAND, _CLIP, ("paths.outputs", "the JSON of the figures goes to <outputs>/touch")),
        "python -m src.eval.touch hand=inspire clip=lidbox-0-100",
    ),
    "heatmap": StageHelp(
        "src.eval.heatmap",
        (
            ("eval.sweep_dir", "folder searched for eval artifacts, or a list of folders"),
            ("eval.figures_dir", "where figures and tables go"),
            ("eval.grid", "cells expected even if no run filled them"),
            ("paths.outputs", "the folder searched by default"),
        ),
        "python -m src.eval.heatmap results/",
        positional=(("[dir]", "sets eval.sweep_dir; default: paths.outputs"),),
    ),
    "curves": StageHelp(
        "src.eval.curves",
        (
            ("eval.sweep_dir", "folder searched for log.csv files"),
            ("eval.solve_marks", "minutes at which the time-to-solve table reads ADD-AUC"),
            ("eval.solve_bar", "ADD-AUC counted as solved"),
            ("eval.startup_s", "s added to every run's wall time"),
            ("paths.outputs", "the folder searched by default"),
        ),
        "python -m src.eval.curves results/",
        positional=(("[dir]", "sets eval.sweep_dir; default: paths.outputs"),),
    ),
    "bench": StageHelp(
        "src.sim.bench",
        (
            _HAND,
            _CLIP,
            ("sim", "physics backend preset"),
            ("bench.num_envs", "worlds (num_envs=... for short)"),
            ("bench.steps", "control steps timed (steps=... for short)"),
        ),
        "python -m src.sim.bench sim=cpu num_envs=64 steps=100",
    ),
    "rl.bench": StageHelp(
        "src.rl.bench",
        (
            ("method", "a method that learns (and hand=, clip=, rl.*: any run)"),
            ("rl.num_envs", "worlds"),
            ("rl.horizon", "steps per world per epoch"),
            ("bench.epochs", "epochs timed (after bench.warmup_epochs)"),
            ("rl.capture", "auto | on | off: the rollout as one CUDA graph"),
        ),
        "python -m src.rl.bench rl=smoke bench.epochs=3",
    ),
    "hands": StageHelp(
        "src.sim.hands",
        (_HAND, ("paths.outputs", "show's PNG goes to <outputs>/figures")),
        "python -m src.sim.hands show hand=allegro",
        positional=(("build | show | add", "what to do (first argument)"),),
    ),
    "prebuild": StageHelp(
        "src.sim.prebuild",
        (
            _HAND,
            _CLIP,
            ("prebuild.arch", "CUDA compute capability of the card"),
            ("prebuild.cache", "kernel cache folder to fill"),
            ("prebuild.threads", "kernels compiled at once"),
        ),
        "python -m src.sim.prebuild hand=allegro clip=lidbox-0-100 prebuild.cache=outputs/kernels",
    ),
}


def _current(cfg: DictConfig | None, key: str) -> str:
    if cfg is None:
        return "?"
    node = OmegaConf.select(cfg, f"{key}.name" if key in (*FILE_GROUPS, "clip") else key, default="<unset>")
    return str(OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else node)


def help_text(name: str, description: str, overrides: list[str]) -> str:
    """The `--help` of stage `name`; current values as `overrides` make them."""
    h = STAGES.get(name) or StageHelp(f"src.{name}", (), f"python -m src.{name}")
    try:
        cfg = compose([o for o in overrides if "=" in o and not o.startswith("-")])
    except Exception:  # noqa: BLE001 - help still prints, without values
        cfg = None
    args = [p for p, _ in h.positional] + [f"[{o}]" for o, _ in h.options] + ["[key=value ...]"]
    if h.hydra:
        args += ["[-m key=a,b ...]", "[--cfg job]"]
    lines = [f"usage: python -m {h.module} {' '.join(args)}", "", f"{name}: {description}", ""]
    lines += ["positional arguments:"] + ([f"  {p:26s} {what}" for p, what in h.positional] or ["  none"])
    if h.options:
        lines += ["", "options of this command:"] + [f"  {o:26s} {what}" for o, what in h.options]
    lines += ["", "main settings (current value):"]
    lines += [f"  {key + '=' + _current(cfg, key):36s} {what}" for key, what in h.settings]
    lines += ["", "config groups (group=option):"] + [f"  {g}: {', '.join(group_options(g))}" for g in FILE_GROUPS]
    lines += ["  clip: any <obj>-<start>-<end>[-sXX][-uYY], e.g. lidbox-0-100, booklet-0-300"]
    lines += ["", "example:", f"  {h.example}", ""]
    whole = h.module if h.hydra else "src.rl.train"  # every stage composes the same conf/config.yaml
    lines += [f"whole config: python -m {whole} [key=value ...] --cfg job   (Hydra's own flags: --hydra-help)"]
    return "\n".join(lines)


# ------------------------------------------------------------------------------------------- the wrapper
FLAGS_WITH_VALUE = (
    "--cfg",
    "-c",
    "--package",
    "-p",
    "--config-path",
    "-cp",
    "--config-name",
    "-cn",
    "--config-dir",
    "-cd",
    "--info",
    "-i",
    "--experimental-rerun",
)


def split_arguments(argv: list[str]) -> tuple[list[str], list[str], list[str]]:
    """(key=value overrides, flags with their values such as `--cfg job`, bare positional arguments)."""
    overrides, flags, bare = [], [], []
    for i, a in enumerate(argv):
        if a.startswith("-"):
            flags.append(a)
        elif i > 0 and argv[i - 1] in FLAGS_WITH_VALUE and "=" not in a:
            flags.append(a)
        elif "=" in a:
            overrides.append(a)
        else:
            bare.append(a)
    return overrides, flags, bare


def composition_error(e: Exception) -> str:
    """One line for an error Hydra raises while composing the config from the command line."""
    cause = e.__cause__
    key = getattr(cause, "full_key", None)
    if isinstance(e, ConfigCompositionException) and key and "not in struct" in str(cause):
        parts = str(key).split(".")
        if len(parts) > 1 and parts[0] == "method" and parts[1] in LEGACY_METHOD_ENV_KEYS:
            return f"{key}: no such setting; a method's own {parts[1]} are env.{'.'.join(parts[1:])} now"
        return f"{key}: no such setting (a typo? --help shows the main ones, --cfg job all)"
    first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
    return f"{first} (in the command-line overrides)"


@contextlib.contextmanager
def _hydra_raises() -> Iterator[None]:
    """Let Hydra raise its errors instead of printing them (they become one line here)."""
    before = os.environ.get("HYDRA_FULL_ERROR")
    os.environ["HYDRA_FULL_ERROR"] = "1"
    try:
        yield
    finally:
        if before is None:
            os.environ.pop("HYDRA_FULL_ERROR", None)
        else:
            os.environ["HYDRA_FULL_ERROR"] = before


def _prepare(cfg: DictConfig, own: tuple[str, ...] = ()) -> None:
    """Name the run after the command's overrides, check config values (src/config_checks.py), then type
    every section once (src/app/config.py): an unknown or missing key fails by name before anything runs."""
    name_run(cfg, list(HydraConfig.get().overrides.task) if HydraConfig.initialized() else [])
    try:
        check(cfg, choices=CHOICES)
    except ConfigValueError as e:
        raise StageError(str(e)) from None
    validate(cfg, own)


DISK_ERRNOS = (errno.EROFS, errno.ENOSPC, errno.EACCES, errno.EDQUOT)  # a disk that refuses writes: one line


class Terminated(BaseException):
    """SIGTERM outside training's own graceful stop (src/rl/signals.py): unwinds the stage so that what it was
    writing is cleaned up by the code writing it."""


@contextlib.contextmanager
def _terminate_cleanly() -> Iterator[None]:
    def handler(signum, frame) -> None:
        raise Terminated

    try:
        before = signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, before)


def stage_main(
    name: str,
    description: str,
    positional: str | None = None,
    aliases: dict[str, str] | None = None,
    own: tuple[str, ...] = (),
) -> Callable[[Callable[[DictConfig], object]], Callable[[], None]]:
    """Make `task` the Hydra main of stage `name`; its return value (a path) is printed last.

    `positional`: a config key that takes the first bare command-line argument, e.g. `eval.target` for
    `python -m src.eval.evaluate <run dir>`. `aliases`: short option names, e.g. {"steps": "bench.steps"}.
    `own`: top-level config nodes the stage adds for its own options (everything else is typed and checked).
    """

    def deco(task: Callable[[DictConfig], object]) -> Callable[[], None]:
        @functools.wraps(task)
        def run(cfg: DictConfig) -> object:
            logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="[%(name)s] %(message)s", force=True)
            try:
                with _terminate_cleanly():
                    _prepare(cfg, own)
                    out = task(cfg)
            except Terminated:  # raised where the stage was, so its `finally` blocks removed their temporary files
                print(f"{name}: terminated (SIGTERM); nothing half-written was kept", file=sys.stderr)
                sys.exit(143)
            except OSError as e:
                if e.errno not in DISK_ERRNOS:
                    raise
                print(f"{name}: cannot write {e.filename or 'a file'}: {e.strerror}", file=sys.stderr)
                sys.exit(2)
            except (StageError, ArtifactError, SettingsError) as e:
                code = getattr(e, "exit_code", 2)
                if _in_multirun() and code < 128:  # a stop signal ends the whole sweep
                    raise
                print(f"{name}: {e}", file=sys.stderr)
                sys.exit(code)
            except KeyboardInterrupt:
                print(f"{name}: interrupted", file=sys.stderr)
                sys.exit(130)
            if out is not None:
                print(out, flush=True)
            return out

        hydra_main = hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="config")(run)

        def main() -> None:
            overrides, flags, bare = split_arguments(sys.argv[1:])
            if positional and bare:
                overrides.append(f"{positional}={bare.pop(0)}")
            for short, full in (aliases or {}).items():
                overrides = [full + a[len(short) :] if a.startswith(short + "=") else a for a in overrides]
            if "--help" in flags or "-h" in flags:
                try:
                    print(help_text(name, description, overrides), flush=True)
                except BrokenPipeError:  # `--help | head`: the reader has what it wanted
                    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
                return
            err = check_group_overrides(overrides)
            if err:
                print(f"{name}: {err}", file=sys.stderr)
                sys.exit(2)
            # overrides first, flags last: Hydra's argparse takes one run of positional overrides
            sys.argv = [sys.argv[0], *bare, *overrides, f"hydra.job.name={name}", *flags]
            try:
                with _hydra_raises():
                    hydra_main()
            except (ConfigCompositionException, OverrideParseException, MissingConfigException) as e:
                print(f"{name}: {composition_error(e)}", file=sys.stderr)
                sys.exit(2)

        return main

    return deco
