"""Entry `python -m src.eval.render <run dir or checkpoint>`: an MP4 and a PNG strip of one deterministic
rollout (virtual controllers off), with the demonstrated object drawn as a translucent ghost beside the
achieved one.

Rendering is offscreen through MuJoCo: MUJOCO_GL=egl (GPU machine, or Mesa's software EGL on a CPU-only
machine) or osmesa; the first that works is used unless MUJOCO_GL is set. The rollout runs in the
environment on any backend; its states are then replayed into a render copy of the scene that has two
extra mocap bodies (the ghost parts) and no other change, so the qpos layout is the same.
"""

from __future__ import annotations

import logging
import os
import subprocess
import sys
from pathlib import Path


def choose_gl() -> str:
    """The first offscreen GL backend MuJoCo can open here (MUJOCO_GL wins when set)."""
    probe = "import mujoco; m = mujoco.MjModel.from_xml_string('<mujoco/>'); mujoco.Renderer(m, 8, 8)"
    for gl in ("egl", "osmesa"):
        env = {**os.environ, "MUJOCO_GL": gl}
        if subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, timeout=120).returncode == 0:
            return gl
    return "none"


# MuJoCo picks its GL backend when it is first imported, so this comes first
if "MUJOCO_GL" not in os.environ and "mujoco" not in sys.modules:
    os.environ["MUJOCO_GL"] = choose_gl()

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402
from omegaconf import DictConfig  # noqa: E402

from src import quat  # noqa: E402
from src.app.env import make_env  # noqa: E402
from src.app.evaluation import load_policy, rollout  # noqa: E402
from src.app.store import Store  # noqa: E402
from src.data.demo import HINGE_AXIS  # noqa: E402
from src.data.demo import object_xml as demo_object_xml  # noqa: E402
from src.entry import stage_main  # noqa: E402
from src.errors import StageError  # noqa: E402
from src.eval.evaluate import resolve_target  # noqa: E402
from src.sim.layout import add_sensors  # noqa: E402
from src.sim.scene import build_scene  # noqa: E402

log = logging.getLogger("render")
GHOST_RGBA = (0.2, 0.9, 0.3, 0.35)


def add_ghost(spec: mujoco.MjSpec) -> None:
    """Visual-only copies of the object's geoms on two mocap bodies `ghost/bottom`, `ghost/top`."""
    for part in ("bottom", "top"):
        src = spec.body(f"object/{part}")
        ghost = spec.worldbody.add_body(name=f"ghost/{part}", mocap=True)
        visual = [g for g in src.geoms if g.contype == 0 and g.conaffinity == 0]
        for g in visual or src.geoms:
            ghost.add_geom(
                type=g.type,
                size=g.size,
                pos=g.pos,
                quat=g.quat,
                meshname=g.meshname,
                contype=0,
                conaffinity=0,
                group=1,
                rgba=GHOST_RGBA,
                density=0,
            )


def render_model(store: Store, object_xml: Path) -> mujoco.MjModel:
    """The run's scene (the hand model the store loaded for its environment) with the ghost of the demo."""
    scene = build_scene(store.hand(), object_xml, store.settings("sim"))
    add_sensors(scene)
    add_ghost(scene.spec)
    return scene.compile()


def frames(model: mujoco.MjModel, qpos: np.ndarray, target: np.ndarray, size: tuple[int, int]) -> list[np.ndarray]:
    """qpos (T, nq) achieved states, target (T, 8) demo object states -> RGB frames."""
    data = mujoco.MjData(model)
    renderer = mujoco.Renderer(model, size[1], size[0])
    cam = mujoco.MjvCamera()
    cam.lookat[:] = target[0, :3]
    cam.distance, cam.azimuth, cam.elevation = 0.6, 90.0, -20.0
    bottom, top = (model.body(f"ghost/{p}").mocapid[0] for p in ("bottom", "top"))
    t = torch.as_tensor(target)
    q_top = quat.mul(t[:, 3:7], quat.about_axis(torch.tensor(HINGE_AXIS), t[:, 7])).numpy()
    out = []
    for k in range(len(qpos)):
        data.qpos[:] = qpos[k]
        data.mocap_pos[bottom] = data.mocap_pos[top] = target[k, :3]
        data.mocap_quat[bottom], data.mocap_quat[top] = target[k, 3:7], q_top[k]
        mujoco.mj_forward(model, data)
        renderer.update_scene(data, cam)
        out.append(renderer.render().copy())
    renderer.close()
    return out


def record_rollout(store: Store, checkpoint: Path | None) -> tuple[np.ndarray, np.ndarray, Path]:
    """One deterministic episode: qpos per frame (T, nq), demo object states (T, 8), object model path."""
    env = make_env(store, 1)
    policy = load_policy(checkpoint, store.cfg, 1, env.device)[0] if checkpoint is not None else None
    qpos: list[np.ndarray] = []

    def record(_t: int) -> None:
        qpos.append(env.backend.qpos[0].double().cpu().numpy().copy())

    rollout(env, policy, on_frame=record, auto_reset=False)  # the evaluation's episode, to its last frame
    demo = store.demo()  # the object model the environment was built with
    return np.stack(qpos), env.task.obj.cpu().numpy(), demo_object_xml(demo)


def write_outputs(images: list[np.ndarray], out_dir: Path, stem: str, fps: int) -> tuple[Path, Path]:
    import imageio.v2 as imageio

    out_dir.mkdir(parents=True, exist_ok=True)
    mp4, strip = out_dir / f"{stem}.mp4", out_dir / f"{stem}-strip.png"
    tmp = mp4.with_suffix(".tmp.mp4")
    with imageio.get_writer(tmp, fps=fps, codec="libx264", quality=7, macro_block_size=1) as w:
        for im in images:
            w.append_data(im)
    os.replace(tmp, mp4)
    picks = np.linspace(0, len(images) - 1, 5).round().astype(int)
    imageio.imwrite(strip, np.concatenate([images[i] for i in picks], axis=1))
    return mp4, strip


@stage_main("render", "an MP4 and a PNG strip of a rollout, the demonstrated object ghosted", "eval.target")
def main(cfg: DictConfig) -> Path:
    if os.environ.get("MUJOCO_GL") == "none":
        raise StageError("no offscreen OpenGL: neither EGL nor OSMesa works here (install libegl1 or libosmesa6)")
    run_cfg, run_dir, checkpoint = resolve_target(cfg)
    store = Store(run_cfg)
    qpos, target, object_xml = record_rollout(store, checkpoint)
    model = render_model(store, object_xml)
    images = frames(model, qpos, target, (480, 360))
    stem = f"{checkpoint.stem if checkpoint else 'kinematic'}-rollout"
    fps = round(1.0 / (run_cfg.sim.timestep * run_cfg.sim.substeps))  # one frame per control step: real time
    mp4, strip = write_outputs(images, run_dir / "videos", stem, fps=fps)
    print(strip, flush=True)
    return mp4


if __name__ == "__main__":
    main()
