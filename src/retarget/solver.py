"""A box-constrained Levenberg-Marquardt solver for all T frames of one hand at once.

The unknowns are x (T, A): the independent joints of every frame. The data term is separable per frame
and arrives as a Gauss-Newton model (per-frame cost, gradient g_t (A,) and approximate Hessian H_t (A, A),
from `evaluate`); the solver adds two quadratic terms that it knows exactly:
    smoothness  0.5 * sum_t sum_a w_a (x_{t+1,a} - x_{t,a})^2      couples neighbouring frames
    prior       0.5 * sum_t sum_a p_a (x_{t,a} - x0_{t,a})^2        keeps redundant joints near the start
The normal equations of one step are then block tridiagonal (dense A x A blocks on the diagonal, diagonal
couplings between neighbours), i.e. a symmetric banded matrix of bandwidth A over T*A unknowns, solved
by conjugate gradients preconditioned with the diagonal blocks (all batched over frames, CPU or GPU).
Joint limits are handled with an active set (variables at a bound whose gradient pushes outward are
frozen for the step) and a projection of the step onto the box. The damping grows on a rejected step
and shrinks on an accepted one.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import torch

from src.retarget.settings import LMSettings

# evaluate(x (T, A)) -> per-frame data cost (T,), gradient (T, A), Gauss-Newton Hessian (T, A, A)
Evaluate = Callable[[torch.Tensor], tuple[torch.Tensor, torch.Tensor, torch.Tensor]]


@dataclass
class LMResult:
    x: torch.Tensor  # (T, A)
    cost: float
    iterations: int
    accepted: int
    history: list[float] = field(default_factory=list)


def quadratic_terms(
    x: torch.Tensor, x0: torch.Tensor, smooth: torch.Tensor, prior: torch.Tensor
) -> tuple[torch.Tensor, torch.Tensor]:
    """Smoothness + prior: cost per frame (T,) (pairs charged to the earlier frame) and gradient (T, A)."""
    d = x[1:] - x[:-1]  # (T-1, A)
    cost = 0.5 * (prior * (x - x0) ** 2).sum(-1)
    cost[:-1] += 0.5 * (smooth * d**2).sum(-1)
    grad = prior * (x - x0)
    grad[:-1] -= smooth * d
    grad[1:] += smooth * d
    return cost, grad


def solve_block_tridiagonal(
    diag: torch.Tensor, off: torch.Tensor, rhs: torch.Tensor, iterations: int = 8, tol: float = 1e-4
) -> torch.Tensor:
    """Solve M y = rhs for symmetric positive definite M with dense diagonal blocks `diag` (T, A, A) and
    diagonal couplings M[t, t+1] = M[t+1, t] = diag(off[t]) (T-1, A); rhs (T, A) -> y (T, A).

    Conjugate gradients preconditioned by the diagonal blocks (one batched Cholesky): every operation is
    batched over frames, so it runs the same on a GPU, and it avoids LAPACK's banded solver, whose many
    tiny BLAS calls are slow on a small CPU. The couplings are weak next to the blocks (smoothness against
    data), so a handful of iterations reach `tol` (relative residual).
    """
    inv = torch.cholesky_inverse(torch.linalg.cholesky(diag))  # (T, A, A): a matvec is cheaper than two solves

    def apply(y: torch.Tensor) -> torch.Tensor:
        out = (diag @ y[..., None])[..., 0]
        out[:-1] += off * y[1:]
        out[1:] += off * y[:-1]
        return out

    def precondition(r: torch.Tensor) -> torch.Tensor:
        return (inv @ r[..., None])[..., 0]

    y = precondition(rhs)
    if rhs.shape[0] == 1:
        return y
    r = rhs - apply(y)
    z = precondition(r)
    p = z.clone()
    rz = (r * z).sum()
    stop = tol * float(rhs.norm()) + 1e-300
    for _ in range(iterations):
        if float(r.norm()) <= stop:
            break
        Ap = apply(p)
        alpha = rz / (p * Ap).sum()
        y = y + alpha * p
        r = r - alpha * Ap
        z = precondition(r)
        rz_new = (r * z).sum()
        p = z + (rz_new / rz) * p
        rz = rz_new
    return y


def _step(
    g: torch.Tensor,
    H: torch.Tensor,
    x: torch.Tensor,
    lower: torch.Tensor,
    upper: torch.Tensor,
    smooth: torch.Tensor,
    prior: torch.Tensor,
    lam: float,
    floor: float,
) -> torch.Tensor:
    """One damped Gauss-Newton step (T, A) with the active joint-limit set frozen."""
    T, A = x.shape
    eps = 1e-9
    active = ((x <= lower + eps) & (g > 0)) | ((x >= upper - eps) & (g < 0))  # (T, A)
    deg = torch.full((T, 1), 2.0, dtype=x.dtype, device=x.device)
    deg[0] = deg[-1] = 1.0
    if T == 1:
        deg[:] = 0.0
    hd = torch.diagonal(H, dim1=-2, dim2=-1)  # (T, A)
    D = H + torch.diag_embed(lam * (hd + floor) + prior + deg * smooth)  # (T, A, A)
    free = (~active).to(x.dtype)
    D = D * free[:, :, None] * free[:, None, :] + torch.diag_embed(active.to(x.dtype))
    rhs = g * free
    off = -smooth * free[:-1] * free[1:]  # (T-1, A)
    return -solve_block_tridiagonal(D, off, rhs) * free


def levenberg_marquardt(
    evaluate: Evaluate,
    x0: torch.Tensor,
    lower: torch.Tensor,
    upper: torch.Tensor,
    smooth: torch.Tensor,
    prior: torch.Tensor,
    settings: LMSettings,
) -> LMResult:
    """Minimise sum_t data_t(x_t) + smoothness + prior over x (T, A) within [lower, upper] (A,).

    smooth (A,) and prior (A,) are the weights of the two quadratic terms; the prior pulls toward x0.
    """
    x_start = x0.clone()
    x = torch.minimum(torch.maximum(x0, lower), upper)

    def total(x: torch.Tensor) -> tuple[float, torch.Tensor, torch.Tensor]:
        c, g, H = evaluate(x)
        qc, qg = quadratic_terms(x, x_start, smooth, prior)
        return float((c + qc).sum()), g + qg, H

    cost, g, H = total(x)
    lam, accepted, history = settings.damping, 0, [cost]
    it = 0
    for it in range(1, settings.iterations + 1):  # noqa: B007 - `it` is reported after the loop
        step = _step(g, H, x, lower, upper, smooth, prior, lam, settings.damping_floor)
        x_new = torch.minimum(torch.maximum(x + step, lower), upper)
        cost_new, g_new, H_new = total(x_new)
        if cost_new < cost:
            improvement = (cost - cost_new) / max(cost, 1e-300)
            x, cost, g, H = x_new, cost_new, g_new, H_new
            accepted += 1
            history.append(cost)
            lam = max(lam * settings.damping_down, 1e-12)
            if improvement < settings.tol:
                break
        else:
            lam *= settings.damping_up
            if lam > settings.max_damping:
                break
    return LMResult(x=x, cost=cost, iterations=it, accepted=accepted, history=history)
