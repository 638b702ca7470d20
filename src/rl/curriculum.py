"""Curricula as small state machines, stepped once per epoch (one rollout and PPO update), whose state goes
into checkpoints.

`VirtualControllerCurriculum` is the `ours` method as the reference release trains it (its
envs/curriculum.py with `--curr_schedule uniform --uniform_mode slow`). The virtual object controller
(src/sim/virtual_controller.py) starts at kp, kv, force = (80, 5, 50). A decay happens at an epoch only when
all of these hold:
- epoch >= `wait` (100) and at least `gap` (40) epochs since the last change;
- every reward deque (task, imitation, BC, contact: one entry per reset event, the mean over the episodes
  that ended of their reward summed and divided by the clip's steps; `window` 30 entries) is full and its
  mean is >= its threshold (0.6, 0.01, 0.01, 0.01);
- the deque of episode lengths is full and its mean is >= the clip's steps - `length_slack` (2).
A decay multiplies the upper gains by `decay` (kp, kv x 0.9; the force limit x 1) and sets the lower ones to
`lower` x upper (0.8); below `zero_kp` (0.05) all gains become 0, and the lower ones 0 below
`zero_lower_kp`. After every change each world draws its kp and kv per DoF uniformly in [lower, upper].
A dial-back restores the previous gains (kp x `dialback_kp`, 0.98) when the achieved episode length (an
EMA(0.5) of the reset events' mean lengths) stays under `dialback_length` (80 steps) for more than
`dialback_wait` (500) epochs after the last change. From epoch max_epochs - `zero_epochs` (1000) on, the
gains are 0. The four epoch counts are the reference's for its 5000-epoch budget (`timing_epochs`) and
scale with `rl.max_epochs` (1000 epochs: wait 20, gap 8, dial-back after 100, zero from epoch 800).
`pace` (off; the former default of this project) also decays whenever fewer decays have happened than an
even schedule from kp_init to zero_kp at the hard stop.

`ManipTransSchedule` is the ManipTrans baseline (envs/maniptrans_curr.py): gravity 0 -> 9.81, friction 4 -> 1
and the early-termination error thresholds on exponential schedules stepped every `interval_epochs` (500)
and final at max_epochs - `zero_epochs`, scaled like the above.

Methods without a curriculum keep the object free (gains zero) and the physics nominal.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Any

import torch

from src.rl.settings import CURRICULUM_TYPES
from src.settings import SettingsError, typed
from src.sim.virtual_controller import NDOF, Gains

TERMS = ("task", "imitation", "bc", "contact")


def scaled(epochs: int, max_epochs: int, timing_epochs: int) -> int:
    """An epoch count of the reference's `timing_epochs` budget, scaled to `max_epochs` (0: unscaled)."""
    if timing_epochs <= 0:
        return int(epochs)
    return int(round(epochs * max_epochs / timing_epochs))


@dataclass
class VirtualControllerCurriculum:
    kp_init: float  # N/m | N m/rad (weld: 1/s^2)
    kv_init: float  # N s/m | N m s/rad (weld: 1/s)
    force_init: float  # N | N m per DoF
    decay: tuple[float, float, float]  # upper kp, kv, force x this per decay
    lower: tuple[float, float, float]  # lower gains = this x upper
    thresholds: dict[str, float]  # per reward deque
    window: int  # entries per deque
    wait: int  # epochs before the first decay (at timing_epochs)
    gap: int  # epochs between changes (at timing_epochs)
    length_slack: int  # steps: decays need a mean episode length >= clip steps - this
    zero_kp: float  # upper kp below this (or force below zero_force): all gains 0
    zero_force: float
    zero_lower_kp: float  # lower kp below this: lower gains 0
    dialback_length: float  # steps: achieved length under this ...
    dialback_wait: int  # ... for more than this many epochs after the last change: dial back
    dialback_kp: float  # the restored kp x this
    zero_epochs: int  # gains 0 from max_epochs - this on
    timing_epochs: int  # the budget the four epoch counts are for (0: use them as they are)
    pace: bool  # also decay when behind an even schedule to zero_kp at the hard stop
    max_epochs: int  # the run's budget
    episode_steps: int  # steps of a whole episode (the clip's frames - 1)
    # state
    upper: list[float] = field(init=False)  # kp, kv, force
    lower_gains: list[float] = field(init=False)
    previous: list[list[float]] = field(init=False, default_factory=list)  # uppers before each decay
    last_change: int = field(init=False, default=0)
    decays: int = field(init=False, default=0)
    dialbacks: int = field(init=False, default=0)
    achieved: float = field(init=False, default=0.0)  # EMA(0.5) of the reset events' mean episode length
    history: dict[str, deque] = field(init=False)

    def __post_init__(self) -> None:
        self.upper = [float(self.kp_init), float(self.kv_init), float(self.force_init)]
        self.lower_gains = [u * r for u, r in zip(self.upper, self.lower, strict=True)]
        self.history = {k: deque(maxlen=self.window) for k in (*TERMS, "length")}
        s = lambda e: scaled(e, self.max_epochs, self.timing_epochs)  # noqa: E731
        self.wait_epochs, self.gap_epochs = s(self.wait), max(1, s(self.gap))
        self.dialback_epochs = s(self.dialback_wait)
        self.zero_epoch = self.max_epochs - s(self.zero_epochs)

    @property
    def kp(self) -> float:
        return self.upper[0]

    @property
    def active(self) -> bool:
        return self.upper[0] > 0.0

    def settled(self, epoch: int) -> bool:
        """Whether training now sees the final task: the controller is off."""
        return not self.active

    def record(self, means: dict[str, torch.Tensor], lengths: torch.Tensor) -> None:
        """Append reset events: per event (E,) the mean over its finished episodes of each term's per-step
        reward and of their lengths (steps)."""
        for k in TERMS:
            if k in means:
                self.history[k].extend(means[k].tolist())
        for length in lengths.tolist():
            self.history["length"].append(length)
            self.achieved = 0.5 * self.achieved + 0.5 * length

    def _mean(self, key: str) -> float:
        h = self.history[key]
        return sum(h) / len(h) if h else math.nan

    def gates(self) -> dict[str, bool]:
        """Which of the decay's conditions on the deques hold now (full and above the threshold)."""
        out = {k: len(self.history[k]) == self.window and self._mean(k) >= s for k, s in self.thresholds.items()}
        h = self.history["length"]
        out["length"] = len(h) == self.window and self._mean("length") >= self.episode_steps - self.length_slack
        return out

    def ready(self, epoch: int) -> bool:
        """Would the reference decay now."""
        if not self.active or epoch < self.wait_epochs or epoch - self.last_change < self.gap_epochs:
            return False
        return all(self.gates().values())

    def behind(self, epoch: int) -> bool:
        """With `pace`: fewer decays than an even schedule from kp_init to zero_kp at the hard stop."""
        if not (self.pace and self.active and 0.0 < self.decay[0] < 1.0 and 0.0 < self.zero_kp < self.kp_init):
            return False
        needed = math.log(self.zero_kp / self.kp_init) / math.log(self.decay[0])
        return self.decays < math.floor(epoch / max(1, self.zero_epoch) * needed)

    def dial_back(self, epoch: int) -> bool:
        """Episodes stay short long after the last change: the controller got too weak."""
        return (
            bool(self.previous)
            and epoch - self.last_change > self.dialback_epochs
            and len(self.history["length"]) > 0
            and self.achieved < self.dialback_length
        )

    def update(self, epoch: int) -> bool:
        """Advance the state machine at the end of `epoch`; True when the gains changed (resample them)."""
        if self.active and epoch >= self.zero_epoch:
            self.upper = [0.0, 0.0, 0.0]
        elif self.ready(epoch) or self.behind(epoch):
            self.previous.append(list(self.upper))
            self.upper = [u * d for u, d in zip(self.upper, self.decay, strict=True)]
            self.decays += 1
            if self.upper[0] < self.zero_kp or self.upper[2] < self.zero_force:
                self.upper = [0.0, 0.0, 0.0]
        elif self.dial_back(epoch):
            kp, kv, force = self.previous.pop()
            self.upper = [kp * self.dialback_kp, kv, force]
            self.dialbacks += 1
        else:
            return False
        self.lower_gains = [u * r for u, r in zip(self.upper, self.lower, strict=True)]
        if self.lower_gains[0] < self.zero_lower_kp:
            self.lower_gains = [0.0, 0.0, 0.0]
        self.last_change = epoch
        for h in self.history.values():
            h.clear()
        return True

    def sample(self, num_worlds: int, device: torch.device, generator: torch.Generator | None = None) -> Gains:
        """Per-world, per-DoF gains uniform in [lower, upper]; all zero when any upper gain is zero."""
        if not self.active or min(self.upper) <= 0.0:
            return Gains.zeros(num_worlds, device)
        u = torch.rand(3, num_worlds, NDOF, generator=generator, device="cpu").to(device)
        kp, kv, force = (lo + (hi - lo) * x for lo, hi, x in zip(self.lower_gains, self.upper, u, strict=True))
        strength = torch.full((num_worlds, 1), self.kp / self.kp_init, device=device)
        return Gains(kp=kp, kv=kv, force=force, strength=strength)

    def state_dict(self) -> dict[str, Any]:
        keys = ("upper", "lower_gains", "previous", "last_change", "decays", "dialbacks", "achieved")
        state = {k: getattr(self, k) for k in keys}
        state["history"] = {k: list(v) for k, v in self.history.items()}
        return state

    def load_state_dict(self, state: dict[str, Any]) -> None:
        for k, v in state.items():
            if k != "history":
                setattr(self, k, v)
        for k, v in state["history"].items():
            self.history[k] = deque(v, maxlen=self.window)

    def log(self) -> dict[str, float]:
        out = {
            "kp": self.upper[0],
            "kv": self.upper[1],
            "force": self.upper[2],
            "kp_lower": self.lower_gains[0],
            "decays": float(self.decays),
            "dialbacks": float(self.dialbacks),
            "achieved_length": self.achieved,
        }
        out.update({f"gate_{k}": self._mean(k) for k in (*TERMS, "length")})
        return out


def exp_schedule(start: float, end: float, epoch: int, interval: int, final: int) -> float:
    """start * (end/start)^(k/K) with k = floor(epoch/interval), K = floor(final/interval), k <= K."""
    steps = max(1, final // max(1, interval))
    k = min(epoch // max(1, interval), steps)
    return start * (end / start) ** (k / steps)


@dataclass
class ManipTransSchedule:
    """Exponential schedules of the ManipTrans baseline; values are read with `values(epoch)`."""

    interval_epochs: int  # epochs between steps of the schedule (at timing_epochs)
    zero_epochs: int  # final values from max_epochs - this on (at timing_epochs)
    timing_epochs: int
    gravity: tuple[float, float]  # pseudo value g_bar: applied gravity = 9.81 - g_bar
    friction: tuple[float, float]
    eps_finger: tuple[float, float]  # m
    eps_pos: tuple[float, float]  # m
    eps_rot: tuple[float, float]  # rad
    max_epochs: int
    last: dict[str, float] = field(init=False, default_factory=dict)

    def __post_init__(self) -> None:
        self.interval = max(1, scaled(self.interval_epochs, self.max_epochs, self.timing_epochs))
        self.final = self.max_epochs - scaled(self.zero_epochs, self.max_epochs, self.timing_epochs)

    def values(self, epoch: int) -> dict[str, float]:
        v = {
            name: exp_schedule(*getattr(self, name), epoch, self.interval, self.final)
            for name in ("gravity", "friction", "eps_finger", "eps_pos", "eps_rot")
        }
        v["gravity"] = 9.81 - v["gravity"]
        return v

    def settled(self, epoch: int) -> bool:
        """Whether training now sees the final task: full gravity, final friction and thresholds."""
        return epoch >= self.final

    def update(self, epoch: int) -> bool:
        """True when the scheduled values changed."""
        v = self.values(epoch)
        changed = any(not math.isclose(v[k], self.last.get(k, math.nan)) for k in v)
        self.last = v
        return changed

    def state_dict(self) -> dict[str, Any]:
        return {"last": dict(self.last)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.last = dict(state["last"])

    def log(self) -> dict[str, float]:
        return dict(self.last)


def make_curriculum(
    curriculum: dict[str, Any], max_epochs: int, episode_steps: int
) -> VirtualControllerCurriculum | ManipTransSchedule | None:
    """The state machine of a method's `curriculum` node (plain values), or None for `type: none`."""
    c = dict(curriculum)
    kind = c.pop("type", None)
    if kind == "none":
        return None
    if kind == "virtual_controller":
        return typed(
            VirtualControllerCurriculum,
            {**c, "max_epochs": max_epochs, "episode_steps": episode_steps},
            "method.curriculum",
        )
    if kind == "maniptrans":
        return typed(ManipTransSchedule, {**c, "max_epochs": max_epochs}, "method.curriculum")
    raise SettingsError(f"method.curriculum.type '{kind}' is not one of {', '.join(CURRICULUM_TYPES)}")
