"""Imports between stages point one way (README, Development).

Layers, lowest first: core (the top-level modules src/*.py) -> data -> sim -> sim.assets (the hand-asset
tooling) -> retarget -> contact -> rl -> eval -> app (the stages composed: typed settings, the artifact
store, the environment, the evaluation protocol), and the entry modules on top. An entry module is src/entry.py,
a `__main__.py`, or a module with `if __name__ == "__main__":`; it may import anything. A library module
(every other one) may import its own layer and the layers below it, never an entry module. An entry module inside a
stage package (e.g. src/sim/bench.py) imports no higher stage either: what it needs from above comes
through app (the check in ../shared/checks/architecture.sh reads the layers the same way). A project import
sits at module level: the only ones inside a function are the lazy imports of heavy optional backends in
FUNCTION_LEVEL_ALLOWED. No modules import each other at module level, within a layer either.

Only the source is parsed (ast); nothing of the project is imported, so this runs in well under a second.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# (package prefix, layer), longest prefix first; a module outside every prefix but directly in src/ is core
LAYERS = ("core", "data", "sim", "sim.assets", "retarget", "contact", "rl", "eval", "app")
PACKAGES = {
    "src.data": "data",
    "src.sim.assets": "sim.assets",
    "src.sim": "sim",
    "src.retarget": "retarget",
    "src.contact": "contact",
    "src.rl": "rl",
    "src.eval": "eval",
    "src.app": "app",
}
ENTRY = "entry"  # above every layer
STAGES = ("data", "sim", "retarget", "contact", "rl", "eval")  # the stage packages, lowest first

# (file relative to the repository, imported module) -> why the import waits until the function runs
FUNCTION_LEVEL_ALLOWED = {
    ("src/sim/backends/__init__.py", "src.sim.backends.warp"): (
        "imports warp and mujoco_warp (the GPU backend, seconds to import); loaded only when sim.backend is warp"
    ),
    ("src/sim/prebuild.py", "src.sim.backends.warp"): (
        "imports warp, which takes its kernel cache folder from WARP_CACHE_PATH; prebuild.cache sets that first"
    ),
    ("src/rl/train.py", "src.app.training"): (
        "loads torch, MuJoCo and TorchRL (seconds); taken after the run directory's lock, so a second training"
        " of the same run is refused before that"
    ),
    ("src/sim/prebuild.py", "src.sim.backends.warp_compile"): (
        "imports warp, which takes its kernel cache folder from WARP_CACHE_PATH; prebuild.cache sets that first"
    ),
}


@dataclass(frozen=True)
class Import:
    path: str  # relative to the root, e.g. src/rl/env.py
    line: int
    module: str  # the project module imported, e.g. src.eval.metrics
    text: str  # the statement as written
    in_function: bool


def module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def is_entry(path: Path, tree: ast.Module, root: Path) -> bool:
    if path.name == "__main__.py" or path == root / "src" / "entry.py":
        return True
    for node in tree.body:
        if isinstance(node, ast.If) and isinstance(node.test, ast.Compare):
            t = node.test
            names = [t.left, *t.comparators]
            if any(isinstance(n, ast.Name) and n.id == "__name__" for n in names) and any(
                isinstance(n, ast.Constant) and n.value == "__main__" for n in names
            ):
                return True
    return False


def layer_of(module: str) -> str:
    for prefix in sorted(PACKAGES, key=len, reverse=True):
        if module == prefix or module.startswith(prefix + "."):
            return PACKAGES[prefix]
    if module == "src" or module.count(".") == 1:
        return "core"
    raise AssertionError(f"{module}: in no layer; add its package to PACKAGES (tests/test_layers.py)")


def _imported(node: ast.Import | ast.ImportFrom, modules: set[str]) -> list[str]:
    """The project modules an import statement loads (a `from package import submodule` names the submodule)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names if a.name == "src" or a.name.startswith("src.")]
    if node.level or not node.module or not (node.module == "src" or node.module.startswith("src.")):
        return []
    subs = [f"{node.module}.{a.name}" for a in node.names if f"{node.module}.{a.name}" in modules]
    return subs or [node.module]


def _imports_in(node: ast.AST, rel: str, modules: set[str], in_function: bool) -> list[Import]:
    out = []
    for child in ast.iter_child_nodes(node):
        if isinstance(child, ast.Import | ast.ImportFrom):
            out += [Import(rel, child.lineno, m, ast.unparse(child), in_function) for m in _imported(child, modules)]
        inner = in_function or isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda)
        out += _imports_in(child, rel, modules, inner)
    return out


def project_imports(root: Path) -> tuple[dict[str, Path], set[str], list[Import]]:
    """(module -> file, entry modules, every `src` import) of the tree under `root`/src."""
    files = {module_name(p, root): p for p in sorted((root / "src").rglob("*.py"))}
    modules, entries, found = set(files), set(), []
    for name, path in files.items():
        tree = ast.parse(path.read_text(), filename=str(path))
        if is_entry(path, tree, root):
            entries.add(name)
        rel = path.relative_to(root).as_posix()

        found += _imports_in(tree, rel, modules, False)
    return files, entries, found


def layer_violations(root: Path, allowed: dict[tuple[str, str], str] = FUNCTION_LEVEL_ALLOWED) -> list[str]:
    """One line per broken rule in the tree under `root`: file:line, the import, what is wrong."""
    files, entries, imports = project_imports(root)
    rank = {name: i for i, name in enumerate(LAYERS)}
    out = []
    for imp in imports:
        src = module_name(root / imp.path, root)
        where = f"{imp.path}:{imp.line}: `{imp.text}`"
        if imp.in_function and (imp.path, imp.module) not in allowed:
            out.append(f"{where}: a project import inside a function (move it to module level)")
        mine = layer_of(src)
        if src in entries:
            home, there = mine.split(".")[0], layer_of(imp.module).split(".")[0]
            if home in STAGES and there in STAGES and STAGES.index(there) > STAGES.index(home):
                out.append(f"{where}: entry module of stage {home} imports {imp.module} of the higher stage {there}")
            continue
        if imp.module in entries:
            out.append(f"{where}: library module ({mine}) imports entry module {imp.module}")
            continue
        theirs = layer_of(imp.module)
        if rank[theirs] > rank[mine]:
            out.append(f"{where}: layer {mine} imports {imp.module} of the higher layer {theirs}")
    return out


def stale_allowances(root: Path, allowed: dict[tuple[str, str], str] = FUNCTION_LEVEL_ALLOWED) -> list[str]:
    """Allowlist entries that no longer match a function-level import (so the list cannot rot)."""
    _, _, imports = project_imports(root)
    have = {(i.path, i.module) for i in imports if i.in_function}
    return [
        f"{path}: no function-level import of {module} any more"
        for path, module in allowed
        if (path, module) not in have
    ]


def import_cycles(root: Path) -> list[list[str]]:
    """Groups of modules that import each other at module level, directly or round a loop (Tarjan's SCCs)."""
    files, _, imports = project_imports(root)
    names = {f.relative_to(root).as_posix(): m for m, f in files.items()}
    edges: dict[str, set[str]] = {m: set() for m in files}
    for imp in imports:
        if not imp.in_function and imp.module in files and imp.module != names[imp.path]:
            edges[names[imp.path]].add(imp.module)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    cycles = []

    def strongconnect(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(edges[v]):
            if w not in index:
                strongconnect(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                cycles.append(sorted(group))

    for v in sorted(edges):
        if v not in index:
            strongconnect(v)
    return cycles


def test_imports_point_down_the_layers():
    bad = layer_violations(ROOT)
    assert not bad, "imports against the layer order (tests/test_layers.py):\n" + "\n".join(bad)


def test_no_module_level_import_cycles():
    cycles = import_cycles(ROOT)
    assert not cycles, "modules that import each other: " + "; ".join(" <-> ".join(c) for c in cycles)


def test_allowlist_entries_still_exist():
    assert all(reason.strip() for reason in FUNCTION_LEVEL_ALLOWED.values())
    stale = stale_allowances(ROOT)
    assert not stale, "\n".join(stale)


def test_every_module_has_a_layer():
    files, entries, _ = project_imports(ROOT)
    for name in files:
        assert name in entries or layer_of(name) in LAYERS


def _write(root: Path, rel: str, text: str) -> None:
    p = root / rel
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(text)


def test_the_check_catches_each_kind_of_violation(tmp_path):
    for pkg in ("data", "sim", "sim/assets", "eval"):
        _write(tmp_path, f"src/{pkg}/__init__.py", "")
    _write(tmp_path, "src/__init__.py", "")
    _write(tmp_path, "src/errors.py", "class StageError(Exception): ...\n")
    _write(tmp_path, "src/eval/metrics.py", "HINGE_AXIS = 2\n")
    _write(tmp_path, "src/eval/report.py", "def main(): ...\n\nif __name__ == '__main__':\n    main()\n")
    _write(tmp_path, "src/sim/scene.py", "from src.errors import StageError\nfrom src.sim.assets import urdf\n")
    _write(tmp_path, "src/sim/handmodel.py", "GAIN = 1.0\n")
    _write(tmp_path, "src/sim/assets/urdf.py", "from src.sim.handmodel import GAIN\n")
    _write(tmp_path, "src/data/poses.py", "from src.eval.metrics import HINGE_AXIS\n")
    _write(tmp_path, "src/data/load.py", "from src.eval import report\n\n\ndef f():\n    from src import errors\n")
    _write(tmp_path, "src/eval/show.py", "import sys\n\nif __name__ == '__main__':\n    from src.eval import report\n")
    _write(tmp_path, "src/sim/bench.py", "from src.eval import metrics\n\nif __name__ == '__main__':\n    pass\n")
    bad = layer_violations(tmp_path, allowed={})
    assert len(bad) == 5, "\n".join(bad)
    assert any(b.startswith("src/sim/bench.py:1:") and "higher stage eval" in b for b in bad)
    assert any(b.startswith("src/sim/scene.py:2:") and "higher layer sim.assets" in b for b in bad)
    assert any(b.startswith("src/data/poses.py:1:") and "higher layer eval" in b for b in bad)
    assert any(b.startswith("src/data/load.py:1:") and "imports entry module src.eval.report" in b for b in bad)
    assert any(b.startswith("src/data/load.py:5:") and "inside a function" in b for b in bad)
    assert not any(b.startswith(("src/sim/assets/", "src/eval/show.py")) for b in bad)  # down; an entry
    assert import_cycles(tmp_path) == []
    _write(tmp_path, "src/sim/world.py", "from src.sim import scene\n")
    _write(tmp_path, "src/sim/scene.py", "from src.sim import world\n")
    assert import_cycles(tmp_path) == [["src.sim.scene", "src.sim.world"]]
    _write(tmp_path, "src/sim/scene.py", "from src.errors import StageError\nfrom src.sim.assets import urdf\n")
    # an allowance silences its import, and one that matches nothing is reported
    allowed = {("src/data/load.py", "src.errors"): "test", ("src/data/gone.py", "src.errors"): "test"}
    assert len(layer_violations(tmp_path, allowed)) == 4
    assert stale_allowances(tmp_path, allowed) == ["src/data/gone.py: no function-level import of src.errors any more"]


def test_stage_libraries_take_typed_settings_not_config_nodes():
    """Only the entry modules, src/app (which types the composed config) and the core config helpers see
    omegaconf; a stage's library code takes typed settings or plain values."""
    files, entries, _ = project_imports(ROOT)
    bad = []
    for name, path in files.items():
        if name in entries or layer_of(name) in ("core", "app"):
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            mods = [a.name for a in node.names] if isinstance(node, ast.Import) else []
            if isinstance(node, ast.ImportFrom) and node.module:
                mods = [node.module]
            bad += [f"{path.relative_to(ROOT)}:{node.lineno}" for m in mods if m.split(".")[0] == "omegaconf"]
    assert not bad, "stage library modules import omegaconf: " + ", ".join(bad)
