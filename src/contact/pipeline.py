"""The contact stage: demo + retarget artifact in, the `contacts` artifact's arrays out.

`provenance` names what it depends on (the contact settings, the demo's and the retarget artifact's keys)
and `build` makes it; the artifact store (`src.app.store`) decides where it lives and when it is rebuilt.
"""

from __future__ import annotations

import dataclasses
import logging
import time
from typing import Any

import numpy as np

from src.artifacts import SIDES, Artifact, Provenance
from src.contact import approx as A
from src.contact.settings import ContactSettings
from src.data.demo import posed_parts
from src.errors import StageError

log = logging.getLogger("contact")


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


def provenance(settings: ContactSettings, demo: Artifact, retarget: Artifact) -> Provenance:
    return Provenance(
        "contact", {"contact": dataclasses.asdict(settings)}, {"demo": demo.key, "retarget": retarget.key}
    )


def build(
    settings: ContactSettings, demo: Artifact, retarget: Artifact
) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    gamma, max_points = settings.gamma, settings.max_points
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


def report(meta: dict[str, Any]) -> None:
    """Log the figures the stage reports."""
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
