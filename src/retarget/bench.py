"""Benchmark `python -m src.retarget.bench [hand=allegro] [clip=lidbox-0-300] [repeats=3] [replay=true] [dex=true]`.

Times the kinematic retargeting of both hands over a clip (ours: one batched optimisation per hand) and,
in the same run on the same data, dex-retargeting 0.5.0's per-frame SLSQP vector retargeting warm-started
from the previous frame (the reference's method; optional dependency: `pip install -e '.[bench]'`). Both
are scored with the same metric: |robot origin-to-tip vector - scaling * human wrist-to-tip vector| in mm,
per finger. Then times the object-aware replay (all frames as parallel worlds) on the configured backend.
Other `key=value` arguments are Hydra overrides (e.g. `retarget.device=cuda sim=warp`). Prints figures only.
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np
import torch

from src import entry
from src.app.config import CHOICES, plain, section
from src.app.store import Store
from src.artifacts import SIDES
from src.config_checks import ConfigValueError, check
from src.errors import StageError
from src.retarget import replay as R
from src.retarget.kinematic import TIP_NAMES, SideProblem, retarget_side
from src.retarget.pipeline import object_xml, resolve_device, torch_threads
from src.retarget.settings import RetargetSettings
from src.sim.assets.build import urdf_path
from src.sim.backends import resolve_backend
from src.sim.handmodel import HandModel
from src.sim.layout import object_states
from src.sim.world import compile_scene

BENCH_KEYS = ("repeats", "replay", "dex")
DESCRIPTION = "time our kinematic retargeting against dex-retargeting, and the object-aware replay"


def compose(overrides: list[str], defaults: dict[str, str] | None = None):
    """The config of these overrides, `defaults` (hand=allegro clip=lidbox-0-300) where they say nothing."""
    defaults = dict(defaults or {"hand": "hand=allegro", "clip": "clip=lidbox-0-300"})
    for o in overrides:
        defaults.pop(o.split("=", 1)[0], None)
    return entry.compose([*defaults.values(), *overrides])


def command_line(name: str, description: str, own_keys: tuple[str, ...], argv: list[str] | None) -> tuple:
    """(own options, Hydra overrides) of a command that is not a Hydra main; `--help` prints and exits 0,
    a bad override or value is one line and exit 2, as for the stages."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if "--help" in argv or "-h" in argv:
        print(entry.help_text(name, description, [a for a in argv if a.split("=", 1)[0] not in own_keys]))
        sys.exit(0)
    opts = {a.split("=", 1)[0]: a.split("=", 1)[1] for a in argv if a.split("=", 1)[0] in own_keys}
    rest = [a for a in argv if a.split("=", 1)[0] not in own_keys]
    bad = [a for a in rest if "=" not in a]
    err = f"unexpected argument '{bad[0]}'; arguments are key=value" if bad else entry.check_group_overrides(rest)
    if err:
        print(f"{name}: {err}", file=sys.stderr)
        sys.exit(2)
    return opts, rest


def composed(name: str, overrides: list[str], defaults: dict[str, str] | None = None):
    """`compose` with the stages' one-line answers to an unknown key or a bad value (exit 2)."""
    from hydra.errors import ConfigCompositionException, OverrideParseException

    try:
        cfg = compose(overrides, defaults)
        check(cfg, choices=CHOICES)
    except (ConfigCompositionException, OverrideParseException) as e:
        print(f"{name}: {entry.composition_error(e)}", file=sys.stderr)
        sys.exit(2)
    except ConfigValueError as e:
        print(f"{name}: {e}", file=sys.stderr)
        sys.exit(2)
    return cfg


def per_finger_mm(side, err: np.ndarray) -> dict[str, float]:
    """err (T, Nv) m -> mean mm per fingertip target."""
    return {
        TIP_NAMES[h]: float(err[:, i].mean() * 1000) for i, h in enumerate(side.retarget.human_idx) if h in TIP_NAMES
    }


def run_ours(hand: HandModel, demo, settings: RetargetSettings, device, threads: int):
    with torch_threads(threads):
        t0 = time.perf_counter()
        res = {
            sm.side: retarget_side(
                sm, demo[f"{sm.side}/joints"], demo[f"{sm.side}/wrist_quat"], hand.retarget.scaling, settings, device
            )
            for sm in hand.sides
        }
        return res, time.perf_counter() - t0


def _dex_config(hand_cfg, side) -> dict:
    urdf = urdf_path(hand_cfg, side.side)  # hand.source.root, or DEXMACHINA_HANDS_SRC as the hand builder reads it
    if not urdf.is_file():
        raise StageError(f"{urdf}: URDF not found; dex-retargeting needs the vendor files (set DEXMACHINA_HANDS_SRC)")
    n = len(side.retarget.target_links)
    return {
        "type": "vector",
        "urdf_path": str(urdf),
        "target_joint_names": list(side.actuated),
        "target_origin_link_names": [side.retarget.origin_link] * n,
        "target_task_link_names": list(side.retarget.target_links),
        "target_link_human_indices": [[0] * n, list(side.retarget.human_idx)],
        "scaling_factor": float(hand_cfg["retarget"]["scaling"]),
        "low_pass_alpha": float(hand_cfg["retarget"].get("low_pass_alpha", 1.0)),
    }


def run_dex(hand: HandModel, hand_cfg, demo, starts: dict[str, np.ndarray]):
    """dex-retargeting per frame, both hands; -> {side: (T, J) in our joint order}, seconds; None if absent."""
    try:
        from dex_retargeting.retargeting_config import RetargetingConfig
    except ImportError as e:
        print(f"dex-retargeting is not installed ({e}); `pip install -e '.[bench]'` adds it (and six)")
        return None, None
    builders = {}
    for sm in hand.sides:
        try:
            dex_cfg = _dex_config(hand_cfg, sm)
        except StageError as e:
            print(f"dex-retargeting skipped: {e}")
            return None, None
        rt = RetargetingConfig.from_dict(dex_cfg).build()
        order = [rt.joint_names.index(j) for j in sm.joints]
        full = np.zeros(len(rt.joint_names))
        full[order] = sm.expand_mimic(starts[sm.side])
        rt.set_qpos(full)  # the same wrist start as ours for frame 0, then its own warm start
        builders[sm.side] = (rt, order)
    out, t0 = {}, time.perf_counter()
    for sm in hand.sides:
        rt, order = builders[sm.side]
        h = np.asarray(demo[f"{sm.side}/joints"], np.float64)
        idx = np.asarray(sm.retarget.human_idx)
        q = np.stack([rt.retarget(h[t, idx] - h[t, 0]) for t in range(len(h))])
        out[sm.side] = q[:, order]
    return out, time.perf_counter() - t0


def errors(
    hand: HandModel, demo, settings: RetargetSettings, qpos: dict[str, np.ndarray]
) -> dict[str, dict[str, float]]:
    out = {}
    for sm in hand.sides:
        prob = SideProblem.build(sm, demo[f"{sm.side}/joints"], hand.retarget.scaling, settings)
        err = prob.tip_errors(torch.as_tensor(qpos[sm.side], dtype=torch.float64)).numpy()
        out[sm.side] = per_finger_mm(sm, err)
    return out


def _fmt(err: dict[str, dict[str, float]]) -> str:
    fingers = list(err["left"])
    mean = np.mean([v for s in SIDES for v in err[s].values()])
    per = ", ".join(f"{f} {np.mean([err[s][f] for s in SIDES]):.1f}" for f in fingers)
    return f"mean {mean:.1f} mm ({per})"


def main(argv: list[str] | None = None) -> None:
    opts, rest = command_line("retarget-bench", DESCRIPTION, BENCH_KEYS, argv)
    cfg = composed("retarget-bench", rest)
    repeats = int(opts.get("repeats", 3))
    store = Store(cfg)
    demo, hand = store.demo(), store.hand()
    settings, sim = section(cfg, "retarget"), section(cfg, "sim")
    device = resolve_device(settings.device)
    threads = settings.threads or 1
    T = demo["obj_pos"].shape[0]
    cpu = torch.get_num_threads()
    print(f"clip {demo.meta.get('clip')} ({T} frames), hand {hand.name}, device {device}, torch threads {threads}")
    run_ours(hand, demo, settings, device, threads)  # warm-up: imports, allocator, chain caches
    times, res = [], None
    for _ in range(repeats):
        res, dt = run_ours(hand, demo, settings, device, threads)
        times.append(dt)
    ours_q = {s: r.qpos for s, r in res.items()}
    ours_err = errors(hand, demo, settings, ours_q)
    t_ours = statistics.median(times)
    print(
        f"ours (batched LM, both hands):     {t_ours:.2f} s  (min {min(times):.2f}, {repeats} runs)  {_fmt(ours_err)}"
    )
    if opts.get("dex", "true").lower() != "false":
        starts = {s: r.x0[0] for s, r in res.items()}
        dex_q, t_dex = run_dex(hand, plain(cfg.hand), demo, starts)
        if dex_q is not None:
            dex_err = errors(hand, demo, settings, dex_q)
            per = t_dex / (2 * T) * 1000
            print(f"dex-retargeting 0.5.0 (per frame): {t_dex:.2f} s  ({per:.1f} ms/frame/hand)  {_fmt(dex_err)}")
            print(f"speed-up: {t_dex / t_ours:.1f}x")
    if opts.get("replay", "true").lower() != "false":
        steps, backend = settings.replay.steps, settings.replay.backend_for(sim.backend)
        model, layout = compile_scene(hand, object_xml(demo), sim)
        q_kin = np.stack([ours_q[s] for s in SIDES], axis=1)
        R.replay(hand, model, layout, q_kin[:2], object_states(demo)[:2], steps, backend)  # warm-up (Warp compiles)
        _, t_rep = R.replay(hand, model, layout, q_kin, object_states(demo), steps, backend)
        print(f"replay ({T} worlds x {steps} steps, {resolve_backend(backend)}): {t_rep:.2f} s")
    torch.set_num_threads(cpu)


if __name__ == "__main__":
    main()
