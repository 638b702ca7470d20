"""Entry `python -m src.eval.touch [hand=...] [clip=...]`: where the retargeted hands touch the object, frame by
frame with the object pinned at the demonstration's pose (no physics), against the demonstration's contacts.

For the kinematic solve (`qpos_kin` of the retarget artifact) and for the joints after the object-aware replay
(`qpos`, what training imitates), on C MuJoCo:
    slots         the demonstration's contact slots a frame: (hand, part, link) pairs the contact stage assigned
                  demonstrated contact points to (the contacts artifact's `valid`)
    gap           per slot, the signed distance (mm) between the link's collision geoms and the part's
                  (mj_geomDistance, capped at 0.2 m; negative: inside)
    touching      slots with a gap of at most 2 mm; `within` the share of slots with a gap in [-5, +2] mm;
                  `beyond 10` the share further than 10 mm
    penetration   per frame and hand link, how deep the link is inside either part (mm); the p95 over the
                  (frame, link) pairs that are inside
The bars of a retargeting that grasps where the human grasped (the retargeting issue): median gap <= 2 mm,
>= 60 % within -5..+2 mm, <= 10 % beyond 10 mm, penetration p95 <= 10 mm. The last line printed is the JSON
of the figures, in `<paths.outputs>/touch/`.
"""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np
from omegaconf import DictConfig

from src.app.env import scene_model
from src.app.store import Store
from src.artifacts import SIDES, atomic_file
from src.entry import stage_main
from src.eval.terms import body_geoms, distance
from src.sim.layout import PARTS, initial_qpos, object_states


def collision_geoms(model: mujoco.MjModel, body: str) -> list[int]:
    """The colliding geoms of `body` (by name)."""
    return body_geoms(model, model.body(body).id)


def touch_figures(model: mujoco.MjModel, states: np.ndarray, valid: dict[str, np.ndarray], links: dict) -> dict:
    """states (T, nq) with the object pinned; valid[side] (T, 2, K) the demonstration's slots; links[side] the
    K collision bodies (scene names) -> the figures of the module docstring."""
    data = mujoco.MjData(model)
    parts = [collision_geoms(model, f"object/{p}") for p in PARTS]
    link_geoms = {s: [collision_geoms(model, b) for b in links[s]] for s in SIDES}
    gaps, depth, slots = [], [], []
    for t, q in enumerate(states):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        n = 0
        for s in SIDES:
            for k, geoms in enumerate(link_geoms[s]):
                if not geoms:
                    continue
                d = [distance(model, data, geoms, part) for part in parts]
                if min(d) < 0:
                    depth.append(-min(d))
                for p in range(len(PARTS)):
                    if valid[s][t, p, k]:
                        gaps.append(d[p])
                        n += 1
        slots.append(n)
    g = 1000.0 * np.asarray(gaps)
    touching = float((g <= 2.0).sum()) / max(1, len(states))
    return {
        "frames": len(states),
        "slots_per_frame": float(np.mean(slots)),
        "touching_per_frame": touching,
        "median_gap_mm": float(np.median(g)) if g.size else float("nan"),
        "within_-5_2_mm": float(((g >= -5.0) & (g <= 2.0)).mean()) if g.size else float("nan"),
        "beyond_10_mm": float((g > 10.0).mean()) if g.size else float("nan"),
        "penetration_p95_mm": float(np.percentile(1000.0 * np.asarray(depth), 95)) if depth else 0.0,
    }


def line(what: str, f: dict) -> str:
    return (
        f"{what}: {f['touching_per_frame']:.1f} of {f['slots_per_frame']:.1f} slots a frame within 2 mm; "
        f"median gap {f['median_gap_mm']:.1f} mm; {100 * f['within_-5_2_mm']:.0f} % within -5..+2 mm, "
        f"{100 * f['beyond_10_mm']:.0f} % beyond 10 mm; penetration p95 {f['penetration_p95_mm']:.1f} mm"
    )


@stage_main("touch", "where the retargeted hands touch the object (pinned) against the demonstration's contacts")
def main(cfg: DictConfig) -> Path:
    store = Store(cfg)
    demo, retarget, contacts, hand = store.demo(), store.retarget(), store.contacts(), store.hand()
    model, layout = scene_model(store)
    obj = object_states(demo)  # (T, 8)
    valid = {s: np.asarray(contacts[f"{s}/valid"]) for s in SIDES}  # (T, 2, K)
    links = {sm.side: [f"{sm.side}/{b}" for b in sm.collision_bodies] for sm in hand.sides}
    out = {"hand": cfg.hand.name, "clip": cfg.clip.name}
    for key, what in (("qpos_kin", "kinematic solve"), ("qpos", "after the replay")):
        q = np.stack([np.asarray(retarget[f"{s}/{key}"]) for s in SIDES], axis=1)  # (T, 2, J)
        out[key] = touch_figures(model, initial_qpos(model, layout, q, obj), valid, links)
        print(line(what, out[key]), flush=True)
    path = Path(cfg.paths.outputs) / "touch" / f"{cfg.hand.name}-{cfg.clip.name}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_file(path) as f:
        f.write(json.dumps(out, indent=1))
    return path


if __name__ == "__main__":
    main()
