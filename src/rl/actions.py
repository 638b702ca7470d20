"""Policy actions in [-1, 1] -> PD targets of the independent joints (paper appendix "Hybrid Action Outputs").

Modes (one per action dimension group: wrist translation, wrist rotation, fingers):
    hybrid      wrist = q_ref + s_T a (translation) / q_ref + s_R a (rotation), within the clip's wrist range +-
                the margin (`wrist_limits: clip`, the reference) or the joint limits (`joint`); fingers
                absolute in their limits
    absolute    every joint absolute: lower + (upper - lower)(a + 1)/2, wrist limits = the clip's range + margin
    residual    q_ref + a (upper - q_ref) for a >= 0, q_ref + a (q_ref - lower) for a < 0, wide wrist limits
    kinematic   the action is ignored: targets = q_ref (the kinematic-retargeting baseline)
q_ref are the replayed retargeted joints of the frame the step moves to. Targets are clamped to the joint
limits; mimic joints follow their parents through the model's coupling constraints.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from src.rl.settings import ACTION_MODES, WRIST_LIMITS
from src.sim.handmodel import HandModel


@dataclass
class ActionMap:
    mode: str
    lower: torch.Tensor  # (2, A) joint limits of the actuated joints
    upper: torch.Tensor  # (2, A)
    wide_lower: torch.Tensor  # (2, A) limits for absolute/residual: wrist from the clip's range + margin
    wide_upper: torch.Tensor  # (2, A)
    scale: torch.Tensor  # (2, A) residual scale per joint (hybrid): s_T, s_R on the wrist, 0 on fingers
    finger: torch.Tensor  # (2, A) bool
    hybrid_lower: torch.Tensor  # (2, A) the hybrid targets' clamp: the wide limits or the joint limits
    hybrid_upper: torch.Tensor  # (2, A)

    @classmethod
    def build(
        cls,
        hand: HandModel,
        q_ref_act: torch.Tensor,
        mode: str,
        trans_scale: float,
        rot_scale: float,
        margin: tuple[float, float],
        wrist_limits: str = "clip",
    ) -> ActionMap:
        """q_ref_act (T, 2, A) gives the clip's wrist range for the wide limits."""
        if mode not in ACTION_MODES:
            raise ValueError(f"env.actions.mode '{mode}' is not one of {', '.join(ACTION_MODES)}")
        if wrist_limits not in WRIST_LIMITS:
            raise ValueError(f"env.actions.wrist_limits '{wrist_limits}' is not one of {', '.join(WRIST_LIMITS)}")
        dev = q_ref_act.device
        t = lambda x: torch.as_tensor(x, dtype=torch.float32, device=dev)  # noqa: E731
        lower = torch.stack([t(sm.act_lower) for sm in hand.sides])
        upper = torch.stack([t(sm.act_upper) for sm in hand.sides])
        kind = torch.zeros_like(lower, dtype=torch.long)  # 0 finger, 1 wrist translation, 2 wrist rotation
        for i, sm in enumerate(hand.sides):
            for j, name in enumerate(sm.actuated):
                kind[i, j] = 1 if name in sm.wrist_trans else 2 if name in sm.wrist_rot else 0
        scale = torch.where(kind == 1, trans_scale, torch.where(kind == 2, rot_scale, 0.0)).float()
        pad = torch.where(kind == 1, margin[0], margin[1]).float()
        lo_clip, hi_clip = q_ref_act.amin(0) - pad, q_ref_act.amax(0) + pad
        wide_lower = torch.where(kind == 0, lower, torch.maximum(lower, lo_clip))
        wide_upper = torch.where(kind == 0, upper, torch.minimum(upper, hi_clip))
        clip = wrist_limits == "clip"
        return cls(
            mode,
            lower,
            upper,
            wide_lower,
            wide_upper,
            scale,
            kind == 0,
            wide_lower if clip else lower,
            wide_upper if clip else upper,
        )

    def targets(self, action: torch.Tensor, q_ref: torch.Tensor) -> torch.Tensor:
        """action (B, 2, A) in [-1, 1], q_ref (B, 2, A) -> PD targets (B, 2, A)."""
        a = action.clamp(-1.0, 1.0)
        if self.mode == "kinematic":
            out = q_ref
        elif self.mode == "hybrid":
            absolute = self.lower + (self.upper - self.lower) * (a + 1.0) * 0.5
            wrist = torch.minimum(torch.maximum(q_ref + self.scale * a, self.hybrid_lower), self.hybrid_upper)
            out = torch.where(self.finger, absolute, wrist)
        elif self.mode == "absolute":
            out = self.wide_lower + (self.wide_upper - self.wide_lower) * (a + 1.0) * 0.5
        else:  # residual
            up, lo = self.wide_upper - q_ref, q_ref - self.wide_lower
            out = q_ref + torch.where(a >= 0, a * up, a * lo)
        return torch.minimum(torch.maximum(out, self.lower), self.upper)
