"""Entry `python -m src.contact hand=<hand> clip=<clip>`: the contact tensors of both hands."""

from pathlib import Path

from omegaconf import DictConfig

from src.contact.pipeline import ensure_contacts
from src.entry import stage_main


@stage_main("contact", "approximate demonstrated contacts and assign them to robot collision links")
def main(cfg: DictConfig) -> Path:
    return ensure_contacts(cfg)


if __name__ == "__main__":
    main()
