"""Articulated object assets: two part meshes -> a self-contained MuJoCo model folder in the cache.

The model (object.xml) follows the contract the scene builder attaches with MjSpec:
    <mujoco model="<obj>">
      body `bottom` with <freejoint name="root"/>; its body frame IS the canonical object frame
        body `top` at pos 0 0 0 with <joint name="hinge" type="hinge" axis="0 0 -1" range="lo hi"/>
    collision geoms `<part>_hull<i>`: convex hulls from CoACD (or the source's own convex parts),
        contype 1 conaffinity 7 (collision bits: 1 object, 2 hands, 4 support/floor), group 3
    visual geom `<part>_visual`: the part mesh, contype 0 conaffinity 0 group 2, no mass
Masses and inertias are the source's own where it has them and `data.object.masses` is `source`
(DexMachina's decomp URDF; the synthetic objects' part masses), else computed here from
`data.object.density` (trimesh, on the closed part surface, else on the hulls). Either way they are written
as explicit <inertial> elements, so the numbers are known without compiling and do not depend on how
MuJoCo treats overlapping hulls. Mesh files sit next to object.xml (relative paths).

CoACD is slow, so each decomposition is cached in `<cache>/coacd/<sha256 of mesh + parameters>.npz`; a
whole asset folder is keyed by a hash of its meshes and parameters and reused when present. A cached entry
or folder that does not pass its check (`check_object_asset`: files present and non-empty, the model
compiles) is reported on a warning line with its path and reason, then rebuilt.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import logging
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from xml.etree import ElementTree

import mujoco
import numpy as np
import trimesh

from src.artifacts import canonical_json
from src.data.meshes import Mesh, cap_holes, is_closed, surface_points, write_obj
from src.data.rotations import mat_to_quat
from src.data.settings import CoacdParams, ObjectParams
from src.errors import StageError

log = logging.getLogger("data.objects")
BUILDER_VERSION = 1  # bump when the generated model changes for the same inputs
PART_NAMES = ("bottom", "top")
REPO_ROOT = Path(__file__).resolve().parents[2]


@dataclass(frozen=True)
class PartMeshes:
    """An articulated object template: [bottom, top] meshes in the canonical frame, metres.

    `convex` optionally gives the source's own convex decomposition per part (DexMachina's decomp/);
    `source` names the files they came from (for messages).
    """

    name: str
    bottom: Mesh
    top: Mesh
    convex: dict[str, list[Mesh]] | None = None
    source: tuple[str, ...] = ()
    # the source's own physics, used where `data.object.masses` / `hinge_limits` say `source`: each part's
    # mass, centre of mass and inertia (DexMachina's decomp URDF), or only the part masses (kg; the synthetic
    # objects: inertias from the meshes, scaled), and the hinge's range (rad)
    inertials: dict[str, Inertial] | None = None
    masses: tuple[float, float] | None = None
    hinge_limits: tuple[float, float] | None = None

    def part(self, name: str) -> Mesh:
        return self.bottom if name == "bottom" else self.top


@dataclass(frozen=True)
class ObjectAsset:
    """A built object model folder. part_points (2, P, 3): [bottom, top] in the canonical frame, hinge 0."""

    name: str
    folder: Path
    xml: Path
    part_points: np.ndarray
    hinge_range: tuple[float, float]
    masses: tuple[float, float]
    coms: np.ndarray  # (2, 3) centre of mass of each part in the canonical frame
    hull_counts: tuple[int, int]
    key: str
    part_names: tuple[str, str] = PART_NAMES


def _mesh_digest(meshes: list[Mesh]) -> list[str]:
    return [m.digest() for m in meshes]


def asset_key(parts: PartMeshes, hinge_range: tuple[float, float], params: ObjectParams) -> str:
    """Hash of everything the asset folder depends on."""
    payload = {
        "version": BUILDER_VERSION,
        "name": parts.name,
        "bottom": parts.bottom.digest(),
        "top": parts.top.digest(),
        "convex": {k: _mesh_digest(v) for k, v in (parts.convex or {}).items()},
        "hinge_range": [round(float(x), 6) for x in hinge_range],
        "params": {  # flat and with float physics, as before the settings were typed
            **{k: v if isinstance(v, str) else float(v) for k, v in dataclasses.asdict(params.physics).items()},
            "surface_points": params.surface_points,
            "seed": params.seed,
            "coacd": dataclasses.asdict(params.coacd),
        },
        "own_masses": _own_masses_payload(parts, params),
    }
    return hashlib.sha256(canonical_json(payload).encode()).hexdigest()[:16]


def _own_masses_payload(parts: PartMeshes, params: ObjectParams) -> Any:
    if params.physics.masses != "source":
        return None
    if parts.inertials:
        return {
            p: [round(i.mass, 9), *np.round(i.com, 9).tolist(), *np.round(i.inertia, 12).ravel().tolist()]
            for p, i in parts.inertials.items()
        }
    return [round(float(m), 9) for m in parts.masses] if parts.masses else None


# --------------------------------------------------------------------------------------------- CoACD cache
def _coacd_key(mesh: Mesh, params: CoacdParams) -> str:
    payload = {"mesh": mesh.digest(), "params": params.run_kwargs()}
    return hashlib.sha256(canonical_json(payload).encode()).hexdigest()[:24]


def _hull_of(mesh: Mesh) -> list[Mesh]:
    h = trimesh.convex.convex_hull(mesh.vertices)
    return [Mesh(np.asarray(h.vertices), np.asarray(h.faces, dtype=np.int64))]


def _unpack_hulls(path: Path) -> list[Mesh]:
    with np.load(path) as z:
        v, f, counts = z["vertices"], z["faces"], z["counts"]
    hulls, vo, fo = [], 0, 0
    for nv, nf in counts:
        hulls.append(Mesh(v[vo : vo + nv], f[fo : fo + nf]))
        vo, fo = vo + nv, fo + nf
    return hulls


def _run_coacd(mesh: Mesh, params: CoacdParams, out: Path) -> bool:
    """Run CoACD in a child process writing `out`; False (and a warning) if it crashed or timed out."""
    with tempfile.TemporaryDirectory(prefix="coacd-") as tmp:
        src = Path(tmp) / "in.npz"
        np.savez(src, vertices=mesh.vertices, faces=mesh.faces, params=np.array(json.dumps(params.run_kwargs())))
        env = {**os.environ, "PYTHONPATH": str(REPO_ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
        t0 = time.perf_counter()
        log.info("CoACD: decomposing a part of %d faces (at most %.0f s)", len(mesh.faces), params.timeout_s)
        try:
            r = subprocess.run(
                [sys.executable, "-m", "src.data.coacd_run", str(src), str(out)],
                capture_output=True,
                text=True,
                timeout=params.timeout_s,
                env=env,
            )
        except subprocess.TimeoutExpired:
            log.warning("CoACD took longer than %.0f s (data.coacd.timeout_s); using one convex hull", params.timeout_s)
            return False
    if r.returncode != 0 or not out.exists():
        log.warning("CoACD failed (exit %s: %s); using one convex hull", r.returncode, r.stderr.strip()[-300:])
        return False
    log.info("CoACD: done in %.1f s", time.perf_counter() - t0)
    return True


def convex_decomposition(mesh: Mesh, params: CoacdParams, cache_dir: Path) -> list[Mesh]:
    """Convex hulls covering `mesh` (CoACD), cached on disk by mesh and parameter hash."""
    cache = Path(cache_dir) / "coacd"
    cache.mkdir(parents=True, exist_ok=True)
    path = cache / f"{_coacd_key(mesh, params)}.npz"
    if path.exists():
        try:
            hulls = _unpack_hulls(path)
            if not hulls or any(len(h.vertices) == 0 or len(h.faces) == 0 for h in hulls):
                raise ValueError("a hull without vertices or faces")
            return hulls
        except (OSError, ValueError, KeyError, EOFError) as e:
            log.warning("cached CoACD hulls %s are unusable (%s); decomposing again", path, e)
            path.unlink(missing_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".coacd-", suffix=".npz", dir=cache)
    os.close(fd)
    try:
        if _run_coacd(mesh, params, Path(tmp)):
            hulls = _unpack_hulls(Path(tmp))
            os.replace(tmp, path)
            return hulls
    finally:
        Path(tmp).unlink(missing_ok=True)
    return _hull_of(mesh)


def _usable_hulls(hulls: list[Mesh]) -> list[Mesh]:
    """Drop degenerate hulls (MuJoCo rejects hulls without volume), largest first."""
    good = []
    for h in hulls:
        if len(h.vertices) < 4:
            continue
        vol = trimesh.convex.convex_hull(h.vertices).volume
        if vol > 1e-9:
            good.append((vol, h))
    good.sort(key=lambda x: -x[0])
    return [h for _, h in good]


# ------------------------------------------------------------------------------------------- mass properties
@dataclass(frozen=True)
class Inertial:
    mass: float
    com: np.ndarray  # (3,)
    inertia: np.ndarray  # (3, 3) about the centre of mass, canonical axes


def _mass_props(meshes: list[Mesh], density: float) -> Inertial:
    """Mass, centre of mass and inertia of a union of closed meshes (overlaps counted twice)."""
    parts = []
    for m in meshes:
        t = trimesh.Trimesh(m.vertices, m.faces, process=False)
        if t.volume < 0:
            t.invert()
        t.density = density
        if t.mass > 0:
            parts.append(t)
    if not parts:
        raise ValueError("no closed mesh with positive volume")
    mass = sum(p.mass for p in parts)
    com = sum(p.mass * p.center_mass for p in parts) / mass
    inertia = np.zeros((3, 3))
    for p in parts:
        d = p.center_mass - com
        inertia += p.moment_inertia + p.mass * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
    return Inertial(float(mass), np.asarray(com), inertia)


def part_inertial(mesh: Mesh, hulls: list[Mesh], density: float, min_mass: float) -> Inertial:
    """From the closed part surface when it is watertight, else from its convex hulls."""
    closed = cap_holes(mesh)
    ine = _mass_props([closed] if is_closed(closed) else hulls, density)
    if ine.mass < min_mass:  # a tiny cap would make the simulation stiff; scale it up to the floor
        ine = Inertial(min_mass, ine.com, ine.inertia * (min_mass / ine.mass))
    return ine


def _inertial_xml(ine: Inertial) -> str:
    evals, evecs = np.linalg.eigh(0.5 * (ine.inertia + ine.inertia.T))
    if np.linalg.det(evecs) < 0:
        evecs[:, 0] *= -1
    floor = max(1e-9, 1e-6 * evals.max())  # MuJoCo wants a strictly positive, triangle-valid diagonal
    evals = np.maximum(evals, floor)
    q = mat_to_quat(evecs)
    return f'<inertial pos="{_fmt(ine.com)}" quat="{_fmt(q)}" mass="{ine.mass:.6g}" diaginertia="{_fmt(evals)}"/>'


def _fmt(a: Any) -> str:
    return " ".join(f"{float(x):.8g}" for x in np.ravel(a))


# ------------------------------------------------------------------------------------------------- MJCF
def _part_xml(part: str, hulls: list[Mesh], params: ObjectParams, ine: Inertial, indent: str) -> list[str]:
    fr = f"{params.physics.friction:g} 0.005 0.0001"
    lines = [indent + _inertial_xml(ine)]
    for i in range(len(hulls)):
        lines.append(
            f'{indent}<geom name="{part}_hull{i}" type="mesh" mesh="{part}_hull{i}" contype="1" '
            f'conaffinity="7" group="3" friction="{fr}"/>'
        )
    rgba = "0.85 0.55 0.25 1" if part == "bottom" else "0.3 0.6 0.85 1"
    lines.append(
        f'{indent}<geom name="{part}_visual" type="mesh" mesh="{part}_visual" contype="0" conaffinity="0" '
        f'group="2" mass="0" rgba="{rgba}"/>'
    )
    return lines


def object_mjcf(
    name: str,
    hulls: dict[str, list[Mesh]],
    inertials: dict[str, Inertial],
    hinge_range: tuple[float, float],
    params: ObjectParams,
) -> str:
    """The MJCF text of the object model (mesh files `<part>_hull<i>.obj`, `<part>_visual.obj`)."""
    assets = []
    for part in PART_NAMES:
        for i in range(len(hulls[part])):
            hull = f"{part}_hull{i}"
            assets.append(f'    <mesh name="{hull}" file="{hull}.obj" maxhullvert="{params.coacd.max_ch_vertex}"/>')
        assets.append(f'    <mesh name="{part}_visual" file="{part}_visual.obj" inertia="shell"/>')
    lo, hi = hinge_range
    body = [
        '    <body name="bottom">',
        '      <freejoint name="root"/>',
        *_part_xml("bottom", hulls["bottom"], params, inertials["bottom"], "      "),
        '      <body name="top" pos="0 0 0">',
        f'        <joint name="hinge" type="hinge" axis="0 0 -1" range="{lo:.6g} {hi:.6g}" '
        f'damping="{params.physics.hinge_damping:g}" armature="{params.physics.hinge_armature:g}"/>',
        *_part_xml("top", hulls["top"], params, inertials["top"], "        "),
        "      </body>",
        "    </body>",
    ]
    return "\n".join(
        [
            f'<mujoco model="{name}">',
            '  <compiler angle="radian"/>',
            "  <asset>",
            *assets,
            "  </asset>",
            "  <worldbody>",
            *body,
            "  </worldbody>",
            "</mujoco>",
            "",
        ]
    )


# --------------------------------------------------------------------------------------------- building
def _hulls_for(parts: PartMeshes, part: str, params: ObjectParams, cache_dir: Path) -> list[Mesh]:
    given = (parts.convex or {}).get(part)
    if given:
        hulls = given
    else:
        hulls = convex_decomposition(cap_holes(parts.part(part)), params.coacd, cache_dir)
    hulls = _usable_hulls(hulls)
    if not hulls:
        raise StageError(
            f"object '{parts.name}': the {part} part has no usable convex hull ({', '.join(parts.source)})"
        )
    return hulls[: params.coacd.max_convex_hull]


def part_inertials(parts: PartMeshes, hulls: dict[str, list[Mesh]], params: ObjectParams) -> dict[str, Inertial]:
    """Each part's mass properties: the source's own (`data.object.masses: source`: a URDF's inertials, or
    the meshes' inertias scaled to the source's part masses), else from the meshes at `density`."""
    own = params.physics.masses == "source"
    if own and parts.inertials:
        return dict(parts.inertials)
    out = {}
    for i, p in enumerate(PART_NAMES):
        try:
            ine = part_inertial(parts.part(p), hulls[p], params.physics.density, params.physics.min_part_mass)
        except ValueError as e:
            raise StageError(f"object '{parts.name}': mass of the {p} part: {e} ({', '.join(parts.source)})") from None
        if own and parts.masses:
            m = float(parts.masses[i])
            ine = Inertial(m, ine.com, ine.inertia * (m / ine.mass))
        out[p] = ine
    return out


def _write_folder(
    folder: Path, parts: PartMeshes, hinge_range: tuple[float, float], params: ObjectParams, cache_dir: Path, key: str
) -> None:
    hulls = {p: _hulls_for(parts, p, params, cache_dir) for p in PART_NAMES}
    inertials = part_inertials(parts, hulls, params)
    for p in PART_NAMES:
        for i, h in enumerate(hulls[p]):
            write_obj(folder / f"{p}_hull{i}.obj", h)
        write_obj(folder / f"{p}_visual.obj", parts.part(p))
    xml = folder / "object.xml"
    xml.write_text(object_mjcf(parts.name, hulls, inertials, hinge_range, params))
    try:
        mujoco.MjModel.from_xml_path(str(xml))
    except ValueError as e:
        raise StageError(f"object '{parts.name}': generated model does not compile in MuJoCo: {e}") from None
    pts = np.stack(
        [surface_points(parts.part(p), params.surface_points, params.seed + i) for i, p in enumerate(PART_NAMES)]
    ).astype(np.float32)  # (2, P, 3)
    np.save(folder / "part_points.npy", pts)
    info = {
        "name": parts.name,
        "key": key,
        "hinge_range": [float(x) for x in hinge_range],
        "masses": [inertials[p].mass for p in PART_NAMES],
        "coms": [inertials[p].com.tolist() for p in PART_NAMES],
        "hull_counts": [len(hulls[p]) for p in PART_NAMES],
        "part_names": list(PART_NAMES),
        "source": list(parts.source),
    }
    (folder / "asset.json").write_text(json.dumps(info, indent=1))


def build_object_asset(
    parts: PartMeshes, hinge_range: tuple[float, float], params: ObjectParams, cache_dir: str | os.PathLike
) -> ObjectAsset:
    """Build (or reuse) the object model folder `<cache_dir>/objects/<obj>-<hash>/`."""
    cache_dir = Path(cache_dir)
    key = asset_key(parts, hinge_range, params)
    folder = cache_dir / "objects" / f"{parts.name}-{key}"
    if folder.exists():
        problem = check_object_asset(folder)
        if problem is None:
            return load_object_asset(folder)
        log.warning("cached object model %s is unusable (%s); rebuilding it", folder, problem)
        shutil.rmtree(folder, ignore_errors=True)
    folder.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{parts.name}-", dir=folder.parent))
    try:
        _write_folder(tmp, parts, hinge_range, params, cache_dir, key)
        try:
            os.rename(tmp, folder)
        except OSError:  # built concurrently by another process: keep theirs
            if not (folder / "asset.json").exists():
                raise
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    log.info("object model %s", folder)
    return load_object_asset(folder)


def check_object_asset(folder: str | os.PathLike) -> str | None:
    """Why a built object folder cannot be used (a file missing, empty or unreadable, a model that does not
    compile), or None when it can."""
    folder = Path(folder)
    xml = folder / "object.xml"
    for f in (folder / "asset.json", folder / "part_points.npy", xml):
        if not f.is_file() or f.stat().st_size == 0:
            return f"{f.name} is missing or empty"
    try:
        meshes = [m.attrib["file"] for m in ElementTree.parse(xml).getroot().iter("mesh")]
    except (ElementTree.ParseError, KeyError) as e:
        return f"object.xml: {e}"
    for name in meshes:
        f = folder / name
        if not f.is_file() or f.stat().st_size == 0:
            return f"{name} is missing or empty"
    try:
        asset = load_object_asset(folder)
        mujoco.MjModel.from_xml_path(str(xml))
    except (OSError, ValueError, KeyError, TypeError) as e:
        return f"{type(e).__name__}: {str(e).strip().splitlines()[0] if str(e).strip() else ''}"
    if asset.part_points.ndim != 3 or not np.isfinite(asset.part_points).all():
        return "part_points.npy is not a finite (2, P, 3) array"
    return None


def load_object_asset(folder: str | os.PathLike) -> ObjectAsset:
    """Read a built object folder (asset.json, part_points.npy, object.xml)."""
    folder = Path(folder)
    info = json.loads((folder / "asset.json").read_text())
    return ObjectAsset(
        name=info["name"],
        folder=folder,
        xml=folder / "object.xml",
        part_points=np.load(folder / "part_points.npy"),
        hinge_range=tuple(info["hinge_range"]),
        masses=tuple(info["masses"]),
        coms=np.asarray(info["coms"]),
        hull_counts=tuple(info["hull_counts"]),
        key=info["key"],
        part_names=tuple(info["part_names"]),
    )
