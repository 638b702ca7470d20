"""Curricula as small state machines whose state goes into checkpoints.

`VirtualControllerCurriculum` is Algorithm 1 of the paper (the `ours` method): the virtual object
controllers start strong and their gains decay by (phi_p, phi_v) whenever the running means of the
per-step episode rewards pass their thresholds; below a floor they are set to zero; once training has
used `hard_stop` of its budget (iterations or wall time, whichever is further) they are zero regardless.
As in the reference, gains are sampled per world and per DoF in [lower_ratio * gain, gain] after each
decay, there is a wait at the start and after each decay, and a decay also needs episodes that reach
(nearly) the end of the clip. With `pace`, a decay also happens whenever the gains are behind an even
schedule that reaches the floor at the hard stop, so a short budget ends in small steps, not a cliff.

`ManipTransSchedule` is the ManipTrans baseline: exponential schedules for gravity (0 -> 9.81), friction
(4 -> 1) and the early-termination error thresholds, stepped every `interval` of the training budget and
final from `final` of it on.

`NoCurriculum` keeps the object free (gains zero) and physics nominal.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Any

import torch

TERMS = ("task", "imitation", "bc", "contact")


@dataclass
class Gains:
    """Virtual controller gains per world and object DoF (6 base + hinge), mass-normalised (1/s^2, 1/s)."""

    kp: torch.Tensor  # (B, 7)
    kv: torch.Tensor  # (B, 7)
    strength: torch.Tensor  # (B, 1) kp relative to its initial value: scales gravity compensation


@dataclass
class VirtualControllerCurriculum:
    kp_init: float
    kv_init: float
    decay_kp: float = 0.9
    decay_kv: float = 0.9
    lower_ratio: float = 0.8
    thresholds: dict[str, float] = field(default_factory=lambda: {"task": 0.6})
    window: int = 30
    wait: int = 100  # iterations before the first decay
    gap: int = 40  # iterations between decays
    min_length_frac: float = 0.98  # mean episode length / clip length needed for a decay
    floor: float = 0.05  # kp below floor * kp_init -> zero
    hard_stop: float = 0.8  # fraction of the training budget after which gains are zero
    pace: bool = False  # also decay whenever behind the even pace that reaches the floor at hard_stop
    # state
    kp: float = field(init=False)
    kv: float = field(init=False)
    last_change: int = field(init=False, default=-(10**9))  # iteration of the last change
    decays: int = field(init=False, default=0)
    history: dict[str, deque] = field(init=False)

    def __post_init__(self) -> None:
        self.kp, self.kv = self.kp_init, self.kv_init
        self.history = {k: deque(maxlen=self.window) for k in (*TERMS, "length")}

    @property
    def active(self) -> bool:
        return self.kp > 0.0

    def settled(self, progress: float) -> bool:
        """Whether training now sees the final task: the controllers are off."""
        return not self.active

    def record(self, episode_means: dict[str, torch.Tensor], lengths: torch.Tensor, clip_len: int) -> None:
        """Append finished episodes: per-step mean reward of each term (E,) and lengths (E,)."""
        for k in TERMS:
            if k in episode_means:
                self.history[k].extend(episode_means[k].tolist())
        self.history["length"].extend((lengths.float() / clip_len).tolist())

    def ready(self, iteration: int) -> bool:
        """Would Algorithm 1 decay now: every tracked running mean above its threshold, waits respected."""
        if not self.active or iteration < self.wait or iteration - self.last_change < self.gap:
            return False
        for k, sigma in self.thresholds.items():
            h = self.history[k]
            if len(h) < self.window or sum(h) / len(h) < sigma:
                return False
        h = self.history["length"]
        return len(h) == self.window and sum(h) / len(h) >= self.min_length_frac

    def behind(self, progress: float) -> bool:
        """With `pace`: fewer decays so far than an even schedule from kp_init to the floor at hard_stop.

        Short budgets need this: gated decays every `gap` iterations may get only part of the way before
        the hard stop, which then drops the gains to zero in one step.
        """
        if not (self.pace and self.active and 0.0 < self.decay_kp < 1.0 and 0.0 < self.floor < 1.0):
            return False
        needed = math.log(self.floor) / math.log(self.decay_kp)  # decays from kp_init to the floor
        return self.decays < math.floor(progress / self.hard_stop * needed)

    def update(self, iteration: int, progress: float = 0.0) -> bool:
        """Advance the state machine; True when the gains changed (the caller resamples them).

        `progress` is the fraction of the training budget used so far.
        """
        if self.active and progress >= self.hard_stop:
            self.kp = self.kv = 0.0
        elif self.ready(iteration) or self.behind(progress):
            self.kp *= self.decay_kp
            self.kv *= self.decay_kv
            self.decays += 1
            if self.kp < self.floor * self.kp_init:
                self.kp = self.kv = 0.0
        else:
            return False
        self.last_change = iteration
        for h in self.history.values():
            h.clear()
        return True

    def sample(self, num_worlds: int, device: torch.device, generator: torch.Generator | None = None) -> Gains:
        """Per-world, per-DoF gains in [lower_ratio, 1] x the current gains."""
        u = torch.rand(num_worlds, 7, generator=generator, device="cpu").to(device)
        scale = self.lower_ratio + (1.0 - self.lower_ratio) * u
        kp, kv = self.kp * scale, self.kv * scale
        strength = torch.full((num_worlds, 1), self.kp / self.kp_init if self.kp_init else 0.0, device=device)
        return Gains(kp=kp, kv=kv, strength=strength)

    def state_dict(self) -> dict[str, Any]:
        return {
            "kp": self.kp,
            "kv": self.kv,
            "last_change": self.last_change,
            "decays": self.decays,
            "history": {k: list(v) for k, v in self.history.items()},
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.kp, self.kv = state["kp"], state["kv"]
        self.last_change, self.decays = state["last_change"], state["decays"]
        for k, v in state["history"].items():
            self.history[k] = deque(v, maxlen=self.window)

    def log(self) -> dict[str, float]:
        return {"curriculum/kp": self.kp, "curriculum/kv": self.kv, "curriculum/decays": float(self.decays)}


def exp_schedule(start: float, end: float, progress: float, interval: float, final: float) -> float:
    """start * (end/start)^(k/K) with k = floor(progress/interval), K = floor(final/interval), k <= K."""
    steps = max(1, int(final / interval + 1e-9))
    k = min(int(progress / interval + 1e-9), steps)
    return start * (end / start) ** (k / steps)


@dataclass
class ManipTransSchedule:
    """Exponential schedules of the ManipTrans baseline; values are read with `values(iteration)`."""

    final: float = 0.7  # fraction of the training budget at which the final values are reached
    interval: float = 0.1  # fraction of the budget between steps of the schedule
    gravity: tuple[float, float] = (9.81, 0.005)  # pseudo value g_bar: applied gravity = 9.81 - g_bar
    friction: tuple[float, float] = (4.0, 1.0)
    eps_finger: tuple[float, float] = (0.1, 0.05)  # m
    eps_pos: tuple[float, float] = (0.1, 0.03)  # m
    eps_rot: tuple[float, float] = (1.57, 0.52)  # rad
    last: dict[str, float] = field(init=False, default_factory=dict)

    def values(self, progress: float) -> dict[str, float]:
        v = {
            name: exp_schedule(*getattr(self, name), progress, self.interval, self.final)
            for name in ("gravity", "friction", "eps_finger", "eps_pos", "eps_rot")
        }
        v["gravity"] = 9.81 - v["gravity"]
        return v

    def settled(self, progress: float) -> bool:
        """Whether training now sees the final task: full gravity, final friction and thresholds."""
        return progress >= self.final - 1e-9

    def update(self, iteration: int, progress: float = 0.0) -> bool:
        """True when the scheduled values changed."""
        v = self.values(progress)
        changed = any(not math.isclose(v[k], self.last.get(k, math.nan)) for k in v)
        self.last = v
        return changed

    def state_dict(self) -> dict[str, Any]:
        return {"last": dict(self.last)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.last = dict(state["last"])

    def log(self) -> dict[str, float]:
        return {f"curriculum/{k}": v for k, v in self.last.items()}
