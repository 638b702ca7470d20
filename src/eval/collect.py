"""Entry `python -m src.eval.collect <run dir | folder of runs> eval.collect_to=results/<name>`: copy runs into
a results folder in the form results keep them. Per run, in `<method>-<hand>-<clip>-seed<seed><tag>/`:
- `config.yaml`, the run's resolved config, as it is;
- `log.csv.gz`, the training log gzipped without a timestamp (the same log gives the same bytes), thinned to
  at most `eval.log_rows` rows: every k-th iteration, every evaluated one and the last are kept, so time to
  solve and the curves read the same evaluations;
- `eval/<name>-eval.json`, the eval summaries (`src/eval/summary.py`), copied or made from the eval
  artifacts. An artifact written before evaluations recorded the clip's floor gets it from the clip's demo,
  prepared as the run's config says; its target must be that demo's object trajectory.
No checkpoints and no per-frame arrays. A folder may be collected into itself (results folders are
converted that way); its other files stay. The last line printed is the results folder.
"""

from __future__ import annotations

import csv
import gzip
import io
import logging
import math
from pathlib import Path

import numpy as np
import torch
import yaml
from omegaconf import DictConfig, OmegaConf

from src import artifacts
from src.app.store import Store
from src.artifacts import ArtifactError, atomic_file
from src.entry import stage_main
from src.errors import StageError
from src.eval import summary
from src.eval.metrics import static_floor
from src.eval.sweep import read_log

log = logging.getLogger("collect")
RUN_KEYS = ("method.name", "hand.name", "clip.name", "seed")


def run_dirs(root: Path) -> list[Path]:
    """`root` if it is a run directory (holds config.yaml), else every run directory below it, sorted."""
    if (root / "config.yaml").is_file():
        return [root]
    return sorted(p.parent for p in root.rglob("config.yaml"))


def run_config(run: Path) -> DictConfig:
    """A run directory's config.yaml; StageError when it is not a training run's resolved config."""
    path = run / "config.yaml"
    try:
        cfg = OmegaConf.load(path)
    except yaml.YAMLError as e:
        raise StageError(f"{path}: not readable YAML ({' '.join(str(e).split())})") from None
    if not isinstance(cfg, DictConfig) or any(OmegaConf.select(cfg, k) is None for k in RUN_KEYS):
        raise StageError(f"{path}: not a run's config (it needs {', '.join(RUN_KEYS)})")
    return cfg


def run_name(cfg: DictConfig) -> str:
    """`<method>-<hand>-<clip>-seed<seed><tag>`, the folder a run gets in a results folder."""
    tag = cfg.get("run", {}).get("tag") or ""
    return f"{cfg.method.name}-{cfg.hand.name}-{cfg.clip.name}-seed{cfg.seed}{tag}"


def thin(table: list[list[str]], max_rows: int) -> list[list[str]]:
    """At most about `max_rows` rows: every k-th, plus every row with an evaluation (add_auc) and the last."""
    head, rows = table[0], table[1:]
    if len(rows) <= max_rows:
        return table
    k = math.ceil(len(rows) / max_rows)
    auc = head.index("add_auc") if "add_auc" in head else None
    keep = [r for i, r in enumerate(rows) if i % k == 0 or i == len(rows) - 1 or (auc is not None and r[auc])]
    return [head, *keep]


def write_log_gz(path: Path, table: list[list[str]]) -> Path:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows(table)
    with atomic_file(path, "wb") as f:
        f.write(gzip.compress(buf.getvalue().encode(), compresslevel=9, mtime=0))
    return path


class Floors:
    """Clip floors computed from demos (this command's config with the run's clip and data settings)."""

    def __init__(self, base: DictConfig):
        self.base = base
        self.known: dict[str, float] = {}

    def of(self, run_cfg: DictConfig, art: artifacts.Artifact, where: str) -> float:
        cfg = self.base.copy()
        cfg.clip = run_cfg.clip
        cfg.data = OmegaConf.merge(cfg.data, run_cfg.data)
        key = artifacts.canonical_json({"clip": str(cfg.clip.name), "data": OmegaConf.to_container(cfg.data)})
        demo = Store(cfg).demo()
        obj = np.concatenate((demo["obj_pos"], demo["obj_quat"], demo["obj_hinge"][:, None]), axis=-1)
        target = art["target"]
        if obj.shape != target.shape or not np.allclose(obj, target, atol=1e-4):
            raise StageError(
                f"{where}: its target is not the object trajectory of {cfg.clip.name}'s demo as prepared now, "
                "so its floor cannot be computed"
            )
        if key not in self.known:
            f = lambda a: torch.as_tensor(np.asarray(a), dtype=torch.float32)  # noqa: E731
            self.known[key] = static_floor(f(obj), f(demo["part_points"]), float(art.meta.get("tau_max", 0.1)))
        return self.known[key]


def collect_run(run: Path, dest: Path, max_rows: int, floors: Floors) -> Path:
    """One run directory -> `dest/<run name>/`; returns that folder."""
    run_cfg = run_config(run)
    to = dest / run_name(run_cfg)
    to.mkdir(parents=True, exist_ok=True)
    if to.resolve() != run.resolve():
        (to / "config.yaml").write_bytes((run / "config.yaml").read_bytes())
    logs = [p for p in (run / "log.csv", run / "log.csv.gz") if p.is_file()]
    if logs:
        write_log_gz(to / "log.csv.gz", thin(read_log(logs[0]), max_rows))
    for path in sorted((run / "eval").glob("*-eval.json")):
        summary.write(to / "eval" / path.name, summary.load(path))
    for path in sorted((run / "eval").glob("*-eval.npz")):
        out = to / "eval" / path.name.replace(".npz", ".json")
        if (run / "eval" / out.name).is_file():
            continue  # its summary was copied above
        art = artifacts.load(path, "eval")
        floor = art.meta.get("floor")
        if floor is None:
            floor = floors.of(run_cfg, art, str(path))
        summary.write(out, summary.summarise(art, path.stem.removesuffix("-eval"), floor))
    return to


def collect(root: Path, dest: Path, max_rows: int, base: DictConfig) -> list[Path]:
    """Every run directory under `root` collected into `dest`; returns the runs' new folders. `base`: the
    config that demos are prepared with (paths.cache, defaults for settings older runs lack)."""
    runs = run_dirs(root)
    if not runs:
        raise StageError(f"{root}: no run directory (a folder with config.yaml) in or below it")
    floors, done = Floors(base), {}
    for run in runs:
        name = run_name(run_config(run))
        if name in done:
            raise StageError(f"{run}: the same run ({name}) as {done[name]}; give runs of other settings a run.tag")
        done[name] = run
    out = []
    for run in runs:
        try:
            out.append(collect_run(run, dest, max_rows, floors))
        except ArtifactError as e:
            raise StageError(str(e)) from None
        log.info("collected %s -> %s", run, out[-1])
    return out


@stage_main("collect", "copy runs into a results folder: config, thinned gzipped log, eval summaries", "eval.sweep_dir")
def main(cfg: DictConfig) -> Path:
    if not cfg.eval.sweep_dir or OmegaConf.is_list(cfg.eval.sweep_dir):
        raise StageError("eval.sweep_dir: give one run directory or folder of runs, e.g. outputs/runs/default")
    if not cfg.eval.get("collect_to"):
        raise StageError("eval.collect_to: the results folder to collect into, e.g. eval.collect_to=results/<name>")
    root, dest = Path(str(cfg.eval.sweep_dir)), Path(str(cfg.eval.collect_to))
    if not root.is_dir():
        raise StageError(f"eval.sweep_dir: {root} is not a folder")
    rows = int(cfg.eval.log_rows)
    if rows < 2:
        raise StageError(f"eval.log_rows: {rows}; keep at least 2 rows of a log")
    runs = collect(root, dest, rows, cfg)
    log.info("%d runs in %s", len(runs), dest)
    return dest


if __name__ == "__main__":
    main()
