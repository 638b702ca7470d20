"""Entry `python -m src.data.show clip=<clip>`: a PNG of a few frames of the demonstration.

Two rows: seen from the front left and from above. Object parts are drawn as their surface points
(bottom orange, top blue), hands as skeletons (left blue, right red) with their surface points faint,
and the support box's top as a grey outline; every panel uses the same metric scale on all axes.
Written to `<paths.outputs>/figures/demo-<clip>.png`.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from omegaconf import DictConfig  # noqa: E402

from src.app.store import Store  # noqa: E402
from src.artifacts import Artifact  # noqa: E402
from src.data.demo import FINGER_CHAINS, load_demo, posed_parts  # noqa: E402
from src.data.pipeline import clip_of  # noqa: E402
from src.entry import stage_main  # noqa: E402

PART_COLOURS = ("#e08a2e", "#3a78c2")
HAND_COLOURS = {"left": "#1f3fbf", "right": "#c8202f"}
VIEWS = ((12.0, -60.0), (89.0, -90.0))  # (elevation, azimuth): from the front left, and from above
TABLE = {"z": 0.95, "centre": (0.0, -0.08), "half": 0.1}


def pick_frames(hinge: np.ndarray, count: int = 4) -> list[int]:
    """`count` frames spread over the clip; one of them the widest hinge opening when the lid moves."""
    n = len(hinge)
    frames = [int(round(x)) for x in np.linspace(0, n - 1, count)]
    if np.ptp(hinge) > np.radians(10) and count > 2:
        widest = int(np.argmax(hinge))
        inner = min(range(1, count - 1), key=lambda i: abs(frames[i] - widest))
        frames[inner] = widest
    return sorted(set(frames))


def _draw_table(ax) -> None:  # noqa: ANN001 - a matplotlib 3D axes
    cx, cy = TABLE["centre"]
    h = TABLE["half"]
    xs = [cx - h, cx + h, cx + h, cx - h, cx - h]
    ys = [cy - h, cy - h, cy + h, cy + h, cy - h]
    ax.plot(xs, ys, [TABLE["z"]] * 5, color="0.55", lw=1.0)


def render(demo: Artifact, out: str | os.PathLike, frames: list[int] | None = None) -> Path:
    """Draw `frames` (default: 4 spread over the clip) of a demo artifact side by side."""
    frames = frames or pick_frames(demo["obj_hinge"])
    pts = posed_parts(demo)  # (T, 2, P, 3)
    hands = {s: demo[f"{s}/joints"] for s in ("left", "right")}
    everything = np.concatenate([pts[frames].reshape(-1, 3), *[hands[s][frames].reshape(-1, 3) for s in hands]])
    centre = 0.5 * (everything.min(0) + everything.max(0))
    radius = 0.5 * float((everything.max(0) - everything.min(0)).max()) + 0.02
    fig = plt.figure(figsize=(4.2 * len(frames), 8.4))
    for k, (t, view) in enumerate((t, v) for v in VIEWS for t in frames):
        ax = fig.add_subplot(len(VIEWS), len(frames), k + 1, projection="3d")
        ax.set_proj_type("ortho")
        for part in range(2):
            p = pts[t, part]
            ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=1.5, c=PART_COLOURS[part], alpha=0.6, depthshade=False)
        for side, joints in hands.items():
            verts = demo.get(f"{side}/verts")
            if verts is not None:
                v = verts[t]
                ax.scatter(v[:, 0], v[:, 1], v[:, 2], s=0.6, c=HAND_COLOURS[side], alpha=0.25, depthshade=False)
            j = joints[t]
            for chain in FINGER_CHAINS.values():
                ax.plot(*j[list(chain)].T, color=HAND_COLOURS[side], lw=1.6, marker="o", ms=1.8)
        _draw_table(ax)
        for axis, c in zip("xyz", centre, strict=True):
            getattr(ax, f"set_{axis}lim")(c - radius, c + radius)
        ax.set_box_aspect((1, 1, 1))
        ax.view_init(elev=view[0], azim=view[1])
        ax.tick_params(labelsize=6)
        ax.set_xlabel("x [m]", fontsize=7)
        ax.set_ylabel("y [m]", fontsize=7)
        if view is VIEWS[0]:
            ax.set_zlabel("z [m]", fontsize=7)
            ax.set_title(f"frame {t}  hinge {np.degrees(demo['obj_hinge'][t]):.0f} deg", fontsize=9)
        else:  # seen from above: z would only clutter
            ax.set_zticks([])
    fig.suptitle(f"{demo.meta.get('clip', '')} ({demo.meta.get('source', '')})", fontsize=10)
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def show_demo(cfg: DictConfig) -> Path:
    path = Store(cfg).demo().path
    clip = clip_of(cfg.clip)
    return render(load_demo(path), Path(str(cfg.paths.outputs)) / "figures" / f"demo-{clip.name}.png")


@stage_main("show", "render a few frames of a clip's demonstration to a PNG")
def main(cfg: DictConfig) -> Path:
    return show_demo(cfg)


if __name__ == "__main__":
    main()
