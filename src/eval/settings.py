"""The `eval` config node as typed settings (conf/eval/default.yaml holds the values): the evaluation
protocol, and what the heatmap, curves, collect and report entries read."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class EvalSettings:
    """`eval`."""

    name: str
    episodes: int  # deterministic rollouts per checkpoint
    checkpoint: str  # best | last
    tau_max: float  # m, upper end of the ADD thresholds
    thresholds: int  # points of the stored success curve
    target: str | None  # run directory or checkpoint to evaluate
    sweep_dir: Any  # a folder, a list of folders, or None
    figures_dir: str | None
    grid: dict[str, Any] | None
    solve_marks: tuple[float, ...]  # minutes
    solve_bar: float
    startup_s: float
    terms_gains: str  # first | checkpoint
    squeeze: tuple[float, ...]  # m
    collect_to: str | None
    log_rows: int
    index: str
    report: str
    readmes: str | None
    headline: str | None
    headline_out: str | None
