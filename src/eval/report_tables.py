"""The report's tables, read from the committed files: benchmark logs (`src.sim.bench` output), training logs
(`log.csv.gz`), eval summaries (`*-eval.json`) and run configs. `src.eval.report` lays them out.

Each builder returns a `Grid` of text cells and the facts its caption states (cards, budgets, seeds, floors),
so that every number on the page is computed here from a file.
"""

from __future__ import annotations

import functools
import json
import re
import statistics
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from src.errors import StageError
from src.eval import summary, sweep
from src.eval.results_index import Folder, Index, Table
from src.eval.sweep import read_log

RESULT = re.compile(r"physics_steps_per_s=(\S+) env_steps_per_s=(\S+) num_envs=(\d+)")
PART = re.compile(r"^\s+(\S.*?)\s+([\d.]+) ms/step\s+([\d.]+) %$")
STARTUP = re.compile(r":\s*([\d.]+) s\s*$")
LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # the C loader where PyYAML has it: configs are long
PREFERENCE = sweep.PREFERENCE  # which eval of a run counts, as in the heatmap


@dataclass
class Grid:
    """A table's header, rows and footnotes, and what its caption says."""

    header: list[str]
    rows: list[list[str]]
    notes: list[str] = field(default_factory=list)
    cards: set[str] = field(default_factory=set)
    budgets: set[str] = field(default_factory=set)
    seeds: set[int] = field(default_factory=set)
    n: str = ""
    floors: dict[str, set[float]] = field(default_factory=lambda: defaultdict(set))
    folders: set[str] = field(default_factory=set)


def short_card(card: str) -> str:
    """'NVIDIA H100 80GB HBM3' -> 'H100'; names without a model number stay whole."""
    m = re.search(r"\b([A-Z]\d{2,4})\b", card)
    return m.group(1) if m and card.startswith("NVIDIA") else card


def rate(x: float) -> str:
    """Steps per second, short: 1.88 M, 422 k, 27.3 k."""
    if x >= 1e6:
        return f"{x / 1e6:.2f} M"
    if x >= 1e5:
        return f"{x / 1e3:.0f} k"
    return f"{x / 1e3:.1f} k" if x >= 1e3 else f"{x:.0f}"


def rate_range(xs: list[float]) -> str:
    """The range of several rates in one unit where they share it: 27.3-38.1 k."""
    lo, hi = rate(min(xs)), rate(max(xs))
    if lo == hi:
        return lo
    (a, _, unit), (b, _, unit_hi) = lo.partition(" "), hi.partition(" ")
    return f"{a}-{b} {unit}".strip() if unit == unit_hi else f"{lo} - {hi}"


def read_bench(path: Path) -> dict:
    """The result line and the profile of a `python -m src.sim.bench` log."""
    text = path.read_text()
    m = RESULT.search(text)
    if not m:
        raise StageError(f"{path}: no 'physics_steps_per_s=... env_steps_per_s=... num_envs=...' line")
    parts = [(p.group(1), float(p.group(3))) for line in text.splitlines() if (p := PART.match(line))]
    return {"physics": float(m.group(1)), "env": float(m.group(2)), "worlds": int(m.group(3)), "parts": parts}


def read_train_bench(path: Path) -> dict:
    """The last `samples_per_s=...` line of a `python -m src.rl.bench` log (or of the former code's training
    timed by its log: samples_per_s with epoch, collect and update times, no physics-only rate)."""
    lines = [ln for ln in path.read_text().splitlines() if "samples_per_s=" in ln]
    if not lines:
        raise StageError(f"{path}: no 'samples_per_s=...' line of python -m src.rl.bench")
    f = dict(kv.split("=", 1) for kv in lines[-1].split() if "=" in kv)
    out = {"e2e": float(f["samples_per_s"]), "worlds": int(f.get("num_envs", 4096)), "horizon": f.get("horizon")}
    if "physics_per_s" in f:
        out["physics"], out["ratio"] = float(f["physics_per_s"]), float(f["ratio"])
        out["split"] = [(k, float(v)) for k, v in (p.split(":") for p in f["split_ms"].split(","))]
    else:
        out["split"] = [(k, float(f[f"{k}_ms"])) for k in ("collect", "update") if f"{k}_ms" in f]
    return out


def group_logs(index: Index, files: list[str], read, prefix: str) -> dict[tuple, list[dict]]:
    """Benchmark logs by (folder, worlds, variant): the variant is the file name less `prefix`, the worlds
    and a -runN suffix (bench-16384-early_task_0-run2.txt: 16384 worlds, variant early_task_0)."""
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for rel in sorted(files):
        b = read(index.root / rel)
        stem = Path(rel).stem.removeprefix(prefix)
        variant = re.sub(r"-?run\d+$", "", stem.replace(str(b["worlds"]), "", 1)).strip("-")
        groups[(index.folder_of(rel).path, b["worlds"], variant)].append(b)
    return groups


def add_bench_row(g: Grid, index: Index, folder: str, row: list[str]) -> None:
    f = index.folders[folder]
    g.rows.append([f.card, *row])
    g.cards.add(f.card)
    g.budgets.add(f.budget or "see the command")
    g.folders.add(folder)


def count_runs(g: Grid) -> Grid:
    counts = sorted({int(r[-1]) for r in g.rows})
    g.n = " or ".join(map(str, counts)) + " benchmark runs per row"
    return g


def train_bench_grid(index: Index, files: list[str]) -> Grid:
    """One row per (folder, worlds, variant) of training-benchmark logs, laid out as `bench_grid`'s (the
    headline reads either); several logs of a row (runs sharing a card) give a range and a sum."""
    groups = group_logs(index, files, read_train_bench, "trainbench-")
    head = ["card", "worlds", "variant", "physics-only samples/s", "samples/s end to end", "an epoch (ms)", "n"]
    g = Grid(head, [])
    for (folder, worlds, variant), runs in sorted(groups.items(), key=lambda kv: (kv[0][0], kv[0][1], kv[0][2] != "")):
        e2e = rate_range([b["e2e"] for b in runs])
        if len(runs) > 1:
            e2e += f" each, {rate(sum(b['e2e'] for b in runs))} together"
        physics = [b["physics"] for b in runs if "physics" in b]
        parts: dict[str, list[float]] = defaultdict(list)
        for b in runs:
            for name, ms in b["split"]:
                parts[name].append(ms)
        split = ", ".join(f"{name} {statistics.mean(v):.0f}" for name, v in parts.items())
        if all("ratio" in b for b in runs):
            split += f"; ratio {statistics.mean(b['ratio'] for b in runs):.2f}"
        label = f"{worlds} worlds x {runs[0]['horizon']} steps" if runs[0]["horizon"] else str(worlds)
        physics_text = rate_range(physics) if physics else "-"
        add_bench_row(g, index, folder, [label, variant or "-", physics_text, e2e, split, str(len(runs))])
    return count_runs(g)


TOUCH_MOTIONS = (("qpos_kin", "kinematic solve"), ("qpos", "after the replay"))


def touch_grid(index: Index, files: list[str]) -> Grid:
    """One row per motion of each `python -m src.eval.touch` JSON (touch-<hand>-<clip>.json): the slots
    touched, the median gap, the shares within -5..+2 mm and beyond 10 mm, the penetration p95."""
    head = ["hand", "clip", "motion", "slots a frame", "within 2 mm", "median gap (mm)", "-5..+2 mm", "> 10 mm"]
    g = Grid([*head, "penetration p95 (mm)"], [])
    for rel in sorted(files):
        try:
            figures = json.loads((index.root / rel).read_text())
            rows = [(what, figures[key]) for key, what in TOUCH_MOTIONS]
        except (OSError, ValueError, KeyError) as e:
            raise StageError(
                f"{index.root / rel}: not a python -m src.eval.touch JSON ({type(e).__name__}: {e})"
            ) from None
        for what, f in rows:
            g.rows.append(
                [
                    figures["hand"],
                    figures["clip"],
                    what,
                    f"{f['slots_per_frame']:.1f}",
                    f"{f['touching_per_frame']:.1f}",
                    f"{f['median_gap_mm']:.1f}",
                    f"{100 * f['within_-5_2_mm']:.0f} %",
                    f"{100 * f['beyond_10_mm']:.0f} %",
                    f"{f['penetration_p95_mm']:.1f}",
                ]
            )
    g.folders = {index.folder_of(rel).path for rel in files}
    g.n = f"{len(files)} reports, one a (hand, clip)"
    return g


def bench_grid(index: Index, files: list[str]) -> Grid:
    """One row per (folder, worlds, variant) of benchmark logs; several logs of a row give a range."""
    groups = group_logs(index, files, read_bench, "bench-")
    head = ["card", "worlds", "variant", "physics world-steps/s", "environment steps/s", "where a step goes", "n"]
    g = Grid(head, [])
    for (folder, worlds, variant), runs in sorted(groups.items()):
        share: dict[str, list[float]] = defaultdict(list)
        for b in runs:
            for name, pct in b["parts"]:
                share[name].append(pct)
        top = sorted(share.items(), key=lambda kv: (-statistics.mean(kv[1]), kv[0]))[:3]
        where = ", ".join(f"{name} {statistics.mean(v):.0f} %" for name, v in top) or "not profiled"
        physics, env = (rate_range([b[k] for b in runs]) for k in ("physics", "env"))
        add_bench_row(g, index, folder, [str(worlds), variant or "-", physics, env, where, str(len(runs))])
    return count_runs(g)


@functools.cache
def run_files(run: Path) -> tuple[dict, list[dict], dict | None]:
    """A run folder's config (as a plain dict), log rows and preferred eval summary (None if it has none).
    Read once per folder: several tables and READMEs show the same run."""
    if not (run / "config.yaml").is_file():
        raise StageError(f"{run}: no config.yaml (not a run folder)")
    cfg = yaml.load((run / "config.yaml").read_text(), Loader=LOADER)  # resolved configs are plain YAML
    if not isinstance(cfg, dict):
        raise StageError(f"{run / 'config.yaml'}: not a run's config")
    log = next((p for p in (run / "log.csv.gz", run / "log.csv") if p.is_file()), None)
    table = read_log(log) if log is not None else [[]]
    rows = [dict(zip(table[0], r, strict=False)) for r in table[1:]]
    evals = {p.name.removesuffix("-eval.json"): p for p in (run / "eval").glob("*-eval.json")}
    ranked = sorted(evals, key=lambda n: (PREFERENCE.index(n) if n in PREFERENCE else len(PREFERENCE), n))
    return cfg, rows, summary.load(evals[ranked[0]]) if ranked else None


def startup_s(index: Index, f: Folder) -> float:
    """Seconds of one-off startup a folder's runs shared (its startup file's 'name: <s> s' line), else 0."""
    if not f.startup:
        return 0.0
    path = index.root / f.path / f.startup
    for line in path.read_text().splitlines():
        m = STARTUP.search(line)
        if m:
            return float(m.group(1))
    raise StageError(f"{path}: no '<what>: <seconds> s' line for the startup named in {index.path}")


def budget_text(cfg: dict, sharing: int, rows: list[dict]) -> str:
    """'1000 epochs x 4096 worlds x 16 steps, alone' for a run that trained all its epochs; one stopped
    earlier says where, and names its wall-clock cap (`rl.max_minutes`, a safety net) where its training time
    had reached it: '... (stopped at epoch 651 by the 4.1 min cap), alone'. Without a log: '... (4.1 min cap)'.
    A run from before the budget was epochs: '4.93 min x 4096 worlds, 6 sharing'; 'replay, no training' for a
    method that does not learn. `rows`: the run's log (empty if it kept none)."""
    if not cfg["method"].get("learn", True):
        return "replay, no training"
    rl = cfg["rl"]
    alone = "alone" if sharing == 1 else f"{sharing} sharing"
    if "max_epochs" not in rl:
        return f"{rl['max_minutes']:g} min x {rl['num_envs']} worlds, {alone}"
    budget = f"{rl['max_epochs']} epochs x {rl['num_envs']} worlds x {rl['horizon']} steps"
    cap = f"{rl['max_minutes']:g} min cap"
    if not rows:
        return f"{budget} ({cap}), {alone}"
    last = rows[-1]
    epochs = int(last["iteration"])
    if epochs >= rl["max_epochs"]:
        return f"{budget}, {alone}"
    capped = last.get("wall_s") and float(last["wall_s"]) >= 60.0 * rl["max_minutes"]
    return f"{budget} (stopped at epoch {epochs}{f' by the {cap}' if capped else ''}), {alone}"


def cell(x: float | None) -> str:
    return "-" if x is None else f"{x:.3f}"


def floors_of(s: dict | None) -> float | None:
    return None if s is None else s.get("floor")


def kinematic_scores(index: Index) -> dict[tuple[str, str], float]:
    """(hand, clip) -> ADD-AUC of the kinematic replay, from every grid table's folders."""
    out = {}
    for t in index.tables:
        if t.kind == "grid":
            for rec in records(index, t.folders):
                if rec["method"] == "kinematic":
                    out[(rec["hand"], rec["clip"])] = rec["add_auc"]
    return out


def runs_grid(index: Index, table: Table) -> Grid:
    """One row per listed run: budget, iterations, ADD-AUC at the marks, evaluated checkpoint, floor, time to
    the bar."""
    marks = [f"ADD-AUC at {m:g} min" for m in index.solve_marks]
    g = Grid(
        [
            "run",
            "card",
            "budget",
            "iterations",
            "collection steps/s (median)",
            *marks,
            "last evaluation",
            "evaluated checkpoint",
            "floor",
            "kinematic",
            f"minutes to {index.solve_bar:g}",
        ],
        [],
    )
    kin = kinematic_scores(index)
    for run in table.runs:
        f = index.folder_of(run.path)
        cfg, rows, s = run_files(index.root / run.path)
        key = (cfg["hand"]["name"], cfg["clip"]["name"])
        evaluated = "not evaluated"
        if s is not None:
            evaluated = f"{s['add_auc']:.3f} ({s['checkpoint']}, {s['episodes']} episodes)"
        if rows:
            cells, solved = sweep.time_to_solve(rows, tuple(index.solve_marks), index.solve_bar, startup_s(index, f))
            evals = [float(r["add_auc"]) for r in rows if r.get("add_auc")]
            speed = rate(statistics.median(float(r["env_steps_per_s"]) for r in rows))
            reached = "not reached" if solved is None else f"{solved:.1f}"
            tail = [rows[-1]["iteration"], speed, *cells, cell(evals[-1] if evals else None)]
        else:
            reached, tail = "-", ["-", "-", *["-"] * len(marks), "-"]
        floor = floors_of(s)
        budget = budget_text(cfg, f.sharing, rows)
        g.rows.append([run.label, short_card(f.card), budget, *tail, evaluated, cell(floor)])
        g.rows[-1] += [cell(kin.get(key)) if key in kin else "not run", reached]
        g.cards.add(f.card)
        g.budgets.add(budget)
        g.seeds.add(int(cfg["seed"]))
        g.folders.add(f.path)
        if floor is not None:
            g.floors[key[1]].add(round(floor, 3))
    g.n = f"1 run per row (seed {', '.join(map(str, sorted(g.seeds)))})"
    starts = sorted({f"{startup_s(index, index.folders[p]):g} s ({p})" for p in g.folders if index.folders[p].startup})
    if starts:
        g.notes.append("Minutes include a one-off kernel build the runs shared: " + ", ".join(starts) + ".")
    return g


def records(index: Index, folders: list[str]) -> list[dict]:
    """The heatmap's records (one preferred eval per run) of every run below `folders`, once per seed."""
    found = [r for rel in sorted(folders) for r in sweep.collect(index.root / rel)]
    return sweep.once_per_seed(found)


def seed_list(seeds: list[int]) -> str:
    return ("seed " if len(seeds) == 1 else "seeds ") + ", ".join(map(str, seeds))


def grouped(by_seed: dict[int, str]) -> str:
    """{seed: text} -> 'text' when all agree, else 'text (seed 0), other (seeds 1, 2)'."""
    texts: dict[str, list[int]] = defaultdict(list)
    for seed, text in sorted(by_seed.items()):
        texts[text].append(seed)
    if len(texts) == 1:
        return next(iter(texts))
    return "; ".join(f"{t} ({seed_list(s)})" for t, s in sorted(texts.items(), key=lambda kv: kv[1]))


SHARING = re.compile(r"^(.*), (alone|(?:alone or )?\d+(?: or \d+)* sharing)$")
EPOCHS = re.compile(r"\d+ epochs x \d+ worlds x \d+ steps( \(stopped at epoch \d+[^)]*\))?")


def merged_budget(texts: list[str]) -> str | None:
    """One budget text for runs of an epoch budget that differ only in how many runs shared the card (the
    same samples each): '1000 epochs x ... x 16 steps, 3 or 4 sharing', '..., alone or 4 sharing'; None when
    they differ otherwise or the budget is wall-clock time. Reads its own output too."""
    if len(set(texts)) == 1:
        return texts[0]
    found = [SHARING.match(t) for t in texts]
    if not found or not all(found) or len({m.group(1) for m in found}) > 1 or not EPOCHS.fullmatch(found[0].group(1)):
        return None  # a wall-clock budget (minutes, or a cap without a log) gives a sharing run fewer samples
    counts = sorted(
        {1 if n == "alone" else int(n) for m in found for n in m.group(2).removesuffix(" sharing").split(" or ")}
    )
    shared = " or ".join(str(n) for n in counts if n > 1)
    sharing = ["alone"] * (counts[0] == 1) + [f"{shared} sharing"] * bool(shared)
    return f"{found[0].group(1)}, {' or '.join(sharing)}"


def grouped_budgets(by_seed: dict[int, str]) -> str:
    """{seed: budget_text} -> one text when the seeds' budgets differ only in sharing (`merged_budget`),
    else as `grouped`."""
    return merged_budget(list(by_seed.values())) or grouped(by_seed)


def grid_grid(index: Index, table: Table) -> Grid:
    """The method x hand x clip cells of every run below the table's folders (kinematic as a column)."""
    recs = records(index, table.folders)
    if not recs:
        raise StageError(f"{index.path}: table {table.id}: no eval summaries below {', '.join(table.folders)}")
    methods, hands, clips, cells = sweep.summarise(recs)
    by_cell: dict[tuple, list[dict]] = defaultdict(list)
    for r in recs:
        by_cell[(r["method"], r["hand"], r["clip"])].append(r)
    head = ["method", "hand", "clip", "ADD-AUC (mean +- std)", "n", "floor", "kinematic", "budget per run", "card"]
    g = Grid(head, [])
    marked = False
    for m in (m for m in methods if m != "kinematic"):
        for h in hands:
            for c in clips:
                runs = sorted(by_cell.get((m, h, c), []), key=lambda r: r["seed"])
                kin = cells.get(("kinematic", h, c))
                if not runs:
                    g.rows.append([m, h, c, "not run", "0", "-", cell(kin[0] if kin else None), "-", "-"])
                    continue
                budgets, cards, floors, other = {}, {}, set(), False
                for r in runs:
                    run_dir = Path(r["path"]).parent.parent
                    cfg, log_rows, s = run_files(run_dir)
                    f = index.folder_of(str(run_dir.relative_to(index.root)))
                    budgets[r["seed"]] = budget_text(cfg, f.sharing, log_rows)
                    cards[r["seed"]] = short_card(f.card)
                    g.cards.add(f.card)
                    g.budgets.add(budgets[r["seed"]])
                    g.seeds.add(r["seed"])
                    if floors_of(s) is not None:
                        floors.add(round(s["floor"], 3))
                        g.floors[c].add(round(s["floor"], 3))
                    other |= Path(r["path"]).name != "best-eval.json"
                mean, std, n, _ = cells[(m, h, c)]
                mark = " (a)" if other else ""
                marked |= other
                floor = "/".join(f"{x:.3f}" for x in sorted(floors)) or "-"
                g.rows.append(
                    [m, h, c, f"{mean:.3f} +- {std:.3f}{mark}", str(n), floor, cell(kin[0] if kin else None)]
                    + [grouped_budgets(budgets), grouped(cards)]
                )
    if marked:
        g.notes.append("(a) counts a run's last checkpoint, where its folder kept no eval of the best one.")
    ns = sorted({int(r[4]) for r in g.rows if r[4] != "0"})
    g.n = "seeds per cell: " + " or ".join(map(str, ns)) + f" (seeds {', '.join(map(str, sorted(g.seeds)))})"
    g.folders = {index.folder_of(str(Path(r["path"]).parent.parent.relative_to(index.root))).path for r in recs}
    return g


def build(index: Index, table: Table) -> Grid:
    if table.kind == "bench":
        return bench_grid(index, table.files)
    if table.kind == "train_bench":
        return train_bench_grid(index, table.files)
    if table.kind == "touch":
        return touch_grid(index, table.files)
    if table.kind == "runs":
        return runs_grid(index, table)
    return grid_grid(index, table)
