"""Progress of long stages on stderr: how far, time elapsed, and an estimate of the time left.

`Progress("evaluate", total=T, unit="frame")` prints `evaluate: frame 120/300 (40%), 0:05 elapsed, ETA 0:07`
at most every `every_s` seconds and always at the start and the end. `eta(...)` is the estimate alone, for
the training line, whose budget is iterations or minutes, whichever ends first.
"""

from __future__ import annotations

import math
import sys
import time


def clock(seconds: float) -> str:
    """'0:07', '12:40', '1:02:03'."""
    if not math.isfinite(seconds):
        return "?"
    s = int(round(max(0.0, seconds)))
    h, rest = divmod(s, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


def eta(done: int, total: int, elapsed_s: float, rate_s: float | None, budget_s: float | None = None) -> float:
    """Seconds left: the remaining units at `rate_s` seconds each, capped by what is left of `budget_s`."""
    left = max(0, total - done) * rate_s if rate_s is not None else math.inf
    if budget_s is not None and math.isfinite(budget_s):
        left = min(left, max(0.0, budget_s - elapsed_s))
    return left


class Progress:
    """Rate-limited progress lines for a loop over `total` units."""

    def __init__(self, label: str, total: int, unit: str = "step", every_s: float = 5.0, stream=None):
        self.label, self.total, self.unit, self.every_s = label, max(1, int(total)), unit, every_s
        self.stream = stream if stream is not None else sys.stderr
        self.t0 = time.perf_counter()
        self._last = -math.inf

    def update(self, done: int) -> None:
        now = time.perf_counter()
        if done not in (0, self.total) and now - self._last < self.every_s:
            return
        self._last = now
        elapsed = now - self.t0
        rate = elapsed / done if done else None
        line = (
            f"{self.label}: {self.unit} {done}/{self.total} ({100 * done / self.total:.0f}%), {clock(elapsed)} elapsed"
        )
        if done < self.total:
            line += f", ETA {clock(eta(done, self.total, elapsed, rate))}"
        print(line, file=self.stream, flush=True)
