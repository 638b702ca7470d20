"""`python -m src.retarget.show hand=<hand> clip=<clip> [frames=0,50,99] [out=path.png]`: a picture of a few frames.

Per frame (one column) and hand: the human joints (grey, with the scaled targets the vector objective
aimed at), the robot keypoints after the replay (orange), the robot fingertips of the kinematic solution
(blue) and the retargeted contact points of the frame (green), over the object's surface points (light).
Builds the artifacts it needs. Prints the PNG's path last.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402

from src.app.config import section  # noqa: E402
from src.app.store import Store  # noqa: E402
from src.data.demo import posed_parts  # noqa: E402
from src.retarget.bench import command_line, composed  # noqa: E402
from src.retarget.kinematic import SideProblem  # noqa: E402

SHOW_KEYS = ("frames", "out")
DESCRIPTION = "a picture of a few frames: human joints, robot keypoints and fingertips, contacts"


def _base_to_world(p: np.ndarray, pos: np.ndarray, quat: np.ndarray) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return p @ Rotation.from_quat(quat, scalar_first=True).as_matrix().T + pos


def draw(cfg, frames: list[int], out: Path) -> Path:
    store = Store(cfg)
    ret, con, demo, hand = store.retarget(), store.contacts(), store.demo(), store.hand()
    settings = section(cfg, "retarget")
    T = demo["obj_pos"].shape[0]
    frames = [min(max(0, f), T - 1) for f in frames]
    parts = posed_parts(demo)  # (T, N, P, 3)
    fig = plt.figure(figsize=(5 * len(frames), 5))
    for col, t in enumerate(frames):
        ax = fig.add_subplot(1, len(frames), col + 1, projection="3d")
        obj = parts[t].reshape(-1, 3)[::4]
        ax.scatter(*obj.T, s=1, c="0.8")
        for sm in hand.sides:
            s = sm.side
            h = demo[f"{s}/joints"][t]
            ax.scatter(*h.T, s=8, c="0.35", label="human joints" if s == "left" else None)
            prob = SideProblem.build(sm, demo[f"{s}/joints"][t : t + 1], hand.retarget.scaling, settings)
            p = prob.kin.positions(torch.as_tensor(ret[f"{s}/qpos_kin"][t : t + 1], dtype=torch.float64))[0].numpy()
            target = p[:1] + prob.vec_target[0].numpy()
            ax.scatter(*target.T, s=20, marker="x", c="k", label="scaled targets" if s == "left" else None)
            ax.scatter(*p[1:].T, s=14, c="tab:blue", label="robot tips (kinematic)" if s == "left" else None)
            kp = ret[f"{s}/keypoints"][t]
            ax.scatter(*kp.T, s=6, c="tab:orange", label="robot keypoints (replay)" if s == "left" else None)
            valid = con[f"{s}/valid"][t]
            if valid.any():
                c = _base_to_world(con[f"{s}/pos"][t][valid], demo["obj_pos"][t], demo["obj_quat"][t])
                ax.scatter(*c.T, s=25, c="tab:green", label="contacts" if s == "left" else None)
        allp = np.concatenate([obj, demo["left/joints"][t], demo["right/joints"][t]])
        mid, half = allp.mean(0), (allp.max(0) - allp.min(0)).max() / 2 + 0.02
        ax.set(
            xlim=(mid[0] - half, mid[0] + half),
            ylim=(mid[1] - half, mid[1] + half),
            zlim=(mid[2] - half, mid[2] + half),
        )
        ax.set_title(f"{hand.name}, frame {t}")
        if col == 0:
            ax.legend(loc="upper left", fontsize=7)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> None:
    opts, rest = command_line("retarget-show", DESCRIPTION, SHOW_KEYS, argv)
    cfg = composed("retarget-show", rest, {"clip": "clip=lidbox-0-100"})
    frames = [int(f) for f in opts.get("frames", "0,40,80").split(",")]
    default = Path(str(cfg.paths.outputs)) / "show" / f"retarget-{cfg.hand.name}-{cfg.clip.name}.png"
    print(draw(cfg, frames, Path(opts.get("out", default))))


if __name__ == "__main__":
    main()
