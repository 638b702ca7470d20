"""A Hydra sweeper that adds inclusive integer ranges to the native sweep syntax.

`seed=0-4` expands to `seed=0,1,2,3,4` and `seed=0-4,7` to `seed=0,1,2,3,4,7`; everything else
(`a,b`, `range(0,5)`, `choice(...)`, `glob(...)`) is Hydra's own. Jobs that fail do not stop the
others: all run, then the failures are listed and the sweep exits non-zero.
"""

import re
import sys
from dataclasses import dataclass
from typing import Any

from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.config_store import ConfigStore
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.override_parser.types import ChoiceSweep, Override
from hydra.core.utils import JobStatus

RANGE_RE = re.compile(r"^(-?\d+)-(-?\d+)$")


@dataclass
class RangeSweeperConf:
    _target_: str = "hydra_plugins.dexmachina_plugins.range_sweeper.RangeSweeper"
    max_batch_size: int | None = None
    params: dict[str, str] | None = None


ConfigStore.instance().store(group="hydra/sweeper", name="range", node=RangeSweeperConf, provider="dexmachina")


def expand_ranges(values: list[Any]) -> list[Any]:
    """Replace each 'A-B' string (A <= B integers) by the integers A..B, keeping the order."""
    out: list[Any] = []
    for v in values:
        m = RANGE_RE.match(v) if isinstance(v, str) else None
        if m:
            lo, hi = int(m[1]), int(m[2])
            if hi < lo:
                raise ValueError(f"range '{v}' is empty: write it as low-high")
            out.extend(range(lo, hi + 1))
        else:
            out.append(v)
    return out


def expand_argument(arg: str, override: Override) -> str:
    """Rewrite one command-line override if it holds integer ranges; else return it unchanged."""
    if override.value_type is None or override.is_sweep_override() and not override.is_discrete_sweep():
        return arg
    value = override.value()
    if isinstance(value, ChoiceSweep):
        if value.tags or value.shuffle:
            return arg  # choice(...) with tags/shuffle stays native
        items = value.list
    elif isinstance(value, str):
        items = [value]
    else:
        return arg
    expanded = expand_ranges(items)
    if expanded == items:
        return arg
    key = override.get_key_element()
    return f"{key}=" + ",".join(str(v) for v in expanded)


class _ReportingLauncher:
    """Wraps the configured launcher: records failed jobs and marks them done, so the sweep goes on."""

    def __init__(self, launcher: Any) -> None:
        self.inner = launcher
        self.failures: list[tuple[str, BaseException]] = []

    def launch(self, job_overrides: Any, initial_job_idx: int) -> Any:
        results = self.inner.launch(job_overrides, initial_job_idx=initial_job_idx)
        for overrides, r in zip(job_overrides, results, strict=False):
            if r.status == JobStatus.FAILED:
                self.failures.append((" ".join(overrides), r._return_value))
                r.status, r._return_value = JobStatus.COMPLETED, None
        return results


class RangeSweeper(BasicSweeper):
    def setup(self, **kwargs: Any) -> None:
        super().setup(**kwargs)
        self.launcher = _ReportingLauncher(self.launcher)

    def sweep(self, arguments: list[str]) -> Any:
        parser = OverridesParser.create()
        rewritten = [expand_argument(a, parser.parse_overrides([a])[0]) for a in arguments]
        returns = super().sweep(rewritten)
        failures = self.launcher.failures
        if failures:
            print(f"{len(failures)} job(s) failed:", file=sys.stderr)
            for overrides, err in failures:
                print(f"  {overrides}: {type(err).__name__}: {err}", file=sys.stderr)
            sys.exit(1)
        return returns
