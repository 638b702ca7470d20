"""Object assets: the MJCF contract the scene builder relies on, masses from density, the CoACD cache."""

from __future__ import annotations

import dataclasses
import time

import mujoco
import numpy as np
import pytest
import trimesh

from src.data.meshes import Mesh, cap_holes, is_closed, read_obj, submesh
from src.data.objects import ObjectParams, PartMeshes, build_object_asset, convex_decomposition


def box(lo, hi) -> Mesh:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    t = trimesh.creation.box(extents=hi - lo)
    t.apply_translation((lo + hi) / 2)
    return Mesh(np.asarray(t.vertices), np.asarray(t.faces))


def l_shape() -> Mesh:
    """A non-convex part: two overlapping boxes forming an L (not a single manifold surface)."""
    a, b = box((-0.10, -0.04, -0.05), (0.0, 0.0, 0.05)), box((-0.10, -0.04, -0.05), (-0.08, 0.06, 0.05))
    return Mesh(np.concatenate([a.vertices, b.vertices]), np.concatenate([a.faces, b.faces + len(a.vertices)]))


def configured(density: float = 400.0) -> ObjectParams:
    """The object parameters of the composed config (conf/config.yaml `data`), at another density."""
    from src.app.config import section
    from src.entry import compose

    p = section(compose([]), "data").object_params
    return dataclasses.replace(p, physics=dataclasses.replace(p.physics, density=density))


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    cache = tmp_path_factory.mktemp("objcache")
    parts = PartMeshes("widget", bottom=l_shape(), top=box((-0.10, 0.06, -0.05), (0.0, 0.07, 0.05)))
    t0 = time.time()
    asset = build_object_asset(parts, (0.0, 1.5), configured(), cache)
    return cache, parts, asset, time.time() - t0


def test_mjcf_contract(built):
    _, _, asset, _ = built
    spec = mujoco.MjSpec.from_file(str(asset.xml))
    assert spec.modelname == "widget"
    model = spec.compile()
    bottom, top = model.body("bottom"), model.body("top")
    assert bottom.parentid[0] == 0 and top.parentid[0] == bottom.id
    np.testing.assert_allclose(model.body_pos[top.id], 0.0)
    root, hinge = model.joint("root"), model.joint("hinge")
    assert root.type[0] == mujoco.mjtJoint.mjJNT_FREE and root.bodyid[0] == bottom.id
    assert hinge.type[0] == mujoco.mjtJoint.mjJNT_HINGE and hinge.bodyid[0] == top.id
    np.testing.assert_allclose(model.jnt_axis[hinge.id], [0, 0, -1])
    np.testing.assert_allclose(model.jnt_range[hinge.id], [0.0, 1.5])
    assert model.dof_damping[model.jnt_dofadr[hinge.id]] == pytest.approx(configured().physics.hinge_damping)
    for i in range(model.ngeom):
        g = model.geom(i)
        part = "bottom" if g.bodyid[0] == bottom.id else "top"
        assert g.name.startswith(part + "_")
        if "_hull" in g.name:
            assert (g.contype[0], g.conaffinity[0], g.group[0]) == (1, 7, 3)
            assert g.friction[0] == pytest.approx(1.0)
            assert model.mesh_vertnum[g.dataid[0]] <= 48
        else:
            assert g.name == f"{part}_visual" and (g.contype[0], g.conaffinity[0], g.group[0]) == (0, 0, 2)
    assert 2 <= asset.hull_counts[0] <= 12 and asset.hull_counts[1] >= 1  # the L needs more than one hull
    assert asset.part_points.shape == (2, 800, 3)
    files = {p.name for p in asset.folder.iterdir()}
    assert {"object.xml", "asset.json", "part_points.npy", "bottom_visual.obj", "top_visual.obj"} <= files


def test_masses_from_density(built):
    _, _, asset, _ = built
    model = mujoco.MjModel.from_xml_path(str(asset.xml))
    top_volume = 0.10 * 0.01 * 0.10
    assert asset.masses[1] == pytest.approx(400.0 * top_volume, rel=1e-6)
    assert model.body_mass[model.body("top").id] == pytest.approx(asset.masses[1], rel=1e-5)
    np.testing.assert_allclose(asset.coms[1], [-0.05, 0.065, 0.0], atol=1e-9)
    # the L is not watertight as given: its mass comes from the hulls (about its true volume, 0.00052 m^3)
    assert 400.0 * 0.0004 < asset.masses[0] < 400.0 * 0.0007


def test_attach_and_simulate(built):
    """The scene builder attaches the model with MjSpec; it must compile elsewhere and rest stably."""
    _, _, asset, _ = built
    scene = mujoco.MjSpec()
    scene.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[1, 1, 0.1], contype=4, conaffinity=1)
    frame = scene.worldbody.add_frame(pos=[0, 0, 0.05], quat=[0.7071068, 0.7071068, 0, 0])
    scene.attach(mujoco.MjSpec.from_file(str(asset.xml)), frame=frame, prefix="obj/")
    model = scene.compile()
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, 600)
    assert np.isfinite(data.qpos).all()
    assert np.abs(data.qvel).max() < 0.05  # came to rest on the floor
    assert 0.0 < data.xpos[model.body("obj/bottom").id][2] < 0.1


def test_reused_from_cache_and_coacd_cached(built):
    cache, parts, asset, _ = built
    coacd_files = sorted((cache / "coacd").iterdir())

    def stamps() -> dict[str, tuple[int, int]]:  # every file of the object cache: (mtime in ns, size)
        return {str(p): (p.stat().st_mtime_ns, p.stat().st_size) for p in (cache / "objects").rglob("*")}

    before = stamps()
    again = build_object_asset(parts, (0.0, 1.5), configured(), cache)
    assert again.folder == asset.folder
    assert stamps() == before  # reused as it is: nothing rebuilt, rewritten or left beside it
    other = build_object_asset(parts, (0.0, 2.0), configured(), cache)  # new model, same hulls
    assert other.folder != asset.folder and other.hull_counts == asset.hull_counts
    assert sorted((cache / "coacd").iterdir()) == coacd_files
    hulls = convex_decomposition(cap_holes(parts.bottom), configured().coacd, cache)
    assert len(hulls) == asset.hull_counts[0]
    np.testing.assert_array_equal(other.part_points, asset.part_points)


def test_split_and_cap(tmp_path):
    """Splitting a closed mesh by labels leaves an open seam; capping closes it."""
    t = trimesh.creation.icosphere(subdivisions=2, radius=0.05)
    labels = (t.vertices[:, 2] > 0).astype(int)
    half = submesh(Mesh(np.asarray(t.vertices), np.asarray(t.faces)), labels == 1)
    assert not is_closed(half) and is_closed(cap_holes(half))
    p = tmp_path / "m.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n")
    m = read_obj(p)
    assert m.vertices.shape == (4, 3) and m.faces.shape == (4, 3) and is_closed(m)
