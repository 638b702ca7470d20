"""Stop training cleanly on SIGINT (Ctrl-C) and SIGTERM (Slurm preemption, `kill`).

    with graceful_stop():
        while not stop_requested() and ...:   # the loop finishes its iteration, then saves last.pt
            ...
    raise_if_stopped(iteration, run_dir)      # one line and exit code 130 (SIGINT) or 143 (SIGTERM)

The first signal only sets a flag that the training loop reads at iteration boundaries. A second one
while waiting stops at once (KeyboardInterrupt), keeping the last checkpoint saved before it.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from pathlib import Path
from types import FrameType

from src.errors import StageError

SIGNALS = (signal.SIGINT, signal.SIGTERM)
_received: list[int] = []


class Interrupted(StageError):
    """Training stopped on a signal after saving its checkpoint; exits with 128 + the signal number."""

    def __init__(self, message: str, signum: int):
        super().__init__(message)
        self.exit_code = 128 + signum


def stop_requested() -> bool:
    """Whether a stop signal arrived inside `graceful_stop`."""
    return bool(_received)


def _handler(signum: int, frame: FrameType | None) -> None:
    if _received:  # the second signal: do not wait for the iteration to end
        raise KeyboardInterrupt
    _received.append(signum)


@contextlib.contextmanager
def graceful_stop() -> Iterator[None]:
    """Turn SIGINT and SIGTERM into `stop_requested()` inside the block (main thread only; elsewhere a no-op)."""
    _received.clear()
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, _handler) for s in SIGNALS}
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def raise_if_stopped(iteration: int, run_dir: Path) -> None:
    """After the loop: if a signal stopped it, raise `Interrupted` with the line to print."""
    if not _received:
        return
    signum = _received[0]
    raise Interrupted(
        f"interrupted ({signal.Signals(signum).name}) at iteration {iteration}: saved {run_dir}/last.pt; "
        "re-run the same command to continue",
        signum,
    )
