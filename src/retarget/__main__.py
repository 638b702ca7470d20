"""Entry `python -m src.retarget hand=<hand> clip=<clip>`: retarget both hands and replay them in physics."""

from pathlib import Path

from omegaconf import DictConfig

from src.app.store import Store
from src.entry import stage_main


@stage_main("retarget", "kinematic retargeting of both hands over a clip, then the object-aware replay")
def main(cfg: DictConfig) -> Path:
    return Store(cfg).retarget().path


if __name__ == "__main__":
    main()
