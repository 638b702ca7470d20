"""The retarget stage: demo in, the `retarget` artifact's arrays out (kinematic solution + replay + metrics).

`provenance` names what the artifact depends on (hand config, retarget settings, physics settings, the
demo's key) and `build` makes it; the artifact store (`src.app.store`) decides where it lives and when it
is rebuilt.
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import torch

from src.artifacts import SIDES, Artifact, Provenance
from src.data.demo import object_xml as demo_object_xml
from src.errors import StageError
from src.retarget import replay as R
from src.retarget.kinematic import SideProblem, retarget_side, tip_error_table
from src.retarget.settings import RetargetSettings
from src.sim.backends import resolve_backend
from src.sim.handmodel import HandModel
from src.sim.layout import initial_qpos, object_states
from src.sim.settings import SimSettings
from src.sim.world import compile_scene

log = logging.getLogger("retarget")
# Settings that change where or how fast, not what: kept out of the provenance key.
NOT_KEYED_RETARGET = ("device", "threads", "demo")
NOT_KEYED_SIM = ("name", "backend", "warp")  # the replay sizes its own Warp buffers


def resolve_device(name: str) -> torch.device:
    if name in ("auto", None):
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    return torch.device(name)


@contextlib.contextmanager
def torch_threads(n: int | None) -> Iterator[None]:
    """Run with `n` torch CPU threads, restoring the previous number afterwards."""
    before = torch.get_num_threads()
    if n:
        torch.set_num_threads(int(n))
    try:
        yield
    finally:
        torch.set_num_threads(before)


def object_xml(demo: Artifact) -> Path:
    path = demo_object_xml(demo)
    if not path.is_file():
        raise StageError(f"{demo.path}: its object asset {path} is missing; rebuild the demo")
    return path


def provenance(hand_config: dict[str, Any], settings: RetargetSettings, sim: SimSettings, demo: Artifact) -> Provenance:
    """What a retarget artifact depends on; `hand_config` is the `hand` config node as plain values."""
    r = {k: v for k, v in dataclasses.asdict(settings).items() if k not in NOT_KEYED_RETARGET}
    physics = {k: v for k, v in dataclasses.asdict(sim).items() if k not in NOT_KEYED_SIM}
    return Provenance("retarget", {"hand": hand_config, "retarget": r, "sim": physics}, {"demo": demo.key})


def _mm(x: np.ndarray) -> dict[str, float]:
    return {"mean": float(np.mean(x) * 1000), "max": float(np.max(x) * 1000)}


def build(
    s: RetargetSettings, sim: SimSettings, hand: HandModel, demo: Artifact
) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """Run both steps; return the artifact's arrays and its meta (names and metrics)."""
    device = resolve_device(s.device)
    t0 = time.perf_counter()
    with torch_threads(s.threads):
        kin = {
            sm.side: retarget_side(
                sm, demo[f"{sm.side}/joints"], demo[f"{sm.side}/wrist_quat"], hand.retarget.scaling, s, device
            )
            for sm in hand.sides
        }
    t_kin = time.perf_counter() - t0
    q_kin = np.stack([kin[side].qpos for side in SIDES], axis=1)  # (T, 2, J)
    obj = object_states(demo)  # (T, 8)
    model, layout = compile_scene(hand, object_xml(demo), sim)
    backend = s.replay.backend_for(sim.backend)
    q_rep, t_rep = R.replay(hand, model, layout, q_kin, obj, s.replay.steps, backend, s.replay.wrist_gain_scale)
    before = R.penetration(model, initial_qpos(model, layout, q_kin, obj))
    after_states = initial_qpos(model, layout, q_rep, obj)
    after = R.penetration(model, after_states)
    frames = R.read_frames(hand, model, after_states)
    tracking, t_track = {}, 0.0
    if s.tracking:
        t1 = time.perf_counter()
        free_model, free_layout = compile_scene(hand, None, sim)
        tracking = R.tracking(hand, free_model, free_layout, q_kin, sim.substeps)
        t_track = time.perf_counter() - t1
    arrays, meta = {}, {"names": {}, "metrics": {}}
    with torch_threads(s.threads):
        for sm in hand.sides:
            side, k, f = sm.side, kin[sm.side], frames[sm.side]
            arrays.update(
                {
                    f"{side}/qpos_kin": k.qpos.astype(np.float32),
                    f"{side}/qpos": f.qpos.astype(np.float32),
                    f"{side}/keypoints": f.keypoints.astype(np.float32),
                    f"{side}/wrist_pose": f.wrist_pose.astype(np.float32),
                    f"{side}/link_pos": f.link_pos.astype(np.float32),
                }
            )
            prob = SideProblem.build(sm, demo[f"{side}/joints"], hand.retarget.scaling, s)
            err_rep = prob.tip_errors(torch.as_tensor(f.qpos, dtype=torch.float64)).numpy()
            tips = [i for i, h in enumerate(sm.retarget.human_idx) if 16 <= h <= 20]
            meta["names"][side] = {
                "joints": list(sm.joints),
                "keypoints": list(sm.keypoint_sites),
                "links": list(sm.collision_bodies),
                "wrist_site": sm.wrist_site,
            }
            meta["metrics"][side] = {
                "tip_error_mm": _mm(k.tip_err[:, tips]),
                "tip_error_per_finger_mm": tip_error_table(sm, k.tip_err),
                "tip_error_after_replay_mm": _mm(err_rep[:, tips]),
                "penetration_before_mm": _mm(before[side]),
                "penetration_after_mm": _mm(after[side]),
                "tracking": tracking.get(side, {}),
                "optimiser": {
                    "iterations": k.lm.iterations,
                    "accepted": k.lm.accepted,
                    "cost_start": k.lm.history[0],
                    "cost_end": k.lm.cost,
                    "seconds": k.seconds,
                },
                "wrist_alignment_spread_deg": k.alignment_spread_deg,
            }
    meta["seconds"] = {"kinematic": t_kin, "replay": t_rep, "tracking": t_track}
    meta["device"] = str(device)
    meta["replay_backend"] = resolve_backend(backend)
    meta["fps"] = demo.meta.get("fps")
    meta["clip"] = demo.meta.get("clip")
    return arrays, meta


def summary(meta: dict[str, Any]) -> str:
    """A few lines with the figures the stage reports."""
    lines = []
    for side in SIDES:
        m = meta["metrics"][side]
        fingers = ", ".join(f"{n} {v['mean_mm']:.1f}" for n, v in m["tip_error_per_finger_mm"].items())
        tr = m["tracking"]
        lines.append(
            f"{side}: fingertip error {m['tip_error_mm']['mean']:.1f} mm mean / {m['tip_error_mm']['max']:.1f} max "
            f"({fingers}); after replay {m['tip_error_after_replay_mm']['mean']:.1f} mm; penetration max "
            f"{m['penetration_before_mm']['max']:.1f} -> {m['penetration_after_mm']['max']:.1f} mm; "
            + (f"tracking tips {tr['tip_mean_mm']:.1f} mean / {tr['tip_max_mm']:.1f} max mm" if tr else "no tracking")
        )
    s = meta["seconds"]
    lines.append(f"time: kinematic {s['kinematic']:.2f} s, replay {s['replay']:.2f} s, tracking {s['tracking']:.2f} s")
    return "\n".join(lines)
