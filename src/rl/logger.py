"""One logger for training: a CSV row per iteration in the run directory, optional Weights & Biases
(offline unless configured otherwise), and a progress line on the terminal (stderr, so the last line of
stdout stays the run directory): iteration i/N, time elapsed and left, then the run's numbers.

The CSV follows the checkpoints: a resumed run first drops the rows after the iteration it resumes from,
a run that starts over (no checkpoint) starts a new file, so no iteration is ever logged twice."""

from __future__ import annotations

import csv
import math
import os
import sys
from pathlib import Path
from typing import Any

from src.progress import clock, eta
from src.rl.settings import CsvLoggerSettings, WandbLoggerSettings

COLUMNS = (
    "iteration",
    "env_steps",
    "wall_s",
    "total_s",
    "env_steps_per_s",
    "reward",
    "task",
    "imitation",
    "bc",
    "contact",
    "err_pos",
    "err_rot",
    "err_hinge",
    "episodes",
    "episode_task",
    "episode_length",
    "failed",
    "end_drop",  # shares of the finished episodes that ended on the fall, the early reset, the error limits
    "end_early",
    "end_limits",
    "end_unstable",
    "unstable",
    "nonfinite",
    "kp",  # the virtual object controller's upper gains (src/rl/curriculum.py), then its state
    "kv",
    "force",
    "kp_lower",
    "decays",
    "dialbacks",
    "achieved_length",
    "gate_task",  # means of the curriculum's deques (empty after a change)
    "gate_imitation",
    "gate_bc",
    "gate_contact",
    "gate_length",
    "gravity",  # ManipTrans's schedule
    "friction",
    "eps_finger",
    "eps_pos",
    "eps_rot",
    "add_auc",
    "add_auc_std",
    "lr",
    "kl",
    "loss_actor",
    "loss_critic",
    "entropy",
    "time_collect_s",
    "time_update_s",
    "time_iteration_s",
    "time_policy_s",  # these three with rl.profile=true: parts of time_collect_s
    "time_env_s",
    "time_reward_norm_s",
)


class Logger:
    def __init__(self, run_dir: Path, cfg: CsvLoggerSettings | WandbLoggerSettings, resume_from: int | None = None):
        self.path = run_dir / "log.csv"
        self.print_every = cfg.print_every
        self.total: int | None = None
        self.budget_s: float | None = None
        self._times: list[float] = []  # seconds per iteration in this process
        if self.path.exists():
            self._truncate(resume_from or 0)
        new = not self.path.exists()
        self._file = self.path.open("a", newline="")
        self._csv = csv.DictWriter(self._file, fieldnames=COLUMNS, extrasaction="ignore")
        if new:
            self._csv.writeheader()
        self._wandb = None
        if cfg.name == "wandb":
            import wandb

            self._wandb = wandb.init(
                project=cfg.project,
                mode=cfg.mode,
                dir=str(run_dir),
                name=run_dir.name,
                resume="allow",
                id=_wandb_id(run_dir),
            )

    def budget(self, iterations: int, seconds: float) -> None:
        """The training budget, for `it i/N` and the time left on the progress line."""
        self.total, self.budget_s = int(iterations), float(seconds)

    def _truncate(self, last_iteration: int) -> None:
        """Drop rows logged after the checkpoint a resumed run continues from (all rows: a fresh start)."""
        with self.path.open(newline="") as f:
            rows = [r for r in csv.DictReader(f) if _iteration(r) is not None and _iteration(r) <= last_iteration]
        tmp = self.path.with_name(f".{self.path.name}.tmp")
        with tmp.open("w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
            w.writeheader()
            w.writerows(rows)
        os.replace(tmp, self.path)

    def log(self, row: dict[str, Any]) -> None:
        self._csv.writerow({k: _fmt(row.get(k)) for k in COLUMNS})
        self._file.flush()
        if self._wandb is not None:
            self._wandb.log({k: v for k, v in row.items() if isinstance(v, int | float)}, step=row["iteration"])
        if isinstance(row.get("time_iteration_s"), int | float):
            self._times.append(float(row["time_iteration_s"]))
        if row["iteration"] % self.print_every == 0:
            print(progress_line(row, self._budget_part(row)), file=sys.stderr, flush=True)

    def _budget_part(self, row: dict[str, Any]) -> str | None:
        """'it 12/1000 | 0:41 elapsed | ETA 9:19' (None without a budget); 'ETA 2:00 (rl.max_minutes)' when the
        wall-clock cap ends the run before its epochs do."""
        if self.total is None:
            return None
        wall = float(row.get("wall_s") or 0.0)
        rate = sum(self._times) / len(self._times) if self._times else None
        epochs = eta(int(row["iteration"]), self.total, wall, rate)
        left = eta(int(row["iteration"]), self.total, wall, rate, self.budget_s)
        capped = " (rl.max_minutes)" if left < epochs else ""
        return f"it {row['iteration']}/{self.total} | {clock(wall)} elapsed | ETA {clock(left)}{capped}"

    def close(self) -> None:
        self._file.close()
        if self._wandb is not None:
            self._wandb.finish()


def _fmt(v: Any) -> Any:
    if isinstance(v, float):
        return "" if math.isnan(v) else f"{v:.6g}"
    return "" if v is None else v


def _iteration(row: dict[str, Any]) -> int | None:
    try:
        return int(row["iteration"])
    except (KeyError, TypeError, ValueError):
        return None  # a torn last line (killed while writing): dropped


def progress_line(r: dict[str, Any], head: str | None = None) -> str:
    """One terminal line per iteration; `head` replaces the plain iteration number (the budget part)."""
    parts = [
        head or f"it {r['iteration']:5d}",
        f"{r.get('env_steps_per_s', 0):9.0f} steps/s",
        f"task {r.get('task', 0):.3f}",
        f"imi {r.get('imitation', 0):.3f}",
        f"bc {r.get('bc', 0):.3f}",
        f"con {r.get('contact', 0):.3f}",
        f"kp {r.get('kp', 0):.2f} decays {int(r.get('decays', 0) or 0)}",
    ]
    if r.get("add_auc") is not None and not math.isnan(r["add_auc"]):
        parts.append(f"ADD-AUC {r['add_auc']:.3f}")
    return " | ".join(parts)


def _wandb_id(run_dir: Path) -> str:
    import hashlib

    return hashlib.sha1(str(run_dir.resolve()).encode()).hexdigest()[:12]
