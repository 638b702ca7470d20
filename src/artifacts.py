"""The artifact contract: declared schemas for the `.npz` files that pipeline stages exchange.

Every artifact is one `.npz` holding its arrays plus a `__schema__` entry, a JSON string with the kind,
the schema version, the resolved sizes of the named dimensions, the provenance (the stage, the resolved
config it ran with and the keys of the artifacts it read) and small metadata (names, frame rate, metrics).
JSON rather than pickle, so every file loads with `allow_pickle=False`.

Named dimensions used across schemas:
    T frames, N object parts (bottom, top), P surface points per part, H human hand joints (21),
    V hand surface points, C raw contact points per frame, J robot joints per hand (wrist + fingers),
    Kp keypoints per hand, K robot collision links per hand, E evaluation episodes, S AUC thresholds,
    O observation size, A action size.

Writing is atomic (temp file in the same folder, then rename). Reading validates everything it can and
raises `ArtifactError` naming the file, the field and what was expected.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import os
import tempfile
import zipfile
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import numpy as np

log = logging.getLogger("artifacts")
SCHEMA_ENTRY = "__schema__"
SIDES = ("left", "right")


class ArtifactError(ValueError):
    """An artifact on disk is missing, unreadable, foreign, stale or malformed."""


@dataclass(frozen=True)
class Array:
    """One array of a schema: numpy dtype name, dims (names or fixed sizes), unit and meaning."""

    dtype: str
    dims: tuple[str | int, ...]
    unit: str = "-"
    doc: str = ""
    optional: bool = False
    finite: bool = True  # float arrays must hold no NaN/inf unless this is False


@dataclass(frozen=True)
class Schema:
    """A kind of artifact: its version and the arrays it holds."""

    kind: str
    version: int
    doc: str
    arrays: Mapping[str, Array]
    remake: str = ""  # the command that rebuilds this kind, quoted in errors

    def describe(self) -> str:
        lines = [f"{self.kind} (schema v{self.version}): {self.doc}"]
        for name, a in self.arrays.items():
            shape = "(" + ", ".join(str(d) for d in a.dims) + ")"
            opt = " optional" if a.optional else ""
            lines.append(f"  {name:28s} {a.dtype:8s} {shape:14s} [{a.unit}]{opt}  {a.doc}")
        return "\n".join(lines)


def _per_side(arrays: dict[str, Array]) -> dict[str, Array]:
    return {f"{side}/{name}": a for side in SIDES for name, a in arrays.items()}


SCHEMAS: dict[str, Schema] = {
    s.kind: s
    for s in [
        Schema(
            kind="demo",
            version=1,
            doc="One human bimanual demonstration clip: articulated object states and both hands, z up.",
            remake="python -m src.data.prepare clip=<clip>",
            arrays={
                "obj_pos": Array("float32", ("T", 3), "m", "object base (bottom part) position, world"),
                "obj_quat": Array("float32", ("T", 4), "wxyz", "object base orientation, world"),
                "obj_hinge": Array("float32", ("T",), "rad", "hinge angle of the top part about -z"),
                "part_points": Array("float32", ("N", "P", 3), "m", "surface points in each part frame"),
                **_per_side(
                    {
                        "joints": Array("float32", ("T", "H", 3), "m", "21 hand joints, ARCTIC/MANO order"),
                        "wrist_quat": Array("float32", ("T", 4), "wxyz", "global hand orientation"),
                        "verts": Array("float32", ("T", "V", 3), "m", "hand surface points", optional=True),
                        "contacts": Array(
                            "float32", ("T", "C", 3), "m", "object-surface contact points", optional=True
                        ),
                        "contact_part": Array(
                            "int8",
                            ("T", "C"),
                            "-",
                            "part of each contact: 0 bottom, 1 top, -1 none",
                            optional=True,
                        ),
                    }
                ),
            },
        ),
        Schema(
            kind="retarget",
            version=1,
            doc="Both robot hands retargeted to a demo: kinematic solution and object-aware physics replay.",
            remake="python -m src.retarget hand=<hand> clip=<clip>",
            arrays=_per_side(
                {
                    "qpos_kin": Array("float32", ("T", "J"), "m|rad", "kinematic retargeting, all joints"),
                    "qpos": Array("float32", ("T", "J"), "m|rad", "joints reached in the object-aware replay"),
                    "keypoints": Array("float32", ("T", "Kp", 3), "m", "keypoint positions in the replay"),
                    "wrist_pose": Array("float32", ("T", 7), "m|wxyz", "wrist link pose in the replay"),
                    "link_pos": Array("float32", ("T", "K", 3), "m", "collision-link centres in the replay"),
                }
            ),
        ),
        Schema(
            kind="contacts",
            version=1,
            doc="Demonstrated hand-object contacts retargeted to robot collision links (per part, link).",
            remake="python -m src.contact hand=<hand> clip=<clip>",
            arrays=_per_side(
                {
                    "pos": Array("float32", ("T", "N", "K", 3), "m", "mean contact point, object base frame"),
                    "valid": Array("bool", ("T", "N", "K"), "-", "part-link pair is in contact"),
                }
            ),
        ),
        Schema(
            kind="policy",
            version=1,
            doc="What is needed besides the network weights to run a trained policy.",
            remake="python -m src.rl.train ...",
            arrays={
                "obs_mean": Array("float32", ("O",), "-", "observation normaliser mean"),
                "obs_std": Array("float32", ("O",), "-", "observation normaliser std"),
                "action_low": Array("float32", ("A",), "-", "action lower bound"),
                "action_high": Array("float32", ("A",), "-", "action upper bound"),
            },
        ),
        Schema(
            kind="eval",
            version=1,
            doc="Deterministic rollouts with the virtual controllers off, scored by ADD-AUC.",
            remake="python -m src.eval.evaluate <run dir>",
            arrays={
                "achieved": Array("float32", ("E", "T", 8), "m|wxyz|rad", "object pos, quat, hinge reached"),
                "target": Array("float32", ("T", 8), "m|wxyz|rad", "demonstrated object pos, quat, hinge"),
                "add": Array("float32", ("E", "T", "N"), "m", "per-part ADD (NaN after termination)", finite=False),
                "alive": Array("bool", ("E", "T"), "-", "frame reached before any termination"),
                "thresholds": Array("float32", ("S",), "m", "ADD thresholds of the success curve"),
                "success": Array("float32", ("E", "S"), "-", "fraction of frames under each threshold"),
                "add_auc": Array("float32", ("E",), "-", "area under the success curve / 0.1 m"),
            },
        ),
    ]
}


def canonical_json(obj: Any) -> str:
    """Deterministic JSON (sorted keys, no spaces) used for hashing configs."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=_json_default)


def _json_default(o: Any) -> Any:
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, Path):
        return str(o)
    raise TypeError(f"not JSON-serialisable: {type(o).__name__}")


@dataclass
class Provenance:
    """Where an artifact came from: the stage, the config it depends on, and its inputs' keys."""

    stage: str
    config: dict[str, Any]
    inputs: dict[str, str] = field(default_factory=dict)  # role -> provenance key of the input

    @property
    def key(self) -> str:
        payload = canonical_json({"stage": self.stage, "config": self.config, "inputs": self.inputs})
        return hashlib.sha256(payload.encode()).hexdigest()[:16]

    def to_dict(self) -> dict[str, Any]:
        return {"stage": self.stage, "config": self.config, "inputs": self.inputs, "key": self.key}


@dataclass
class Artifact:
    """A loaded (validated) artifact."""

    kind: str
    arrays: dict[str, np.ndarray]
    provenance: Provenance
    meta: dict[str, Any]
    dims: dict[str, int]
    path: Path | None = None

    def __getitem__(self, name: str) -> np.ndarray:
        return self.arrays[name]

    def get(self, name: str) -> np.ndarray | None:
        return self.arrays.get(name)

    @property
    def key(self) -> str:
        return self.provenance.key


def _check_arrays(
    schema: Schema, arrays: Mapping[str, np.ndarray], where: str, recorded: Mapping[str, int] | None = None
) -> dict[str, int]:
    """Validate names, dtypes, shapes and finiteness; return the resolved named dims.

    `recorded` are the dims the file's header claims; each array is checked against them first.
    """
    dims: dict[str, int] = dict(recorded or {})
    dim_source: dict[str, str] = {d: SCHEMA_ENTRY for d in dims}
    unknown = sorted(set(arrays) - set(schema.arrays))
    if unknown:
        raise ArtifactError(f"{where}: field '{unknown[0]}' is not part of the {schema.kind} schema")
    for name, spec in schema.arrays.items():
        if name not in arrays:
            if spec.optional:
                continue
            raise ArtifactError(f"{where}: field '{name}' is missing (expected {spec.dtype} {spec.dims})")
        a = arrays[name]
        if not isinstance(a, np.ndarray):
            raise ArtifactError(f"{where}: field '{name}' is a {type(a).__name__}, expected a numpy array")
        if a.dtype != np.dtype(spec.dtype):
            raise ArtifactError(f"{where}: field '{name}' has dtype {a.dtype}, expected {spec.dtype}")
        if a.ndim != len(spec.dims):
            raise ArtifactError(
                f"{where}: field '{name}' has shape {a.shape}, expected {len(spec.dims)} dims {spec.dims}"
            )
        for axis, (size, d) in enumerate(zip(a.shape, spec.dims, strict=True)):
            if isinstance(d, int):
                if size != d:
                    raise ArtifactError(
                        f"{where}: field '{name}' has shape {a.shape}, expected size {d} on axis {axis} {spec.dims}"
                    )
            elif d in dims and dims[d] != size:
                raise ArtifactError(
                    f"{where}: field '{name}' has {d}={size} on axis {axis}, but '{dim_source[d]}' has {d}={dims[d]}"
                )
            else:
                dims.setdefault(d, size)
                dim_source.setdefault(d, name)
        if spec.finite and a.dtype.kind == "f" and not np.isfinite(a).all():
            bad = int((~np.isfinite(a)).sum())
            raise ArtifactError(f"{where}: field '{name}' holds {bad} non-finite values (NaN or inf)")
    return dims


def save(
    path: str | os.PathLike,
    kind: str,
    arrays: Mapping[str, np.ndarray],
    provenance: Provenance,
    meta: Mapping[str, Any] | None = None,
) -> Path:
    """Validate `arrays` against the schema of `kind` and write them atomically to `path`."""
    path = Path(path)
    if path.suffix != ".npz":
        raise ArtifactError(f"{path}: artifact files end in .npz")
    schema = SCHEMAS[kind]
    arrays = {k: np.asarray(v) for k, v in arrays.items()}
    dims = _check_arrays(schema, arrays, f"{path} (writing)")
    header = {
        "kind": kind,
        "version": schema.version,
        "dims": dims,
        "provenance": provenance.to_dict(),
        "meta": dict(meta or {}),
    }
    payload = {SCHEMA_ENTRY: np.array(canonical_json(header))}
    payload.update(arrays)
    with atomic_file(path, "wb") as f:
        np.savez_compressed(f, **payload)  # eval artifacts are committed; their deterministic episodes repeat
        f.flush()
        os.fsync(f.fileno())
    return path


@contextlib.contextmanager
def atomic_file(path: Path, mode: str = "w", newline: str | None = None) -> Iterator[IO]:
    """Open a temp file beside `path`; on success it is renamed onto `path`, on failure removed. `newline` as
    for `open` (text modes; `""` for the csv module)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, mode, newline=newline) as f:
            yield f
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _read_header(npz: Any, where: str) -> dict[str, Any]:
    if SCHEMA_ENTRY not in npz.files:
        raise ArtifactError(f"{where}: not a project artifact (no '{SCHEMA_ENTRY}' entry)")
    try:
        header = json.loads(str(npz[SCHEMA_ENTRY][()]))
        for k in ("kind", "version", "dims", "provenance", "meta"):
            header[k]  # noqa: B018 - presence check
    except (ValueError, KeyError, TypeError) as e:
        raise ArtifactError(f"{where}: field '{SCHEMA_ENTRY}' is malformed ({e})") from None
    return header


def _open(path: Path) -> Any:
    if not path.exists():
        raise ArtifactError(f"{path}: no such file")
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as e:
        raise ArtifactError(f"{path}: not a readable .npz file (truncated or corrupted?): {e}") from None


def _check_kind(header: dict[str, Any], kind: str, where: str) -> Schema:
    schema = SCHEMAS[kind]
    if header["kind"] != kind:
        raise ArtifactError(f"{where}: is a '{header['kind']}' artifact, expected '{kind}'")
    if header["version"] != schema.version:
        raise ArtifactError(
            f"{where}: field '{SCHEMA_ENTRY}' says {kind} schema v{header['version']}, this code reads "
            f"v{schema.version}; rebuild it with `{schema.remake}`"
        )
    return schema


def load(path: str | os.PathLike, kind: str) -> Artifact:
    """Load and validate an artifact of `kind`; raise `ArtifactError` on any mismatch."""
    path = Path(path)
    where = str(path)
    with _open(path) as npz:
        header = _read_header(npz, where)
        schema = _check_kind(header, kind, where)
        arrays: dict[str, np.ndarray] = {}
        for name in npz.files:
            if name == SCHEMA_ENTRY:
                continue
            try:
                arrays[name] = npz[name]
            except (OSError, ValueError, zipfile.BadZipFile, EOFError) as e:
                raise ArtifactError(f"{where}: field '{name}' cannot be read (truncated?): {e}") from None
    dims = _check_arrays(schema, arrays, where, recorded=header["dims"])
    if dims != header["dims"]:
        raise ArtifactError(f"{where}: field '{SCHEMA_ENTRY}' records dims {header['dims']}, arrays have {dims}")
    p = header["provenance"]
    prov = Provenance(stage=p["stage"], config=p["config"], inputs=p["inputs"])
    if prov.key != p.get("key"):
        raise ArtifactError(f"{where}: field '{SCHEMA_ENTRY}' provenance key does not match its content")
    return Artifact(kind=kind, arrays=arrays, provenance=prov, meta=header["meta"], dims=dims, path=path)


def stored_key(path: str | os.PathLike, kind: str) -> str | None:
    """The provenance key of a readable artifact of `kind` at `path`, or None if absent or unusable."""
    path = Path(path)
    try:
        with _open(path) as npz:
            header = _read_header(npz, str(path))
            _check_kind(header, kind, str(path))
            return str(header["provenance"]["key"])
    except ArtifactError:
        return None


def load_if_current(path: str | os.PathLike, kind: str, key: str) -> Artifact | None:
    """The artifact at `path` if it exists, validates and was made for provenance `key`; else None, with a
    warning line naming the file and what is wrong when a file is there but unusable (it is rebuilt)."""
    path = Path(path)
    if not path.exists():
        return None
    try:
        art = load(path, kind)
    except ArtifactError as e:
        log.warning("cached %s is unusable, rebuilding it: %s", kind, e)
        return None
    if art.key != key:
        log.info("%s was made with other settings (provenance %s, now %s); rebuilding it", path, art.key, key)
        return None
    return art


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    """Write a text file (a table, a report) through a temp file and a rename: never half-written."""
    path = Path(path)
    with atomic_file(path) as f:
        f.write(text)
    return path
