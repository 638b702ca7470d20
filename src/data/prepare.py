"""Entry `python -m src.data.prepare clip=<clip>`: write the demo artifact of a clip (src/app/store.py)."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from src.app.store import Store
from src.entry import stage_main


@stage_main("prepare", "write the demo artifact of a clip (ARCTIC, DexMachina-processed or synthetic)")
def main(cfg: DictConfig) -> Path:
    return Store(cfg).demo().path


if __name__ == "__main__":
    main()
