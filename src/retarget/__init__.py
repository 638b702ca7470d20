"""Stage `retarget`: batched kinematic retargeting of both hands and the object-aware physics replay.

Library entry: `ensure_retarget(cfg) -> Path` (src/retarget/pipeline.py). Modules: fk (pytorch-kinematics
chains and point Jacobians), wrist (human wrist -> robot base alignment), solver (batched
Levenberg-Marquardt), kinematic (the objective), replay (MuJoCo replay, penetration, tracking), show
(a PNG of a few frames), bench (timing against dex-retargeting).
"""

from pathlib import Path

from omegaconf import DictConfig


def ensure_retarget(cfg: DictConfig) -> Path:
    """The path of a current `retarget` artifact for (cfg.hand, cfg.clip), built if missing or stale."""
    from src.retarget.pipeline import ensure_retarget as _ensure

    return _ensure(cfg)


__all__ = ["ensure_retarget"]
