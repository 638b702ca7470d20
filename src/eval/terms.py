"""Entry `python -m src.eval.terms [hand=...] [clip=...] [method=...]`: the reward terms that the kinematic
replay of the retargeted joints (PD targets = the replayed joints, `env.actions.mode=kinematic`, as the
`kinematic` method) earns under the method's training conditions, on C MuJoCo.

The virtual controller holds the curriculum's first gains (drawn per world as in training), the early reset
is off so that every world plays the whole clip, and each step's terms are averaged over the worlds: task,
imitation, BC and contact as the training log writes them (unweighted); the (hand, part, link) contact slots
that the demonstration, the replay and both have; `gap_mm`, the median distance between the replayed link and
the object part over the demonstration's contact slots (first world, mj_geomDistance); the object's position
error; and the running mean of the task reward that the early reset compares with `env.terminations.early_task`.
The last lines compare the weighted means with the curriculum's decay thresholds: a gate the replay itself
stays under is one the policy must learn to pass. The last line printed is the CSV of the steps, in
`<paths.outputs>/terms/`.
"""

from __future__ import annotations

import csv
import logging
from pathlib import Path

import mujoco
import numpy as np
import torch
from omegaconf import DictConfig

from src.app.config import plain
from src.app.env import make_env
from src.app.store import Store
from src.entry import stage_main
from src.rl.conditions import Conditions
from src.rl.curriculum import VirtualControllerCurriculum, make_curriculum

log = logging.getLogger("terms")

WORLDS = 4
TERMS = ("task", "imitation", "bc", "contact")
COLUMNS = ("step", *TERMS, "slots_demo", "slots_replay", "slots_both", "gap_mm", "err_pos", "running_task")


def slot_geoms(model: mujoco.MjModel, contacts: torch.Tensor) -> list[tuple[tuple[int, ...], list[int], list[int]]]:
    """Per (side, part, link) slot of the contact sensors (2, N, K, 7): its index and the colliding geoms of the
    object part's body and of the link's body."""
    sensor_of = {int(a): i for i, a in enumerate(model.sensor_adr)}

    def geoms(body: int) -> list[int]:
        return [
            g
            for g in range(model.ngeom)
            if model.geom_bodyid[g] == body and model.geom_contype[g] | model.geom_conaffinity[g]
        ]

    out = []
    for slot in np.ndindex(*contacts.shape[:3]):
        sid = sensor_of[int(contacts[slot][0])]
        out.append((slot, geoms(int(model.sensor_objid[sid])), geoms(int(model.sensor_refid[sid]))))
    return out


def gap_mm(model: mujoco.MjModel, data: mujoco.MjData, slots: list, demo: np.ndarray, reach: float = 0.2) -> float:
    """Median over the slots the demonstration has in contact (demo (2, N, K) bool) of the signed distance (mm)
    between the link's and the part's geoms in `data` (capped at `reach` m); NaN when there is none."""
    fromto = np.zeros(6)
    d = [
        min(mujoco.mj_geomDistance(model, data, a, b, reach, fromto) for a in part for b in link)
        for slot, part, link in slots
        if demo[slot] and part and link
    ]
    return 1000.0 * float(np.median(d)) if d else float("nan")


@torch.no_grad()
def replay_terms(
    store: Store, worlds: int = WORLDS
) -> tuple[list[dict[str, float]], VirtualControllerCurriculum | None]:
    """One replayed episode per world under the training conditions: per step the world means of COLUMNS."""
    cfg = store.cfg
    if cfg.env.actions.mode != "kinematic" or cfg.sim.backend != "cpu":
        raise ValueError("replay_terms needs env.actions.mode=kinematic and sim.backend=cpu (main sets both)")
    env = make_env(store, worlds, "cpu")
    curriculum = make_curriculum(plain(cfg.method.curriculum), int(cfg.rl.max_epochs), env.T - 1)
    gains = None
    if isinstance(curriculum, VirtualControllerCurriculum):
        gains = curriculum.sample(worlds, env.device, torch.Generator().manual_seed(int(cfg.seed)))
    env.set_conditions(Conditions(gains=gains, early_reset=False))
    env.reset(torch.ones(worlds, dtype=torch.bool))
    zeros = torch.zeros(worlds, env.act_dim)
    model = env.backend.model
    data, slots = mujoco.MjData(model), slot_geoms(model, env.layout.contacts)
    rows = []
    for step in range(1, env.T):
        _, _, done, info = env.step(zeros, auto_reset=False)
        s, demo = env.read(), env.task.contact_valid[env.t.clamp(max=env.T - 1)]  # (B, 2, N, K) each
        row = {"step": float(step), **{k: info[k].mean().item() for k in TERMS}}
        row.update(
            slots_demo=demo.float().sum((1, 2, 3)).mean().item(),
            slots_replay=s.contact_valid.float().sum((1, 2, 3)).mean().item(),
            slots_both=(s.contact_valid & demo).float().sum((1, 2, 3)).mean().item(),
            gap_mm=_world0_gap(env, model, data, slots, demo[0].cpu().numpy()),
            err_pos=info["err_pos"].mean().item(),
            running_task=(env.ep_sums[:, 0] / env.steps.clamp(min=1)).mean().item(),
        )
        rows.append(row)
        if done.all():
            break
    return rows, curriculum if isinstance(curriculum, VirtualControllerCurriculum) else None


def _world0_gap(env, model: mujoco.MjModel, data: mujoco.MjData, slots: list, demo: np.ndarray) -> float:
    data.qpos[:] = env.backend.qpos[0].cpu().numpy()
    mujoco.mj_forward(model, data)
    return gap_mm(model, data, slots, demo)


@stage_main("terms", "reward terms of the kinematic replay under a method's training conditions")
def main(cfg: DictConfig) -> Path:
    cfg.env.actions.mode = "kinematic"  # PD targets = the replayed retargeted joints (hybrid: 0 = mid-range fingers)
    cfg.sim.backend = "cpu"  # a few worlds; C MuJoCo also measures the gaps
    store = Store(cfg)
    rows, curriculum = replay_terms(store)
    every = max(1, len(rows) // 10)
    print("  ".join(f"{c:>12}" for c in COLUMNS))
    for row in rows[::every] + rows[-1:]:
        print("  ".join(f"{row[c]:12.4f}" for c in COLUMNS))
    means = {c: float(np.nanmean([r[c] for r in rows])) for c in COLUMNS}  # gap_mm: steps with demo contact
    print("mean " + "  ".join(f"{c}={means[c]:.4f}" for c in COLUMNS[1:]))
    weights = plain(cfg.env.rewards.weights)
    if curriculum is not None:
        for k in TERMS:
            weighted = float(weights.get(k, 0.0)) * means[k]
            need = curriculum.thresholds[k]
            verdict = "passes" if weighted >= need else f"stays under it ({need / max(weighted, 1e-12):.1f}x short)"
            print(f"gate {k}: weighted mean {weighted:.4f} a step against the threshold {need}: the replay {verdict}")
    out = Path(cfg.paths.outputs) / "terms" / f"{cfg.hand.name}-{cfg.clip.name}-{cfg.method.name}.csv"
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".tmp")
    with tmp.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    tmp.replace(out)
    return out


if __name__ == "__main__":
    main()
