"""Bad input stops with one clear message naming the file or option, and leaves nothing half-written."""

from __future__ import annotations

import numpy as np
import pytest
from data_fixtures import T, make_arctic_raw, processed_dict, write_arctic_template, write_object_npy, write_processed

from src.app.store import Store
from src.errors import StageError


@pytest.fixture
def arctic(tmp_path):
    return make_arctic_raw(tmp_path / "arctic")


@pytest.fixture
def fails(compose, tmp_path):
    """fails(message regex, *overrides): prepare raises StageError matching it and writes no demo."""
    cache = tmp_path / "cache"

    def _fails(message, *overrides):
        cfg = compose(f"paths.cache={cache}", *overrides)
        with pytest.raises(StageError, match=message) as e:
            Store(cfg).demo()
        assert "\n" not in str(e.value)
        demo_dir = cache / "demo"
        assert not demo_dir.exists() or not list(demo_dir.iterdir()), "a failed prepare left files behind"
        leftovers = [p for p in cache.rglob(".*") if p.name != ".coacd"] if cache.exists() else []
        assert not leftovers, f"temporary files left: {leftovers}"
        return str(e.value)

    return _fails


def test_unknown_object_lists_what_exists(arctic, fails):
    msg = fails(r"unknown object 'ketchup'.*found: boxy", "clip=ketchup-0-10", f"data.root={arctic}")
    assert str(arctic) in msg


def test_non_synthetic_object_without_root(fails):
    fails(r"'ketchup' is not a built-in synthetic object \(lidbox, booklet, clamshell\).*data\.root",
          "clip=ketchup-0-10")  # fmt: skip


def test_unknown_subject(arctic, fails):
    fails(r"subject s07 not found in .*raw_seqs \(found: s01\)", "clip=boxy-0-10-s07", f"data.root={arctic}")


def test_unknown_sequence(arctic, fails):
    fails(r"no sequence boxy_use_03 .*found: boxy_use_01", "clip=boxy-0-10-u03", f"data.root={arctic}")


def test_clip_outside_the_sequence(arctic, fails):
    fails(rf"boxy-20-60: frames 20-60 are outside sequence s01/boxy_use_01, which has {T} frames", "clip=boxy-20-60",
          f"data.root={arctic}")  # fmt: skip


def test_nan_in_source_names_file_and_field(tmp_path, fails):
    root = make_arctic_raw(tmp_path / "arctic")
    table = np.load(root / "raw_seqs/s01/boxy_use_01.object.npy")
    table[7, 5] = np.nan
    write_object_npy(root, table=table)
    fails(r"boxy_use_01\.object\.npy: field 'object .*' holds NaN or inf \(first at index \(7, 5\)\)",
          "clip=boxy-0-10", f"data.root={root}", "data.format=arctic_raw")  # fmt: skip


def test_wrong_shape(tmp_path, fails):
    root = make_arctic_raw(tmp_path / "arctic")
    write_object_npy(root, table=np.zeros((T, 6), np.float32))
    fails(r"object\.npy: field .* has shape \(40, 6\), expected \(\*, 7\)", "clip=boxy-0-10", f"data.root={root}",
          "data.format=arctic_raw")  # fmt: skip


def test_wrong_joint_shape_in_processed(tmp_path, fails):
    root = tmp_path / "arctic"
    write_arctic_template(root)
    d = processed_dict()
    d["world_coord"]["joints.left"] = d["world_coord"]["joints.left"][:, :16]
    write_processed(root, data=d)
    fails(r"boxy_use_01\.npy: field 'world_coord\.joints\.left' has shape \(40, 16, 3\), expected \(\*, 21, 3\)",
          "clip=boxy-0-10", f"data.root={root}")  # fmt: skip


def test_missing_field_in_processed(tmp_path, fails):
    root = tmp_path / "arctic"
    write_arctic_template(root)
    d = processed_dict()
    del d["params"]["obj_arti"]
    write_processed(root, data=d)
    fails(r"boxy_use_01\.npy: field 'params\.obj_arti' is missing", "clip=boxy-0-10", f"data.root={root}")


def test_mesh_that_does_not_load(arctic, fails):
    (arctic / "meta/object_vtemplates/boxy/mesh.obj").write_text("v 1 2\nf 1 2 x\n")
    fails(r"mesh\.obj: not a readable OBJ mesh \(line 1", "clip=boxy-0-10", f"data.root={arctic}",
          "data.format=arctic_raw")  # fmt: skip


def test_missing_mesh(arctic, fails):
    (arctic / "meta/object_vtemplates/boxy/mesh.obj").unlink()
    fails(r"mesh\.obj: mesh file not found", "clip=boxy-0-10", f"data.root={arctic}", "data.format=arctic_raw")


def test_part_labels_that_do_not_match_the_mesh(arctic, fails):
    (arctic / "meta/object_vtemplates/boxy/parts.json").write_text("[0, 1, 1]")
    fails(r"parts\.json: has 3 labels but .*mesh\.obj has 16 vertices", "clip=boxy-0-10", f"data.root={arctic}",
          "data.format=arctic_raw")  # fmt: skip


def test_raw_hands_need_processed_or_mano(tmp_path, fails):
    root = tmp_path / "arctic"
    write_arctic_template(root)
    write_object_npy(root)
    fails(r"hands for s01/boxy_use_01 need either a processed sequence .* or data\.mano_dir", "clip=boxy-0-10",
          f"data.root={root}")  # fmt: skip


def test_missing_mano_model(tmp_path, fails):
    root = tmp_path / "arctic"
    write_arctic_template(root)
    write_object_npy(root)
    (root / "raw_seqs/s01/boxy_use_01.mano.npy").write_bytes(b"")
    fails(r"boxy_use_01\.mano\.npy: not a readable ARCTIC MANO parameters file", "clip=boxy-0-10", f"data.root={root}",
          f"data.mano_dir={tmp_path}")  # fmt: skip


def test_missing_root_and_bad_options(tmp_path, fails):
    fails(r"data\.root: folder .*nowhere does not exist", "clip=boxy-0-10", f"data.root={tmp_path / 'nowhere'}")
    fails(r"data\.format: unknown format 'mocap'; valid: auto, synthetic", "data.format=mocap")
    fails(r"data\.playback: unknown mode 'fast'", "data.playback=fast")
    fails(r"synthetic object 'lidbox' has one sequence, s01/u01", "clip=lidbox-0-100-s02")
    fails(r"unknown synthetic object 'ketchup'", "clip=ketchup-0-100", "data.format=synthetic")
    fails(r"holds no ARCTIC .* or DexMachina .* data", "clip=boxy-0-10", f"data.root={tmp_path}")


def test_entry_exits_2_with_one_line(tmp_path, entry):
    r = entry("src.data.prepare", "clip=ketchup-0-100", f"paths.cache={tmp_path}")
    assert r.returncode == 2
    assert r.stderr.strip().splitlines()[-1].startswith("prepare: clip ketchup-0-100: 'ketchup' is not a built-in")
    assert r.stdout.strip() == ""
