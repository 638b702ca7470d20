"""Entry `python -m src.sim.hands <build|show|add> ...`: the robot hands as MuJoCo models.

    python -m src.sim.hands build hand=allegro      # URDF -> assets/hands/allegro/allegro_{left,right}.xml
    python -m src.sim.hands show hand=allegro       # a line per side, then outputs/figures/hand-allegro.png
    python -m src.sim.hands add name=myhand left_urdf=/path/l.urdf right_urdf=/path/r.urdf

`build` and `add` need the vendor URDFs and meshes; `show` only the committed MJCF. The verb is the first
argument and is taken off before Hydra reads the rest; `add`'s own arguments become `+add.<key>=...`.
"""

from __future__ import annotations

import os
import sys

# Rendering without a display: pick EGL before mujoco is first imported (mujoco reads MUJOCO_GL once).
if not os.environ.get("DISPLAY"):
    os.environ.setdefault("MUJOCO_GL", "egl")

import logging  # noqa: E402
from pathlib import Path  # noqa: E402

from omegaconf import DictConfig  # noqa: E402

from src.entry import stage_main  # noqa: E402
from src.errors import StageError  # noqa: E402
from src.sim.assets.addhand import add_hand  # noqa: E402
from src.sim.assets.build import build_hand  # noqa: E402
from src.sim.assets.show import show_hand  # noqa: E402
from src.sim.handmodel import load_hand  # noqa: E402

log = logging.getLogger("hands")
VERBS = ("build", "show", "add")
ADD_KEYS = ("name", "left_urdf", "right_urdf", "out_root", "src_root")


def _build(cfg: DictConfig) -> Path:
    paths = build_hand(cfg.hand)
    return paths[0].parent


def _show(cfg: DictConfig) -> Path:
    hand = load_hand(cfg.hand)
    out = Path(cfg.paths.outputs) / "figures" / f"hand-{hand.name}.png"
    lines, png = show_hand(hand, out)
    for line in lines:
        print(line, flush=True)
    return png


def _add(cfg: DictConfig) -> Path:
    args = cfg.get("add") or {}
    for key in ("name", "left_urdf", "right_urdf"):
        if not args.get(key):
            raise StageError(f"add needs {key}=...: add name=<new> left_urdf=<path> right_urdf=<path>")
    out_root = Path(args.get("out_root") or Path(__file__).resolve().parents[2])
    yaml_path, notes = add_hand(str(args.name), Path(args.left_urdf), Path(args.right_urdf), out_root)
    print("confirm in " + str(yaml_path) + ":", file=sys.stderr)
    for note in notes:
        print(f"  - {note}", file=sys.stderr)
    return yaml_path


TASKS = {"build": _build, "show": _show, "add": _add}
VERB = "show"


@stage_main("hands", "robot hand models: build (URDF -> MJCF), show (PNG + numbers), add (a new hand)", own=("add",))
def _main(cfg: DictConfig) -> Path:
    logging.getLogger("OpenGL").setLevel(logging.WARNING)  # PyOpenGL's import chatter
    return TASKS[VERB](cfg)


def main() -> None:
    """Take the verb off the command line, then run the Hydra entry."""
    global VERB
    args = sys.argv[1:]
    if not args or args[0] not in VERBS:
        if "--help" not in args and "-h" not in args:
            print(f"hands: the first argument must be one of {', '.join(VERBS)}", file=sys.stderr)
            sys.exit(2)
    else:
        VERB = args.pop(0)
    if VERB == "add":
        args = [f"+add.{a}" if a.partition("=")[0] in ADD_KEYS else a for a in args]
    sys.argv = [sys.argv[0], *args]
    _main()


if __name__ == "__main__":
    main()
