"""The contact stage end to end: demo + retarget artifact in, `contacts` artifact out.

`ensure_contacts(cfg)` reuses `<paths.cache>/contacts/<hand>/<clip>-<key>.npz` when its provenance (the
contact settings, the demo's and the retarget artifact's keys) is current, else rebuilds it.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig

from src import artifacts
from src.artifacts import SIDES, Artifact, Provenance
from src.contact import approx as A
from src.data.demo import pose_parts
from src.errors import StageError
from src.retarget.pipeline import _plain, artifact_path, clip_name, demo_path, ensure_retarget

log = logging.getLogger("contact")


def posed_parts(demo: Artifact) -> np.ndarray:
    """(T, N, P, 3) world surface points of both parts at every frame (src.data.demo.pose_parts)."""
    f = lambda a: torch.as_tensor(np.asarray(a), dtype=torch.float64)  # noqa: E731
    pts = pose_parts(f(demo["obj_pos"]), f(demo["obj_quat"]), f(demo["obj_hinge"]), f(demo["part_points"]))
    return pts.numpy()


def raw_contacts(demo: Artifact, side: str, gamma: float, max_points: int) -> tuple[list, str]:
    """Per-frame raw contact points and parts of one hand, and which source they came from."""
    T = demo["obj_pos"].shape[0]
    given, given_part = demo.get(f"{side}/contacts"), demo.get(f"{side}/contact_part")
    if given is not None and given_part is not None:
        return [A.frame_contacts_given(given[t], given_part[t], max_points) for t in range(T)], "source contacts"
    verts = demo.get(f"{side}/verts")
    if verts is None:
        raise StageError(
            f"{demo.path}: '{side}/verts' (hand surface) and '{side}/contacts' are both missing; the contact "
            "approximation needs one of them (ARCTIC: process with --export_verts)"
        )
    parts = posed_parts(demo)
    return [A.frame_contacts_from_verts(parts[t], verts[t], gamma, max_points) for t in range(T)], "hand surface"


def build(cfg: DictConfig, demo: Artifact, retarget: Artifact) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    gamma, max_points = float(cfg.contact.gamma), int(cfg.contact.max_points)
    t0 = time.perf_counter()
    arrays, meta = {}, {"counts": {}, "source": {}, "links": {}}
    for side in SIDES:
        raw, source = raw_contacts(demo, side, gamma, max_points)
        pos, valid, counts = A.contact_tensor(raw, retarget[f"{side}/link_pos"], demo["obj_pos"], demo["obj_quat"])
        arrays[f"{side}/pos"] = pos.astype(np.float32)
        arrays[f"{side}/valid"] = valid
        meta["source"][side] = source
        meta["links"][side] = retarget.meta.get("names", {}).get(side, {}).get("links")
        meta["counts"][side] = {
            "raw_points_per_part_mean": counts.mean(0).tolist(),
            "frames_with_contact_per_part": (counts > 0).sum(0).tolist(),
            "valid_pairs_per_part_mean": valid.sum(-1).mean(0).tolist(),
        }
    meta["seconds"] = time.perf_counter() - t0
    meta["gamma"], meta["max_points"] = gamma, max_points
    return arrays, meta


def ensure_contacts(cfg: DictConfig) -> Path:
    """The path of a current `contacts` artifact for (cfg.hand, cfg.clip), built (with its inputs) if needed."""
    retarget = artifacts.load(ensure_retarget(cfg), "retarget")
    demo = artifacts.load(demo_path(cfg), "demo")
    prov = Provenance("contact", {"contact": _plain(cfg.contact)}, {"demo": demo.key, "retarget": retarget.key})
    path = artifact_path(cfg, "contacts", str(cfg.hand.name), clip_name(cfg, demo), prov.key)
    if artifacts.load_if_current(path, "contacts", prov.key) is not None:
        log.info("contacts %s are current", path)
        return path
    arrays, meta = build(cfg, demo, retarget)
    artifacts.save(path, "contacts", arrays, prov, meta)
    for side in SIDES:
        c = meta["counts"][side]
        log.info(
            "%s (%s): contact points per frame bottom %.1f top %.1f; frames in contact %s; valid (part, link) "
            "pairs per frame %.2f / %.2f",
            side,
            meta["source"][side],
            *c["raw_points_per_part_mean"],
            c["frames_with_contact_per_part"],
            *c["valid_pairs_per_part_mean"],
        )
    log.info("contacts in %.2f s", meta["seconds"])
    return path
