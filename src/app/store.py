"""The artifact store: the one place that decides where every artifact of a run lives, whether the file
there is current, and when it is built.

An artifact is `<paths.cache>/<kind>/[<hand>/]<name>-<key>.npz`, where the key hashes its provenance (the
settings it depends on and its inputs' keys, `src.artifacts.Provenance`). A file that is missing, fails
validation or was made for another key is rebuilt, with a line saying why (`artifacts.load_if_current`);
the stages only say what an artifact depends on and how to make its arrays. A `Store` resolves and loads
each artifact once: the environment, the evaluation and the entry modules of one run share it.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig

from src import artifacts
from src.app.config import plain, section
from src.artifacts import Artifact, Provenance
from src.contact import pipeline as contact_stage
from src.data import pipeline as data_stage
from src.data.demo import object_xml
from src.data.objects import check_object_asset
from src.errors import StageError
from src.retarget import pipeline as retarget_stage
from src.sim.handmodel import HandModel, load_hand

log = logging.getLogger("store")
Build = Callable[[], tuple[dict[str, np.ndarray], dict[str, Any]]]


class Store:
    """The artifacts of one composed config (`demo`, `retarget`, `contacts`) and its hand model."""

    def __init__(self, cfg: DictConfig) -> None:
        self.cfg = cfg
        self.cache = Path(str(cfg.paths.cache))
        self._memo: dict[str, Any] = {}

    # ------------------------------------------------------------------------------------------ generic
    def path(self, kind: str, name: str, key: str, folder: str = "") -> Path:
        return self.cache / kind / folder / f"{name}-{key}.npz"

    def _ensure(
        self,
        kind: str,
        path: Path,
        prov: Provenance,
        build: Build,
        problem: Callable[[Artifact], str | None] | None = None,
    ) -> Artifact:
        """The current artifact at `path`, else (missing, invalid, stale, or `problem` names what is wrong
        with it) the one `build` makes, written there atomically."""
        art = artifacts.load_if_current(path, kind, prov.key)
        why = problem(art) if art is not None and problem is not None else None
        if why is not None:
            log.warning("%s %s: %s; rebuilding", kind, path, why)
        elif art is not None:
            log.info("%s %s is current", kind, path)
            return art
        t0 = time.perf_counter()
        arrays, meta = build()
        artifacts.save(path, kind, arrays, prov, meta)
        log.info("%s %s written in %.1f s", kind, path, time.perf_counter() - t0)
        return artifacts.load(path, kind)

    def _once(self, name: str, make: Callable[[], Any]) -> Any:
        if name not in self._memo:
            self._memo[name] = make()
        return self._memo[name]

    def settings(self, key: str) -> Any:
        """The config node `key` as its settings class, typed once per store (`src.app.config.section`)."""
        return self._once(f"settings:{key}", lambda: section(self.cfg, key))

    # ------------------------------------------------------------------------------------------- kinds
    def hand(self) -> HandModel:
        return self._once("hand", lambda: load_hand(self.cfg.hand))

    def demo(self) -> Artifact:
        """`retarget.demo` if set (a demo artifact of your own), else the clip's, built if needed."""
        return self._once("demo", self._given_demo if self.settings("retarget").demo else self._clip_demo)

    def retarget(self) -> Artifact:
        return self._once("retarget", self._retarget)

    def contacts(self) -> Artifact:
        return self._once("contacts", self._contacts)

    def clip_name(self) -> str:
        """The clip's name in artifact paths (a given demo's own clip name)."""
        if self.settings("retarget").demo:
            return str(self.demo().meta.get("clip") or self.cfg.clip.name)
        return str(self.cfg.clip.name)

    # --------------------------------------------------------------------------------------- builders
    def _given_demo(self) -> Artifact:
        p = Path(str(self.settings("retarget").demo))
        if not p.is_file():
            raise StageError(f"retarget.demo: no such file {p}")
        return artifacts.load(p, "demo")

    def _clip_demo(self) -> Artifact:
        data, dt = self.settings("data"), self.settings("sim").control_dt
        req = data_stage.demo_request(data, data_stage.clip_of(self.cfg.clip), self.cache, dt)
        path = self.path("demo", req.name, req.provenance.key)

        def unusable_model(art: Artifact) -> str | None:
            folder = object_xml(art).parent.resolve()
            problem = check_object_asset(folder)
            return None if problem is None else f"its object model {folder} is unusable ({problem})"

        build = lambda: data_stage.build_demo(data, req, path, self.cache, dt)  # noqa: E731
        return self._ensure("demo", path, req.provenance, build, unusable_model)

    def _retarget(self) -> Artifact:
        demo, hand = self.demo(), self.hand()
        settings, sim = self.settings("retarget"), self.settings("sim")
        prov = retarget_stage.provenance(plain(self.cfg.hand), settings, sim, demo)
        path = self.path("retarget", self.clip_name(), prov.key, hand.name)

        def build() -> tuple[dict[str, np.ndarray], dict[str, Any]]:
            arrays, meta = retarget_stage.build(settings, sim, hand, demo)
            log.info("%s", retarget_stage.summary(meta))
            return arrays, meta

        return self._ensure("retarget", path, prov, build)

    def _contacts(self) -> Artifact:
        demo, ret = self.demo(), self.retarget()
        settings = self.settings("contact")
        prov = contact_stage.provenance(settings, demo, ret)
        path = self.path("contacts", self.clip_name(), prov.key, self.hand().name)

        def build() -> tuple[dict[str, np.ndarray], dict[str, Any]]:
            arrays, meta = contact_stage.build(settings, demo, ret)
            contact_stage.report(meta)
            return arrays, meta

        return self._ensure("contacts", path, prov, build)
