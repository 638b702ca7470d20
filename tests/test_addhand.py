"""`python -m src.sim.hands add`: a seventh hand from two URDFs (a small two-finger hand made here)."""

from __future__ import annotations

import logging
from pathlib import Path

import mujoco
import numpy as np
import pytest
import trimesh
from conftest import last_line
from omegaconf import OmegaConf

from src.sim.handmodel import load_hand

TOY = """<robot name="toy_{side}">
  <link name="palm">
    <inertial><mass value="0.3"/><inertia ixx="3e-4" iyy="3e-4" izz="2e-4" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.04"/><geometry><box size="0.08 0.02 0.08"/></geometry></collision>
  </link>
  <joint name="thumb_j1" type="revolute">
    <parent link="palm"/><child link="thumb_l1"/><origin xyz="0.05 {y} 0.02" rpy="0 0.6 0"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="1.2" effort="1" velocity="3"/>
  </joint>
  <link name="thumb_l1">
    <inertial><mass value="0.02"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.02"/><geometry><cylinder radius="0.008" length="0.04"/></geometry></collision>
  </link>
  <joint name="thumb_j2" type="revolute">
    <parent link="thumb_l1"/><child link="thumb_l2"/><origin xyz="0 0 0.04"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="1.2" effort="1" velocity="3"/>
    <mimic joint="thumb_j1" multiplier="0.8" offset="0.1"/>
  </joint>
  <link name="thumb_l2">
    <inertial><mass value="0.01"/><inertia ixx="1e-7" iyy="1e-7" izz="1e-7" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.015"/><geometry><box size="0.015 0.015 0.03"/></geometry></collision>
  </link>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_l2"/><child link="thumb_tip"/><origin xyz="0 0 0.03"/>
  </joint>
  <link name="thumb_tip"/>
  <joint name="index_j1" type="revolute">
    <parent link="palm"/><child link="index_l1"/><origin xyz="-0.02 0 0.08"/>
    <axis xyz="0 1 0"/><limit lower="-0.2" upper="1.5" effort="1" velocity="3"/>
  </joint>
  <link name="index_l1">
    <inertial><mass value="0.02"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.025"/><geometry><box size="0.016 0.016 0.05"/></geometry></collision>
  </link>
  <joint name="index_j2" type="revolute">
    <parent link="index_l1"/><child link="index_l2"/><origin xyz="0 0 0.05"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="1.5" effort="1" velocity="3"/>
  </joint>
  <link name="index_l2">
    <inertial><mass value="0.01"/><inertia ixx="1e-7" iyy="1e-7" izz="1e-7" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><mesh filename="meshes/tip.stl"/></geometry></collision>
  </link>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_l2"/><child link="index_tip"/><origin xyz="0 0 0.035"/>
  </joint>
  <link name="index_tip"/>
</robot>
"""


@pytest.fixture
def toy_urdfs(tmp_path) -> tuple[Path, Path]:
    """A two-finger hand (thumb with a mimic joint, index with a mesh tip), left and right, no wrist."""
    src = tmp_path / "toy"
    (src / "meshes").mkdir(parents=True)
    tip = trimesh.creation.capsule(height=0.02, radius=0.008)
    tip.apply_translation([0, 0, 0.018])
    tip.export(src / "meshes" / "tip.stl")
    paths = []
    for side, y in (("left", 0.02), ("right", -0.02)):
        p = src / f"toy_{side}.urdf"
        p.write_text(TOY.format(side=side, y=y))
        paths.append(p)
    return paths[0], paths[1]


def test_add_makes_a_usable_hand(tmp_path, toy_urdfs, entry):
    import pytorch_kinematics as pk
    import torch

    left, right = toy_urdfs
    out = tmp_path / "repo"
    r = entry("src.sim.hands", "add", "name=toy", f"left_urdf={left}", f"right_urdf={right}", f"out_root={out}")
    assert r.returncode == 0, r.stderr
    yaml_path = Path(last_line(r.stdout))
    assert yaml_path == out / "conf" / "hand" / "toy.yaml"
    assert "confirm" in r.stderr and "gains" in r.stderr
    cfg = OmegaConf.load(yaml_path)
    text = yaml_path.read_text()
    assert text.count("CONFIRM") >= 3
    hand = load_hand(cfg, root=out)
    for s in hand.sides:
        prefix = "L" if s.side == "left" else "R"
        assert s.joints[:6] == tuple(
            f"{prefix}_forearm_{a}_link_joint" for a in ("tx", "ty", "tz", "roll", "pitch", "yaw")
        )
        assert (s.dof, s.num_actions, dict(s.mimic)) == (10, 9, {"thumb_j2": ("thumb_j1", 0.8, 0.1)})
        assert s.tip_links == ("thumb_tip", "index_tip") and s.retarget.human_idx == (16, 17)
        assert s.collision_bodies == ("palm", "thumb_l1", "thumb_l2", "index_l1", "index_l2")
        assert s.wrist_link == "palm"
        # Kinematics agree with the URDF (which has no wrist: at wrist zero its root is the world).
        logging.getLogger("pytorch_kinematics").setLevel(logging.ERROR)
        chain = pk.build_chain_from_urdf((left if s.side == "left" else right).read_bytes()).to(dtype=torch.float64)
        m = mujoco.MjModel.from_xml_path(str(s.mjcf))
        d = mujoco.MjData(m)
        rng = np.random.default_rng(0)
        act = rng.uniform(s.act_lower, s.act_upper, size=(5, s.num_actions))
        act[:, :6] = 0.0
        q = s.expand_mimic(act)
        names = chain.get_joint_parameter_names()
        fk = chain.forward_kinematics(torch.tensor(q[:, [s.joints.index(n) for n in names]]))
        for i in range(len(q)):
            d.qpos[:] = q[i]
            mujoco.mj_kinematics(m, d)
            for link in s.tip_links:
                np.testing.assert_allclose(d.site(f"{link}_site").xpos, fk[link].get_matrix()[i, :3, 3], atol=1e-6)
        # It simulates: random targets for a second, nothing diverges.
        d.qpos[:], d.ctrl[:] = s.rest_qpos, s.rest_act
        for _ in range(4):
            d.ctrl[6:] = rng.uniform(s.act_lower[6:], s.act_upper[6:])
            for _ in range(30):
                mujoco.mj_step(m, d)
        assert np.isfinite(d.qpos).all()


def test_add_refuses_an_existing_name(tmp_path, toy_urdfs, entry):
    left, right = toy_urdfs
    (tmp_path / "conf" / "hand").mkdir(parents=True)
    (tmp_path / "conf" / "hand" / "toy.yaml").write_text("name: toy\n")
    r = entry("src.sim.hands", "add", "name=toy", f"left_urdf={left}", f"right_urdf={right}", f"out_root={tmp_path}")
    assert r.returncode == 2 and "already exists" in r.stderr


def test_generated_numbers_read_back_as_the_same_floats_in_yaml_and_hydra():
    """The hand yaml is parsed by PyYAML when `add` builds the hand and by OmegaConf when a run loads it:
    a float such as 1e-05 must be a float to both (PyYAML wants 1.0e-05)."""
    import yaml
    from omegaconf import OmegaConf

    from src.sim.assets.addhand import _number, _scalar

    for v in (1e-5, -2.5e-12, 0.1, 1.5, 123456.789e9):
        for text in (_scalar(v), _number(v, ".10g")):
            a, b = yaml.safe_load(f"x: {text}")["x"], OmegaConf.create(f"x: {text}").x
            assert isinstance(a, float) and a == b == pytest.approx(v, rel=1e-5), text
