"""Kinematic retargeting of one robot hand side over a whole clip, as one batched optimisation.

Objective per frame t (x_t: the side's independent joints, wrist included; q_t = expand_mimic(x_t)):
    vector    w_vec * mean_i  huber(| (p_i(q_t) - p_o(q_t)) - s * (h_i,t - h_0,t) |)
              robot origin-to-target-link vectors against the human wrist-to-joint vectors scaled by the
              hand's `retarget.scaling` (dex-retargeting's vector objective, all targets of the hand yaml)
    position  mean_k w_k * huber(| p_k(q_t) - h_k,t |)
              robot keypoints against the unscaled human ones: the origin link against the wrist (w_wrist),
              fingertip targets against the human fingertips (w_tips), other targets (w_other). The vector
              term ignores where the hand is, so this term alone places the wrist translation; it keeps
              the (usually larger) robot hand where the human fingers were, so the fingers reach the object
plus, across frames, a smoothness term on x_{t+1} - x_t (instead of the reference's per-frame warm
start) and a weak prior toward the start (it fixes joints the targets do not determine). huber is
torch's smooth-L1 with beta = huber_delta (0.5 e^2 / delta below delta, e - delta / 2 above), as in
dex-retargeting, so weights carry over. Solved by `solver.levenberg_marquardt` (Gauss-Newton with the
Huber loss as iteratively reweighted least squares) within the joint limits.

Start: fingers at the middle of their range (like dex-retargeting's first frame) or at rest; the wrist from
the human wrist pose through the palm alignment of `wrist.py`.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import torch

from src.retarget import wrist as W
from src.retarget.fk import HandKinematics
from src.retarget.settings import JointGroups, RetargetSettings
from src.retarget.solver import LMResult, levenberg_marquardt
from src.sim.handmodel import HandModel, SideModel

TIP_NAMES = {16: "thumb", 17: "index", 18: "middle", 19: "ring", 20: "pinky"}


def huber(e: torch.Tensor, delta: float) -> tuple[torch.Tensor, torch.Tensor]:
    """Smooth-L1 of norms e (...) and its IRLS weight rho'(e) / e (...)."""
    small = e < delta
    rho = torch.where(small, 0.5 * e**2 / delta, e - 0.5 * delta)
    w = torch.where(small, torch.full_like(e, 1.0 / delta), 1.0 / e.clamp_min(1e-12))
    return rho, w


@dataclass
class SideProblem:
    """The retargeting problem of one side on one clip: frames, targets and weights, as tensors."""

    side: SideModel
    kin: HandKinematics
    vec_target: torch.Tensor  # (T, Nv, 3) scaled human wrist-to-joint vectors
    pos_target: torch.Tensor  # (T, F, 3) human positions for [origin, targets...]
    pos_weight: torch.Tensor  # (F,)
    settings: RetargetSettings

    @classmethod
    def build(
        cls,
        side: SideModel,
        joints: np.ndarray,
        scaling: float,
        settings: RetargetSettings,
        dtype: torch.dtype = torch.float64,
        device: str | torch.device = "cpu",
    ) -> SideProblem:
        r = side.retarget
        if len(r.human_idx) != len(r.target_links):
            raise ValueError(f"{side.mjcf.name}: retarget target_links and human_idx differ in length")
        kin = HandKinematics(side, (r.origin_link, *r.target_links), dtype=dtype, device=device)
        h = torch.as_tensor(np.asarray(joints, np.float64), dtype=dtype, device=device)  # (T, 21, 3)
        idx = torch.as_tensor(r.human_idx, device=device)
        vec = scaling * (h[:, idx] - h[:, :1])  # (T, Nv, 3)
        pos = torch.cat([h[:, :1], h[:, idx]], dim=1)  # (T, F, 3)
        pw = settings.position_weights
        kind = [pw.tips if i in TIP_NAMES else pw.other for i in r.human_idx]
        w = torch.as_tensor([pw.wrist, *kind], dtype=dtype, device=device)
        return cls(side=side, kin=kin, vec_target=vec, pos_target=pos, pos_weight=w, settings=settings)

    @property
    def num_frames(self) -> int:
        return self.vec_target.shape[0]

    def expand(self, x: torch.Tensor) -> torch.Tensor:
        """(T, A) -> (T, J) all joints."""
        return self.side.expand_mimic(x)

    def evaluate(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Data cost per frame (T,), gradient (T, A) and Gauss-Newton Hessian (T, A, A) at x (T, A)."""
        s = self.settings
        p, jac = self.kin.positions_and_jacobian(self.expand(x))  # (T, F, 3), (T, F, 3, A)
        r_vec = (p[:, 1:] - p[:, :1]) - self.vec_target  # (T, Nv, 3)
        j_vec = jac[:, 1:] - jac[:, :1]  # (T, Nv, 3, A)
        r_pos = p - self.pos_target  # (T, F, 3)
        rho_v, w_v = huber(r_vec.norm(dim=-1), s.huber_delta)  # (T, Nv)
        rho_p, w_p = huber(r_pos.norm(dim=-1), s.huber_delta)  # (T, F)
        nv, nf = r_vec.shape[1], r_pos.shape[1]
        c_v = s.vector_weight / nv
        c_p = self.pos_weight / nf  # (F,)
        cost = c_v * rho_v.sum(-1) + (c_p * rho_p).sum(-1)  # (T,)
        a_v, a_p = c_v * w_v, c_p * w_p  # (T, Nv), (T, F) per-residual least-squares weights
        g = torch.einsum("tn,tnc,tnca->ta", a_v, r_vec, j_vec) + torch.einsum("tf,tfc,tfca->ta", a_p, r_pos, jac)
        H = torch.einsum("tn,tnca,tncb->tab", a_v, j_vec, j_vec) + torch.einsum("tf,tfca,tfcb->tab", a_p, jac, jac)
        return cost, g, H

    def tip_errors(self, q: torch.Tensor) -> torch.Tensor:
        """(T, J) all joints -> (T, Nv) vector errors (m): |robot vector - scaled human vector| per target."""
        p = self.kin.positions(q)
        return ((p[:, 1:] - p[:, :1]) - self.vec_target).norm(dim=-1)

    def group_weights(self, values: JointGroups) -> torch.Tensor:
        """(A,) per independent joint, from a value per joint group."""
        table = values.as_dict()
        return torch.as_tensor([table[g] for g in self.side.groups], dtype=self.kin.dtype, device=self.kin.device)


def initial_guess(problem: SideProblem, joints: np.ndarray, wrist_quat: np.ndarray) -> tuple[torch.Tensor, float]:
    """(T, A) start: fingers at mid-range or rest, the wrist from the human wrist; and the alignment spread (deg)."""
    side, s, kin = problem.side, problem.settings, problem.kin
    T = problem.num_frames
    lo, hi = side.act_lower, side.act_upper
    if s.finger_init == "mid":
        fingers = np.where(np.isfinite(lo) & np.isfinite(hi), 0.5 * (lo + hi), side.rest_act)
    elif s.finger_init == "rest":
        fingers = side.rest_act
    else:
        raise ValueError(f"retarget.finger_init must be mid or rest, got '{s.finger_init}'")
    x = np.tile(fingers, (T, 1))  # (T, A)
    act = {n: i for i, n in enumerate(side.actuated)}
    rot_idx = [act[n] for n in side.wrist_rot]
    trans_idx = [act[n] for n in side.wrist_trans]
    x[:, rot_idx + trans_idx] = 0.0
    R_des, spread = W.base_rotations(joints, wrist_quat, side, s.wrist_init)  # (T, 3, 3)
    zero = torch.as_tensor(x, dtype=kin.dtype, device=kin.device)
    R0 = kin.frame_pose(side.expand_mimic(zero[:1]), side.retarget.origin_link)[0, :3, :3].cpu().numpy()
    axes = kin.chain.axes.cpu().numpy()[[side.joints.index(n) for n in side.wrist_rot]]  # (3, 3)
    x[:, rot_idx] = W.hinge_angles(R_des @ R0.T, axes)
    xt = torch.as_tensor(x, dtype=kin.dtype, device=kin.device)
    p_o = kin.positions(side.expand_mimic(xt))[:, 0]  # (T, 3) origin with zero slides
    x[:, trans_idx] = np.asarray(joints, np.float64)[:, 0] - p_o.cpu().numpy()
    return torch.as_tensor(np.clip(x, lo, hi), dtype=kin.dtype, device=kin.device), spread


@dataclass
class SideResult:
    qpos: np.ndarray  # (T, J) all joints, mimic filled
    x0: np.ndarray  # (T, A) the start
    tip_err: np.ndarray  # (T, Nv) m
    lm: LMResult
    alignment_spread_deg: float
    seconds: float


def retarget_side(
    side: SideModel,
    joints: np.ndarray,
    wrist_quat: np.ndarray,
    scaling: float,
    settings: RetargetSettings,
    device: str | torch.device = "cpu",
    dtype: torch.dtype = torch.float64,
) -> SideResult:
    """Retarget one side over all frames: joints (T, 21, 3), wrist_quat (T, 4) wxyz."""
    t0 = time.perf_counter()
    prob = SideProblem.build(side, joints, scaling, settings, dtype, device)
    x0, spread = initial_guess(prob, joints, wrist_quat)
    lo = torch.as_tensor(side.act_lower, dtype=dtype, device=device)
    hi = torch.as_tensor(side.act_upper, dtype=dtype, device=device)
    res = levenberg_marquardt(
        prob.evaluate, x0, lo, hi, prob.group_weights(settings.smooth), prob.group_weights(settings.prior), settings.lm
    )
    q = prob.expand(res.x)
    err = prob.tip_errors(q)
    return SideResult(
        qpos=q.cpu().numpy(),
        x0=x0.cpu().numpy(),
        tip_err=err.cpu().numpy(),
        lm=res,
        alignment_spread_deg=spread,
        seconds=time.perf_counter() - t0,
    )


def tip_error_table(side: SideModel, tip_err: np.ndarray) -> dict[str, dict[str, float]]:
    """Per fingertip target: mean and max vector error in mm (non-tip targets are left out)."""
    out = {}
    for i, h in enumerate(side.retarget.human_idx):
        if h in TIP_NAMES:
            e = tip_err[:, i] * 1000.0
            out[TIP_NAMES[h]] = {"mean_mm": float(e.mean()), "max_mm": float(e.max())}
    return out


def retarget_hand(
    hand: HandModel, demo: Mapping[str, np.ndarray], settings: RetargetSettings, device: str = "cpu"
) -> dict[str, SideResult]:
    """Both sides of `hand` on a demo's arrays (`<side>/joints`, `<side>/wrist_quat`)."""
    return {
        sm.side: retarget_side(
            sm, demo[f"{sm.side}/joints"], demo[f"{sm.side}/wrist_quat"], hand.retarget.scaling, settings, device
        )
        for sm in hand.sides
    }
