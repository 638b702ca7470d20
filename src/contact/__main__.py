"""Entry `python -m src.contact hand=<hand> clip=<clip>`: the contact tensors of both hands."""

from pathlib import Path

from omegaconf import DictConfig

from src.app.store import Store
from src.entry import stage_main


@stage_main("contact", "approximate demonstrated contacts and assign them to robot collision links")
def main(cfg: DictConfig) -> Path:
    return Store(cfg).contacts().path


if __name__ == "__main__":
    main()
