"""DexMachina's processed demonstrations: metres and wxyz pass through, contacts map to our part ids,
the shipped convex parts replace CoACD."""

from __future__ import annotations

import mujoco
import numpy as np
from data_fixtures import T, boxy_joints, boxy_state, make_dexmachina

from src.app.store import Store
from src.data.demo import load_demo, object_xml
from src.data.rotations import aa_to_quat


def test_dexmachina_layout(compose, tmp_path):
    root = make_dexmachina(tmp_path / "arctic")
    cfg = compose("clip=boxy-5-35", f"data.root={root}", f"paths.cache={tmp_path / 'cache'}")
    demo = load_demo(Store(cfg).demo().path)
    s = boxy_state()
    assert demo.meta["source"] == "dexmachina" and demo.meta["fps"] == 30.0
    np.testing.assert_allclose(demo["obj_pos"], s["trans_mm"][5:35] / 1000.0, atol=1e-6)
    np.testing.assert_allclose(demo["obj_quat"], aa_to_quat(s["aa"][5:35]), atol=1e-6)
    np.testing.assert_allclose(demo["obj_hinge"], s["hinge"][5:35], atol=1e-6)
    np.testing.assert_allclose(demo["left/joints"], boxy_joints("left")[5:35])
    np.testing.assert_allclose(demo["right/wrist_quat"][0], [0, 0, 0, 1])
    part = demo["left/contact_part"]
    assert part.shape == (30, 50) and part.dtype == np.int8
    assert (part[:, :5] == 1).all() and (part[:, 5:9] == 0).all() and (part[:, 9:] == -1).all()
    np.testing.assert_allclose(demo["left/contacts"][:, :9], np.broadcast_to([0.01, 0.02, 0.03], (30, 9, 3)))
    assert not demo["left/contacts"][:, 9:].any()
    assert "left/verts" not in demo.arrays
    # the two convex halves of the bottom and the one of the top are the collision hulls
    model = mujoco.MjModel.from_xml_path(str(object_xml(demo)))
    names = [model.geom(i).name for i in range(model.ngeom)]
    assert [n for n in names if "hull" in n] == ["bottom_hull0", "bottom_hull1", "top_hull0"]
    assert len(demo["obj_hinge"]) == 30 < T
