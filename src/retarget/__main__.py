"""Entry `python -m src.retarget hand=<hand> clip=<clip>`: retarget both hands and replay them in physics."""

from pathlib import Path

from omegaconf import DictConfig

from src.entry import stage_main
from src.retarget.pipeline import ensure_retarget


@stage_main("retarget", "kinematic retargeting of both hands over a clip, then the object-aware replay")
def main(cfg: DictConfig) -> Path:
    return ensure_retarget(cfg)


if __name__ == "__main__":
    main()
