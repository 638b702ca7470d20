"""One process per run directory: `with RunLock(run_dir): ...` or a one-line refusal (exit code 2).

The lock is `<run dir>/.lock`, held with an exclusive `flock` for the life of the process: the kernel frees
it when the holder dies however it dies (kill -9 included), and NFSv4 carries it to other hosts. The file
says who holds it (PID, host, start, command) so that a refusal can name the holder, and the holder touches
it every `HEARTBEAT_S` seconds.

A lock file that names another holder although the lock itself was free is taken over with a warning line:
a dead process on this host, or one on another host whose heartbeat stopped more than `STALE_S` seconds ago.
A fresh heartbeat from another host is still refused: some network file systems keep `flock` local to each
host. Where the file system has no `flock` at all, the same checks are all there is (best effort).
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import json
import logging
import os
import socket
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from src.errors import StageError

log = logging.getLogger("lock")
LOCK_NAME = ".lock"
HEARTBEAT_S = 30.0
STALE_S = 300.0  # a lock from another host with no heartbeat for this long is taken over


class RunDirBusy(StageError):
    """Another process works in this run directory (exit code 2)."""


def _start_ticks(pid: int) -> int | None:
    """The process's start time in clock ticks since boot (Linux), to tell a reused PID apart."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
        return int(stat.rsplit(")", 1)[1].split()[19])
    except (OSError, IndexError, ValueError):
        return None


def _alive(pid: int, ticks: int | None) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass  # someone else's process: alive
    now = _start_ticks(pid)
    return ticks is None or now is None or now == ticks


@dataclass(frozen=True)
class Holder:
    """What the lock file says about its holder."""

    pid: int
    host: str
    started: str
    command: str
    ticks: int | None = None

    @classmethod
    def me(cls) -> Holder:
        pid = os.getpid()
        argv = list(getattr(sys, "orig_argv", sys.argv))  # as typed: `python -m src.rl.train ...`
        command = " ".join(" ".join(["python", *argv[1:]]).split())  # one line, whatever -c held
        command = command if len(command) <= 300 else command[:297] + "..."
        return cls(pid, socket.gethostname(), time.strftime("%Y-%m-%d %H:%M:%S"), command, _start_ticks(pid))

    @classmethod
    def read(cls, path: Path) -> Holder | None:
        try:
            d = json.loads(path.read_text() or "null")
            if d is None:
                return None
            return cls(int(d["pid"]), str(d["host"]), str(d["started"]), str(d["command"]), d.get("ticks"))
        except (OSError, ValueError, KeyError, TypeError):
            return None  # empty (released) or unreadable: nobody to name

    def describe(self) -> str:
        return f"PID {self.pid} on host {self.host} (since {self.started}: {self.command})"


def _heartbeat_age(path: Path) -> float:
    try:
        return max(0.0, time.time() - path.stat().st_mtime)
    except OSError:
        return float("inf")


def verdict(holder: Holder | None, path: Path, kernel_lock: bool) -> tuple[str, str]:
    """('free' | 'stale' | 'held', why) for the holder a lock file names."""
    if holder is None or (holder.pid == os.getpid() and holder.host == socket.gethostname()):
        return "free", ""
    if holder.host == socket.gethostname():
        if not _alive(holder.pid, holder.ticks):
            return "stale", f"PID {holder.pid} is no longer running"
        if kernel_lock:
            return "stale", f"PID {holder.pid} is running but no longer holds the lock"
        return "held", ""
    age = _heartbeat_age(path)
    if age > STALE_S:
        return "stale", f"no heartbeat from host {holder.host} for {age / 60:.0f} min"
    return "held", f"heartbeat {age:.0f} s ago"


def _try_flock(fd: int) -> bool | None:
    """True: locked; False: another process holds it; None: this file system has no flock."""
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return True
    except BlockingIOError:
        return False
    except OSError as e:
        if e.errno in (errno.ENOLCK, errno.EOPNOTSUPP, errno.ENOSYS, errno.EINVAL):
            return None
        raise


def _same_file(fd: int, path: Path) -> bool:
    try:
        a, b = os.fstat(fd), os.stat(path)
    except OSError:
        return False
    return (a.st_dev, a.st_ino) == (b.st_dev, b.st_ino)


class RunLock:
    """The lock of one run directory (created if missing), held between __enter__ and __exit__."""

    def __init__(self, run_dir: Path):
        self.run_dir = Path(run_dir)
        self.path = self.run_dir / LOCK_NAME
        self._fd: int | None = None
        self._stop = threading.Event()
        self._beat: threading.Thread | None = None

    def refusal(self, holder: Holder | None, why: str = "") -> RunDirBusy:
        who = holder.describe() if holder else "another process (it has not written its name yet)"
        extra = f"; {why}" if why else ""
        return RunDirBusy(
            f"{self.run_dir} is in use by {who}{extra}. Wait for it to finish (or stop it), or give this run "
            f"its own directory with run.tag=-<name>; if that process is gone for good, delete {self.path}"
        )

    def acquire(self) -> RunLock:
        self.run_dir.mkdir(parents=True, exist_ok=True)
        for _ in range(5):
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            kernel = _try_flock(fd)
            if kernel is False:
                os.close(fd)
                raise self.refusal(Holder.read(self.path))
            if kernel and not _same_file(fd, self.path):  # released and removed meanwhile: take the new file
                os.close(fd)
                continue
            holder = Holder.read(self.path)
            state, why = verdict(holder, self.path, kernel_lock=bool(kernel))
            if state == "held":
                os.close(fd)
                raise self.refusal(holder, why)
            if state == "stale":
                log.warning("taking over the lock %s left by %s: %s", self.path, holder.describe(), why)
            if kernel is None:
                log.warning("%s: the file system has no file locks; the run-directory lock is best effort", self.path)
            self._write(fd, Holder.me())
            self._fd = fd
            self._beat = threading.Thread(target=self._heartbeat, name="run-lock-heartbeat", daemon=True)
            self._beat.start()
            return self
        raise self.refusal(Holder.read(self.path), "the lock file keeps changing")

    @staticmethod
    def _write(fd: int, holder: Holder) -> None:
        data = json.dumps(holder.__dict__).encode() + b"\n"
        os.ftruncate(fd, 0)
        os.pwrite(fd, data, 0)
        os.fsync(fd)

    def _heartbeat(self) -> None:
        while not self._stop.wait(HEARTBEAT_S):
            with contextlib.suppress(OSError):
                os.utime(self.path)

    def release(self) -> None:
        if self._fd is None:
            return
        self._stop.set()
        if self._beat is not None:
            self._beat.join(timeout=5)
        with contextlib.suppress(OSError):
            if _same_file(self._fd, self.path):
                self.path.unlink()  # while still locked; a process that opened the old file sees it is gone
        os.close(self._fd)
        self._fd = None

    def __enter__(self) -> RunLock:
        return self.acquire()

    def __exit__(self, *exc: Any) -> None:
        self.release()
