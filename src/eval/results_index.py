"""The index of the current results (`results/index.yaml`), which `src.eval.report` turns into pages.

The index holds what the files cannot say: for each results folder (one batch of runs or measurements,
one command on one machine) the card, the date, the git revision the runs were made at, the recipe (the method as
it was then), the command and how many runs shared the card; for each table the question it answers and
which folders, runs or files it reads. Every number in the report comes from the files (eval summaries,
training logs, benchmark logs), never from the index. `load` checks the index and says in one line which
entry and field is wrong.
"""

from __future__ import annotations

import datetime
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from src.errors import StageError

KINDS = ("bench", "train_bench", "touch", "runs", "grid")


@dataclass
class Folder:
    """One results folder: a batch of runs or benchmark logs made by one command on one machine."""

    path: str  # relative to the index's folder
    card: str
    date: str
    git: str
    recipe: str
    command: list[str]
    sharing: int = 1  # runs that shared the card
    startup: str | None = None  # file whose "...: <s> s" line is a one-off startup the runs' logs do not hold
    budget: str | None = None  # for benchmarks: what was timed
    note: str | None = None


@dataclass
class Run:
    path: str  # a run folder, relative to the index's folder
    label: str


@dataclass
class Table:
    """One question, one table: `bench` rows from benchmark logs, `runs` one row per run, `grid` the
    method x hand x clip cells of every run below `folders`."""

    id: str
    title: str
    kind: str
    question: str
    prose: str
    folders: list[str] = field(default_factory=list)
    runs: list[Run] = field(default_factory=list)
    files: list[str] = field(default_factory=list)
    section: str = ""  # the page's section the table goes under


@dataclass
class Index:
    root: Path  # the folder the index's paths are relative to
    path: Path
    recipes: dict[str, str]
    folders: dict[str, Folder]
    tables: list[Table]
    changes: list[str]
    solve_marks: list[float]
    solve_bar: float
    headline: dict[str, Any] | None = None  # README's headline: bench table, card, worlds, its clip; grid table, hand

    def folder_of(self, path: str) -> Folder:
        """The listed folder that holds `path` (the longest listed prefix)."""
        parts = Path(path).parts
        for n in range(len(parts), 0, -1):
            key = "/".join(parts[:n])
            if key in self.folders:
                return self.folders[key]
        raise StageError(f"{self.path}: {path} is in no folder listed under 'folders'")


class _Reader:
    """Field access with one-line errors that name the index file and the entry."""

    def __init__(self, path: Path):
        self.path = path

    def fail(self, where: str, msg: str) -> StageError:
        return StageError(f"{self.path}: {where}: {msg}")

    def get(self, entry: dict, key: str, where: str, kind: type | tuple, required: bool = True) -> Any:
        if key not in entry or entry[key] is None:
            if required:
                raise self.fail(where, f"missing field '{key}'")
            return None
        value = entry[key]
        if isinstance(value, datetime.date):
            value = value.isoformat()
        if isinstance(value, bool) or not isinstance(value, kind):
            names = " or ".join(k.__name__ for k in (kind if isinstance(kind, tuple) else (kind,)))
            raise self.fail(where, f"field '{key}' is {value!r}, expected {names}")
        return value

    def strings(self, entry: dict, key: str, where: str, required: bool = True) -> list[str]:
        value = self.get(entry, key, where, (str, list), required)
        if value is None:
            return []
        items = [value] if isinstance(value, str) else value
        if not items or not all(isinstance(v, str) and v.strip() for v in items):
            raise self.fail(where, f"field '{key}' must be a string or a list of non-empty strings")
        return [" ".join(v.split()) for v in items]

    def known(self, entry: dict, allowed: set[str], where: str) -> None:
        extra = sorted(set(entry) - allowed)
        if extra:
            raise self.fail(where, f"unknown field '{extra[0]}'; expected some of {sorted(allowed)}")


def load(path: Path) -> Index:
    """Read and check the index at `path`; its paths are relative to its folder."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise StageError(f"{path}: no such file (the results index; see docs/results.md)") from None
    except yaml.YAMLError as e:
        raise StageError(f"{path}: not valid YAML ({' '.join(str(e).split())})") from None
    r = _Reader(path)
    if not isinstance(data, dict):
        raise r.fail("top level", "expected a mapping")
    r.known(data, {"recipes", "folders", "tables", "changes", "solve_marks", "solve_bar", "headline"}, "top level")
    root = path.parent
    recipes = r.get(data, "recipes", "top level", dict)
    for name, text in recipes.items():
        if not isinstance(text, str):
            raise r.fail(f"recipes.{name}", "expected a one-paragraph description")
    folders = {}
    for key, entry in sorted(r.get(data, "folders", "top level", dict).items()):
        where = f"folders.{key}"
        if not isinstance(entry, dict):
            raise r.fail(where, "expected a mapping")
        fields = {"card", "date", "git", "recipe", "command", "sharing", "startup", "budget", "note"}
        r.known(entry, fields, where)
        if not (root / key).is_dir():
            raise r.fail(where, f"no folder {root / key}")
        f = Folder(
            path=key,
            card=r.get(entry, "card", where, str),
            date=r.get(entry, "date", where, str),
            git=r.get(entry, "git", where, str),
            recipe=r.get(entry, "recipe", where, str),
            command=r.strings(entry, "command", where),
            sharing=r.get(entry, "sharing", where, int, required=False) or 1,
            startup=r.get(entry, "startup", where, str, required=False),
            budget=r.get(entry, "budget", where, str, required=False),
            note=r.get(entry, "note", where, str, required=False),
        )
        if f.recipe not in recipes:
            raise r.fail(where, f"recipe '{f.recipe}' is not under 'recipes' ({', '.join(sorted(recipes))})")
        if f.startup and not (root / key / f.startup).is_file():
            raise r.fail(where, f"startup file {root / key / f.startup} does not exist")
        folders[key] = f
    tables, seen = [], set()
    for i, entry in enumerate(r.get(data, "tables", "top level", list)):
        where = f"tables[{i}]"
        if not isinstance(entry, dict):
            raise r.fail(where, "expected a mapping")
        r.known(entry, {"id", "title", "kind", "question", "prose", "folders", "runs", "files", "section"}, where)
        t = Table(
            id=r.get(entry, "id", where, str),
            title=r.get(entry, "title", where, str),
            kind=r.get(entry, "kind", where, str),
            question=r.get(entry, "question", where, str),
            prose=" ".join(r.get(entry, "prose", where, str).split()),
            section=r.get(entry, "section", where, str, required=False) or "",
        )
        where = f"tables[{i}] ({t.id})"
        if t.id in seen:
            raise r.fail(where, "a second table with this id")
        seen.add(t.id)
        if t.kind not in KINDS:
            raise r.fail(where, f"kind '{t.kind}'; expected one of {', '.join(KINDS)}")
        t.folders = r.strings(entry, "folders", where, required=t.kind == "grid")
        t.files = r.strings(entry, "files", where, required=t.kind in ("bench", "train_bench", "touch"))
        for runs in [r.get(entry, "runs", where, list, required=t.kind == "runs") or []]:
            for j, run in enumerate(runs):
                w = f"{where}.runs[{j}]"
                if not isinstance(run, dict):
                    raise r.fail(w, "expected a mapping with 'path' and 'label'")
                r.known(run, {"path", "label"}, w)
                t.runs.append(Run(r.get(run, "path", w, str), r.get(run, "label", w, str)))
        for p in [*t.folders, *t.files, *(x.path for x in t.runs)]:
            if not (root / p).exists():
                raise r.fail(where, f"{root / p} does not exist")
        tables.append(t)
    index = Index(
        root=root,
        path=path,
        recipes=recipes,
        folders=folders,
        tables=tables,
        changes=r.strings(data, "changes", "top level", required=False),
        solve_marks=[float(m) for m in r.get(data, "solve_marks", "top level", list)],
        solve_bar=float(r.get(data, "solve_bar", "top level", (int, float))),
    )
    head = r.get(data, "headline", "top level", dict, required=False)
    if head is not None:
        r.known(head, {"bench", "card", "worlds", "bench_clip", "grid", "hand"}, "headline")
        index.headline = {
            "bench": r.get(head, "bench", "headline", str),
            "card": r.get(head, "card", "headline", str),
            "worlds": r.get(head, "worlds", "headline", int),
            "bench_clip": r.get(head, "bench_clip", "headline", str),
            "grid": r.get(head, "grid", "headline", str),
            "hand": r.get(head, "hand", "headline", str),
        }
        for key in ("bench", "grid"):
            if index.headline[key] not in seen:
                raise r.fail("headline", f"field '{key}': no table with id '{index.headline[key]}'")
    for t in tables:  # every path a table reads must belong to a listed folder (its card, date, git)
        for p in [*t.files, *(x.path for x in t.runs)]:
            index.folder_of(p)
    return index
