"""The artifact contract: round trip, provenance, and one clear error for each kind of bad file."""

from __future__ import annotations

import zipfile

import numpy as np
import pytest

from src import artifacts
from src.artifacts import ArtifactError, Provenance


def demo_arrays(T: int = 5, P: int = 7) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(0)
    a = {
        "obj_pos": rng.normal(size=(T, 3)).astype(np.float32),
        "obj_quat": np.tile(np.array([1, 0, 0, 0], np.float32), (T, 1)),
        "obj_hinge": np.linspace(0, 1, T, dtype=np.float32),
        "part_points": rng.normal(size=(2, P, 3)).astype(np.float32),
    }
    for s in ("left", "right"):
        a[f"{s}/joints"] = rng.normal(size=(T, 21, 3)).astype(np.float32)
        a[f"{s}/wrist_quat"] = np.tile(np.array([1, 0, 0, 0], np.float32), (T, 1))
    return a


PROV = Provenance(stage="data", config={"clip": "lidbox-0-5"}, inputs={})


def test_round_trip(tmp_path):
    arrays = demo_arrays()
    path = artifacts.save(tmp_path / "demo.npz", "demo", arrays, PROV, meta={"fps": 60})
    art = artifacts.load(path, "demo")
    assert art.dims == {"T": 5, "N": 2, "P": 7, "H": 21}
    assert art.meta == {"fps": 60}
    assert art.key == PROV.key
    for k, v in arrays.items():
        np.testing.assert_array_equal(art[k], v)
    assert not [p for p in tmp_path.iterdir() if p.name != "demo.npz"], "temp files left behind"


def test_saved_compressed(tmp_path):
    # results/ commits eval artifacts and every device call carries the tree, so their size counts
    arrays = {k: np.zeros_like(v) for k, v in demo_arrays(T=200).items()}
    path = artifacts.save(tmp_path / "demo.npz", "demo", arrays, PROV)
    with zipfile.ZipFile(path) as z:
        assert {i.compress_type for i in z.infolist()} == {zipfile.ZIP_DEFLATED}
    assert path.stat().st_size < sum(v.nbytes for v in arrays.values()) / 10


def test_provenance_key_tracks_config_and_inputs(tmp_path):
    path = artifacts.save(tmp_path / "demo.npz", "demo", demo_arrays(), PROV)
    assert artifacts.load_if_current(path, "demo", PROV.key) is not None
    other = Provenance(stage="data", config={"clip": "lidbox-0-6"})
    assert other.key != PROV.key
    assert artifacts.load_if_current(path, "demo", other.key) is None
    assert Provenance("data", {"clip": "lidbox-0-5"}, {"demo": "abc"}).key != PROV.key
    assert artifacts.load_if_current(tmp_path / "missing.npz", "demo", PROV.key) is None


def test_missing_file(tmp_path):
    with pytest.raises(ArtifactError, match="no such file"):
        artifacts.load(tmp_path / "nope.npz", "demo")


def test_corrupted_file(tmp_path):
    path = tmp_path / "demo.npz"
    path.write_bytes(b"this is not an npz file at all" * 10)
    with pytest.raises(ArtifactError, match=r"demo\.npz: not a readable \.npz"):
        artifacts.load(path, "demo")


def test_truncated_file(tmp_path):
    path = artifacts.save(tmp_path / "demo.npz", "demo", demo_arrays(T=200), PROV)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(ArtifactError, match=r"demo\.npz: .*(truncated|corrupted)"):
        artifacts.load(path, "demo")


def test_foreign_npz(tmp_path):
    path = tmp_path / "foreign.npz"
    np.savez(path, x=np.zeros(3))
    with pytest.raises(ArtifactError, match="not a project artifact"):
        artifacts.load(path, "demo")


def test_wrong_kind(tmp_path):
    path = artifacts.save(tmp_path / "demo.npz", "demo", demo_arrays(), PROV)
    with pytest.raises(ArtifactError, match="is a 'demo' artifact, expected 'retarget'"):
        artifacts.load(path, "retarget")


def test_older_schema_version(tmp_path, monkeypatch):
    path = artifacts.save(tmp_path / "demo.npz", "demo", demo_arrays(), PROV)
    newer = artifacts.Schema(**{**artifacts.SCHEMAS["demo"].__dict__, "version": 99})
    monkeypatch.setitem(artifacts.SCHEMAS, "demo", newer)
    with pytest.raises(ArtifactError, match=r"schema v1, this code reads v99; rebuild it with `python -m src\.data"):
        artifacts.load(path, "demo")
    assert artifacts.load_if_current(path, "demo", PROV.key) is None


@pytest.mark.parametrize(
    "mutate, message",
    [
        (lambda a: a.pop("obj_hinge"), r"field 'obj_hinge' is missing"),
        (lambda a: a.update(obj_pos=a["obj_pos"].astype(np.float64)), r"field 'obj_pos' has dtype float64"),
        (lambda a: a.update(obj_quat=a["obj_quat"][:, :3]), r"field 'obj_quat' has shape \(5, 3\)"),
        (
            lambda a: a.update(obj_hinge=a["obj_hinge"][:4]),
            r"field 'obj_hinge' has T=4 .* but 'obj_pos' has T=5",
        ),
        (lambda a: a["obj_pos"].__setitem__((0, 0), np.nan), r"field 'obj_pos' holds 1 non-finite"),
        (lambda a: a.update(extra=np.zeros(2)), r"field 'extra' is not part of the demo schema"),
    ],
)
def test_bad_arrays_name_the_field(tmp_path, mutate, message):
    arrays = demo_arrays()
    mutate(arrays)
    with pytest.raises(ArtifactError, match=message):
        artifacts.save(tmp_path / "demo.npz", "demo", arrays, PROV)
    assert not list(tmp_path.iterdir()), "a rejected artifact must leave nothing on disk"


def test_tampered_file_is_rejected_on_load(tmp_path):
    """A file written by someone else with a wrong shape is caught when read, not only when written."""
    arrays = demo_arrays()
    good = artifacts.save(tmp_path / "demo.npz", "demo", arrays, PROV)
    with np.load(good) as z:
        content = {k: z[k] for k in z.files}
    content["left/joints"] = content["left/joints"][:, :20]
    np.savez(tmp_path / "bad.npz", **content)
    with pytest.raises(
        ArtifactError, match=r"bad\.npz: field 'left/joints' has H=20 on axis 1, but '__schema__' has H=21"
    ):
        artifacts.load(tmp_path / "bad.npz", "demo")


def test_interrupted_write_leaves_old_file(tmp_path, monkeypatch):
    path = artifacts.save(tmp_path / "demo.npz", "demo", demo_arrays(), PROV)
    before = path.read_bytes()

    def boom(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(artifacts.os, "replace", boom)
    with pytest.raises(KeyboardInterrupt):
        artifacts.save(path, "demo", demo_arrays(T=9), PROV)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["demo.npz"]


def test_every_schema_describes_itself():
    for kind, schema in artifacts.SCHEMAS.items():
        text = schema.describe()
        assert text.startswith(f"{kind} (schema v{schema.version})")
        for name in schema.arrays:
            assert name in text
