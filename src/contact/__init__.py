"""Stage `contact`: demonstrated hand-object contacts mapped onto robot collision links.

Library entry: `ensure_contacts(cfg) -> Path` (src/contact/pipeline.py); the algorithm is in approx.py.
"""

from pathlib import Path

from omegaconf import DictConfig


def ensure_contacts(cfg: DictConfig) -> Path:
    """The path of a current `contacts` artifact for (cfg.hand, cfg.clip), built if missing or stale."""
    from src.contact.pipeline import ensure_contacts as _ensure

    return _ensure(cfg)


__all__ = ["ensure_contacts"]
