"""Entry `python -m src.contact hand=<hand> clip=<clip>`: the contact tensors of both hands."""

from omegaconf import DictConfig

from src.entry import NotBuiltError, stage_main


@stage_main("contact", "approximate demonstrated contacts and assign them to robot collision links")
def main(cfg: DictConfig) -> None:
    raise NotBuiltError("the contact stage is not built yet (issue 5)")


if __name__ == "__main__":
    main()
