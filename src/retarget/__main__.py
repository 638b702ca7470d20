"""Entry `python -m src.retarget hand=<hand> clip=<clip>`: retarget both hands and replay them in physics."""

from omegaconf import DictConfig

from src.entry import NotBuiltError, stage_main


@stage_main("retarget", "kinematic retargeting of both hands over a clip, then the object-aware replay")
def main(cfg: DictConfig) -> None:
    raise NotBuiltError("the retarget stage is not built yet (issue 5)")


if __name__ == "__main__":
    main()
