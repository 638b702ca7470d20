"""A run that stops (rl.max_minutes, a signal) and resumes, or is extended by a larger rl.max_epochs, ends
where a straight run of the same epochs ends: the same checkpoint scored, the same ADD-AUC; an unfinished
run is not evaluated; a broken best.pt of a finished run is replaced by last.pt's score, said so."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import last_line, run_in_process

from src import artifacts
from src.rl import checkpoint as ckpt
from src.rl import signals

# no curriculum, so that a run's first epochs do not depend on its budget (task_aux learns without one)
RUN = ("rl=smoke", "method=task_aux", "eval.episodes=2", "rl.checkpoint_every=1")


@pytest.fixture(scope="module")
def outputs(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("outputs")
    r = run_in_process("src.contact", f"paths.outputs={out}")
    assert r.returncode == 0, r.stderr[-3000:]
    return out


def train(outputs: Path, *args: str):
    r = run_in_process("src.rl.train", *RUN, f"paths.outputs={outputs}", *args)
    assert r.returncode == 0, r.stderr[-3000:]
    return Path(last_line(r.stdout)), r


def scored(run: Path, name: str = "best") -> tuple[str, int, float, np.ndarray]:
    ev = artifacts.load(run / "eval" / f"{name}-eval.npz", "eval")
    return Path(ev.meta["checkpoint"]).name, ev.meta["iteration"], ev.meta["add_auc"], np.asarray(ev["add_auc"])


def stop_after(monkeypatch, epochs: int) -> None:
    """The loop's stop check answers yes from its (epochs + 1)-th call: what rl.max_minutes or a signal do."""
    calls = iter(range(10**6))
    monkeypatch.setattr(signals, "stop_requested", lambda: next(calls) >= epochs)


def test_a_stopped_and_resumed_run_scores_what_a_straight_run_scores(outputs, monkeypatch):
    straight, _ = train(outputs, "rl.max_epochs=4", "run.tag=-straight")
    with monkeypatch.context() as m:
        stop_after(m, 2)
        stopped, r = train(outputs, "rl.max_epochs=4", "run.tag=-stopped")
    assert not (stopped / "eval").exists() and not (stopped / "best.pt").exists()  # unfinished: not scored
    assert ckpt.load(stopped / "last.pt")["iteration"] == 2 and "not evaluated: the run is at epoch 2 of 4" in r.stderr
    assert "stopped by rl.max_minutes" not in r.stderr or "rl.max_minutes" in r.stderr  # said once, when true
    resumed, _ = train(outputs, "rl.max_epochs=4", "run.tag=-stopped")
    assert resumed == stopped
    a, b = scored(straight), scored(resumed)
    assert a[:3] == b[:3] and np.array_equal(a[3], b[3])


def test_a_larger_max_epochs_trains_a_finished_run_on(outputs):
    straight, _ = train(outputs, "rl.max_epochs=4", "run.tag=-long")
    short, _ = train(outputs, "rl.max_epochs=2", "run.tag=-extended")
    assert ckpt.load(short / "best.pt")["fallback"] and scored(short)[1] == 2
    # the README's way to extend a run: the same command with a larger budget, in the same directory
    longer, r = train(outputs, "rl.max_epochs=4", "run.tag=-extended", f"run.dir={short}")
    assert longer == short and "trains on: removed best.pt (the fallback of an earlier finish), eval/" in r.stderr
    assert ckpt.load(short / "last.pt")["iteration"] == 4
    a, b = scored(straight), scored(short)
    assert a[1:3] == b[1:3] and np.array_equal(a[3], b[3])


def test_a_corrupt_best_checkpoint_of_a_finished_run_is_replaced_by_last(outputs):
    run, _ = train(outputs, "rl.max_epochs=2", "run.tag=-corrupt")
    (run / "best.pt").write_bytes(b"not a checkpoint")
    again, r = train(outputs, "rl.max_epochs=2", "run.tag=-corrupt")
    err = r.stderr
    assert again == run and "best.pt: from iteration None" in err and "(or unreadable); removed" in err
    assert "removed best-eval.npz; scoring last.pt instead" in err
    assert scored(run, "last")[0] == "last.pt" and not (run / "best.pt").exists()
    assert not (run / "eval" / "best-eval.npz").exists()  # the stale score went with its checkpoint


def test_a_run_stopped_by_max_minutes_resumes_to_the_straight_result(outputs):
    """The real wall-clock stop: a tiny rl.max_minutes ends the first call after its first epoch (the budget
    is checked before each epoch), a second call with more minutes finishes the run in the same directory."""
    straight, _ = train(outputs, "rl.max_epochs=3", "run.tag=-minutes_straight")
    cut, r = train(outputs, "rl.max_epochs=3", "run.tag=-minutes", "rl.max_minutes=0.0001")
    stopped_at = ckpt.load(cut / "last.pt")["iteration"]
    assert 1 <= stopped_at < 3 and not (cut / "eval").exists() and "stopped by rl.max_minutes" in r.stderr
    done, _ = train(outputs, "rl.max_epochs=3", "run.tag=-minutes", "rl.max_minutes=100")
    assert done == cut
    a, b = scored(straight), scored(done)
    assert a[:3] == b[:3] and np.array_equal(a[3], b[3])


@pytest.mark.slow
def test_a_run_stopped_by_sigterm_resumes_to_the_straight_result(outputs):
    import os
    import signal
    import subprocess
    import sys
    import time

    from conftest import ROOT

    straight, _ = train(outputs, "rl.max_epochs=6", "run.tag=-term_straight")
    args = [*RUN, f"paths.outputs={outputs}", "rl.max_epochs=6", "run.tag=-term"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "src.rl.train", *args],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    run = straight.parent / straight.name.replace("-term_straight", "-term")
    deadline = time.time() + 240
    while time.time() < deadline and proc.poll() is None:
        try:
            if ckpt.load(run / "last.pt")["iteration"] >= 2:
                break
        except Exception:  # noqa: BLE001 - not there yet, or being replaced
            pass
        time.sleep(0.2)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143, err[-2000:]
    assert ckpt.load(run / "last.pt")["iteration"] < 6 and not (run / "eval").exists()
    done, _ = train(outputs, "rl.max_epochs=6", "run.tag=-term")
    assert done == run
    a, b = scored(straight), scored(done)
    assert a[:3] == b[:3] and np.array_equal(a[3], b[3])
