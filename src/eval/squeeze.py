"""Entry `python -m src.eval.squeeze [hand=..] [clip=..] eval.squeeze=[0,0.02,0.04,0.08]`: can this hand pair
lift this object at all? A scripted policy, no learning.

Each world follows the replayed retargeted fingers and wrists, except that both wrist targets are pushed
a fixed distance toward the object (horizontally, one distance per world), with the virtual controllers
off, as in evaluation. It prints, per distance, the ADD-AUC and how high the object ended up against the
demonstration's lift. If no distance lifts the object, no policy with these drives and friction is likely
to, whatever the rewards. Uses the hybrid action mode (wrist residuals, absolute fingers).
"""

from __future__ import annotations

import torch
from omegaconf import DictConfig

from src.app.env import make_env
from src.app.evaluation import rollout, score
from src.app.store import Store
from src.entry import stage_main
from src.errors import StageError


def squeeze_actions(env, distance: torch.Tensor) -> torch.Tensor:
    """Hybrid actions (E, 2A) for the step to the next frame: reference fingers, wrists moved `distance`
    (E,) metres toward the object's current position in the horizontal plane."""
    a_map, s = env.actions, env.read()
    nxt = (env.t + 1).clamp(max=env.T - 1)
    q_ref = env.task.q_ref_act[nxt]  # (E, 2, A)
    action = 2 * (q_ref - a_map.lower) / (a_map.upper - a_map.lower).clamp(min=1e-6) - 1  # absolute fingers
    action = torch.where(a_map.finger, action, torch.zeros_like(action))  # wrists at the reference
    toward = s.obj[:, None, :3] - s.wrist[..., :3]  # (E, 2, 3) world frame
    toward[..., 2] = 0.0
    toward = toward / toward.norm(dim=-1, keepdim=True).clamp(min=1e-6)
    # the wrist translation joints are the first three actuated joints of each side, along world x, y, z
    action[..., :3] = toward * distance[:, None, None] / a_map.scale[None, :, :3]
    return action.flatten(1)


def probe(env, distances: list[float]) -> dict[str, torch.Tensor]:
    """One evaluation episode per distance -> ADD-AUC (E,), final object height change (E,) and the demo's."""
    d = torch.tensor(distances, dtype=torch.float32, device=env.device)
    achieved, alive = rollout(env, lambda _obs: squeeze_actions(env, d))  # the evaluation's own episode loop
    s = score(achieved, alive, env.task.obj, env.task.part_points)
    return {
        "add_auc": s["add_auc"],
        "lift": achieved[:, -1, 2] - achieved[:, 0, 2],
        "demo_lift": env.task.obj[-1, 2] - env.task.obj[0, 2],
    }


@stage_main("squeeze", "scripted squeeze-and-follow probe: can the hands lift the object at all")
def main(cfg: DictConfig) -> None:
    distances = [float(x) for x in cfg.eval.squeeze]
    if not distances:
        raise StageError("eval.squeeze: expected a list of distances in metres, e.g. [0,0.04,0.08]")
    env = make_env(Store(cfg), len(distances))
    if env.actions.mode != "hybrid":
        raise StageError(f"method={cfg.method.name} uses actions.mode={env.actions.mode}; the probe needs hybrid")
    for sm in env.hand.sides:  # squeeze_actions relies on this order (src/sim/handmodel.py)
        if tuple(sm.actuated[:3]) != tuple(sm.wrist_trans):
            raise StageError(f"hand {cfg.hand.name}: the first actuated joints are not the wrist translations")
    out = probe(env, distances)
    for i, dist in enumerate(distances):
        print(
            f"squeeze={dist:.3f} m add_auc={out['add_auc'][i].item():.3f} "
            f"lift={out['lift'][i].item():.3f} m (demo {out['demo_lift'].item():.3f} m)",
            flush=True,
        )


if __name__ == "__main__":
    main()
