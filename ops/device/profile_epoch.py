"""Where an epoch's time goes outside the physics, on the GPU: `python ops/device/profile_epoch.py <overrides>`.

Trains a few epochs of the composed run (as `python -m src.rl.bench` does), then prints: the update's parts
(GAE and the advantages, the minibatch steps), and torch's profile of one eager epoch's collection and one
eager update: the kernels by total GPU time and their launch counts per control step.
"""

from __future__ import annotations

import shutil
import sys
import time
from pathlib import Path

from torch.profiler import ProfilerActivity, profile

from src.app.store import Store
from src.app.training import Trainer, prepare_run_dir
from src.entry import compose
from src.rl.rollout import collect
from src.sim.timing import sync


def timed(fn, dev, reps: int = 5) -> float:
    fn()
    sync(dev)
    t0 = time.perf_counter()
    for _ in range(reps):
        fn()
    sync(dev)
    return (time.perf_counter() - t0) / reps


def main(overrides: list[str]) -> None:
    cfg = compose(overrides)
    run_dir = Path("/tmp/profile-run")
    shutil.rmtree(run_dir, ignore_errors=True)
    prepare_run_dir(cfg, run_dir)
    tr = Trainer(Store(cfg), run_dir)
    tr.max_epochs = 3
    tr.run()
    ppo, env, buf, obs = tr.ppo, tr.env, tr.buffer, tr.obs
    horizon = tr.rl.horizon
    print(f"advantages_ms={1e3 * timed(lambda: ppo.advantages(buf, obs), env.device):.1f}")
    print(f"update_captured_ms={1e3 * timed(lambda: ppo.update(buf, obs), env.device):.1f}")
    ppo.capture = False
    print(f"update_eager_ms={1e3 * timed(lambda: ppo.update(buf, obs), env.device):.1f}")
    for name, fn in (
        ("collect", lambda: collect(env, ppo.explore, buf, obs.clone(), ppo.reward_fn)),
        ("update", lambda: ppo.update(buf, obs)),
    ):
        fn()
        sync(env.device)
        with profile(activities=[ProfilerActivity.CPU, ProfilerActivity.CUDA]) as prof:
            fn()
            sync(env.device)
        events = prof.key_averages()
        kernels = [e for e in events if e.device_type.name == "CUDA"]
        n = sum(e.count for e in kernels)
        gpu = sum(e.self_device_time_total for e in kernels) / 1e3
        per = f" ({n / horizon:.0f} per control step)" if name == "collect" else ""
        print(f"== {name}: {n} kernel launches{per}, {gpu:.1f} ms of kernels")
        for e in sorted(kernels, key=lambda e: -e.self_device_time_total)[:30]:
            print(f"  {e.self_device_time_total / 1e3:8.2f} ms {e.count:6d}x  {e.key[:110]}")
        cpu = sorted((e for e in events if e.device_type.name == "CPU"), key=lambda e: -e.count)[:25]
        print(f"-- {name}: most called torch ops")
        for e in cpu:
            print(f"  {e.count:6d}x {e.cpu_time_total / 1e3:8.2f} ms  {e.key[:90]}")
    shutil.rmtree(run_dir, ignore_errors=True)


if __name__ == "__main__":
    main(sys.argv[1:])
