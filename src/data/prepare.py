"""Entry `python -m src.data.prepare clip=<clip>`: write the demo artifact of a clip."""

from omegaconf import DictConfig

from src.entry import NotBuiltError, stage_main


@stage_main("prepare", "write the demo artifact of a clip (ARCTIC, DexMachina-processed or synthetic)")
def main(cfg: DictConfig) -> None:
    raise NotBuiltError("the data stage is not built yet (issue 3)")


if __name__ == "__main__":
    main()
