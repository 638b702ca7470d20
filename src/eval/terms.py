"""Entry `python -m src.eval.terms [hand=...] [clip=...] [method=...]`: the reward terms that the kinematic
replay of the retargeted joints (PD targets = the replayed joints, `env.actions.mode=kinematic`, as the
`kinematic` method) earns under the method's training conditions, on C MuJoCo.

The virtual controller holds the curriculum's first gains (drawn per world as in training), the early reset is
off so that every world plays the whole clip, and each step's terms are averaged over the worlds: task,
imitation, BC and contact as the training log writes them (unweighted); the (hand, part, link) contact slots
that the demonstration, the replay and both have; `gap_mm`, the median distance between the replayed link and
the object part over the demonstration's contact slots (mj_geomDistance; the mean over the worlds whose
episode goes on); the object's position error; the running mean of the task reward that the early reset
compares with `env.terminations.early_task`; and how far the object has risen above where it started
(`rise_mm`) against the demonstration's rise at that frame (`demo_rise_mm`): the summary's lift line gives the
highest rise as a share of the demonstration's, and its grasp line the figures of the `GRASP_STEPS` steps after
the demonstration's object first rises `GRASP_RISE_MM` (the median gap, the shared slots as a share of the
demonstration's, the rise reached as a share of the demonstrated one, and how many episodes ended in them).
The last lines compare the weighted means with the curriculum's decay thresholds: a gate the replay itself
stays under is one the policy must learn to pass. The last line printed is the CSV of the steps, in
`<paths.outputs>/terms/`.

`eval.target=<run dir or checkpoint>` (`eval.checkpoint`: best or last) measures a trained policy instead, on
C MuJoCo whatever it trained on, under the same first-epoch conditions and with its run's own config (hand,
clip, method, actions, rewards; the command's `eval.*` and `paths.outputs` only): once with the mean of its
actions and once with actions sampled as in training (seeded by the run's seed). The columns named for the
replay (`slots_replay`, `gap_mm`) then read the policy's links. It writes a CSV for each, named after the
run (`<rl>-<hand>-<clip>-<method>-seed<s><tag><variant>-<checkpoint>-{mean,sampled}.csv`), and prints the
mean's path, then the sampled's as the last line. `eval.terms_gains=checkpoint` measures it under the
conditions its checkpoint trained under instead (the saved curriculum: its gains, or ManipTrans' schedule at its
epoch; `-saved` in the CSV names).
"""

from __future__ import annotations

import csv
import dataclasses
import logging
from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np
import torch
from omegaconf import DictConfig

from src.app.env import make_env
from src.app.evaluation import check_fits, load_ppo
from src.app.store import Store
from src.app.training import apply_curriculum
from src.artifacts import atomic_file
from src.entry import stage_main
from src.errors import StageError
from src.eval.evaluate import resolve_target
from src.rl.conditions import Conditions
from src.rl.curriculum import VirtualControllerCurriculum, make_curriculum
from src.rl.env import REWARD_TERMS as TERMS
from src.rl.env import BimanualEnv

log = logging.getLogger("terms")
GRASP_RISE_MM, GRASP_STEPS = 20.0, 60  # the grasp window: from the demonstration's first 2 cm of rise, 60 steps
WORLDS = 4
Policy = Callable[[torch.Tensor], torch.Tensor]  # observations (B, O) -> actions (B, A)
COLUMNS = (
    "step",
    *TERMS,
    "slots_demo",
    "slots_replay",
    "slots_both",
    "gap_mm",
    "err_pos",
    "running_task",
    "rise_mm",
    "demo_rise_mm",
)


def body_geoms(model: mujoco.MjModel, body: int) -> list[int]:
    """The colliding geoms of body `body` (its id)."""
    return [
        g
        for g in range(model.ngeom)
        if model.geom_bodyid[g] == body and model.geom_contype[g] | model.geom_conaffinity[g]
    ]


def distance(model: mujoco.MjModel, data: mujoco.MjData, a: list[int], b: list[int], reach: float = 0.2) -> float:
    """Signed distance (m) between two sets of geoms in `data` (mj_geomDistance, capped at `reach` m)."""
    fromto = np.zeros(6)
    return min(mujoco.mj_geomDistance(model, data, i, j, reach, fromto) for i in a for j in b)


def slot_geoms(model: mujoco.MjModel, contacts: torch.Tensor) -> list[tuple[tuple[int, ...], list[int], list[int]]]:
    """Per (side, part, link) slot of the contact sensors (2, N, K, 7): its index and the colliding geoms of the
    object part's body and of the link's body."""
    sensor_of = {int(a): i for i, a in enumerate(model.sensor_adr)}
    out = []
    for slot in np.ndindex(*contacts.shape[:3]):
        sid = sensor_of[int(contacts[slot][0])]
        out.append(
            (slot, body_geoms(model, int(model.sensor_objid[sid])), body_geoms(model, int(model.sensor_refid[sid])))
        )
    return out


def gap_mm(model: mujoco.MjModel, data: mujoco.MjData, slots: list, demo: np.ndarray, reach: float = 0.2) -> float:
    """Median over the slots the demonstration has in contact (demo (2, N, K) bool) of the signed distance (mm)
    between the link's and the part's geoms in `data` (capped at `reach` m); NaN when there is none."""
    d = [distance(model, data, part, link, reach) for slot, part, link in slots if demo[slot] and part and link]
    return 1000.0 * float(np.median(d)) if d else float("nan")


@dataclasses.dataclass
class Replay:
    rows: list[dict[str, float]]  # per step the means of COLUMNS over the worlds whose episode goes on
    episode: torch.Tensor  # (B, 4) per world its episode's weighted per-step TERMS, as the curriculum's deques
    length: torch.Tensor  # (B,) steps each world's episode lasted
    ends: dict[str, int]  # episodes that ended for each reason (the rest reached the clip's end)
    curriculum: VirtualControllerCurriculum | None
    conditions: Conditions  # what the episodes ran under (gains, gravity, friction, limits; early reset off)


@torch.no_grad()
def replay_terms(
    store: Store,
    worlds: int = WORLDS,
    act: Policy | None = None,
    fits: Callable[[BimanualEnv], None] | None = None,
    saved: dict | None = None,
) -> Replay:
    """One episode per world under the conditions of training's first epoch, early reset off: the replay of
    the retargeted joints (`act` None: zero actions in the kinematic action mode) or a policy's actions
    (`fits`: checks the environment suits the policy, e.g. `check_fits`). `saved`: a checkpoint's state, whose
    curriculum (and epoch) set the conditions instead of the first epoch's."""
    if store.settings("sim").backend != "cpu" or (act is None and store.settings("env").actions.mode != "kinematic"):
        raise ValueError("replay_terms needs sim.backend=cpu, and env.actions.mode=kinematic for the replay")
    env = make_env(store, worlds, "cpu")
    if env.layout.contacts is None:
        raise StageError(f"clip {store.cfg.clip.name}: the scene has no object, so there are no contacts to measure")
    if fits is not None:
        fits(env)
    curriculum = make_curriculum(store.settings("method").curriculum, store.settings("rl").max_epochs, env.T - 1)
    epoch = 0  # training's first epoch, or the checkpoint's
    if saved is not None and curriculum is not None:
        curriculum.load_state_dict(saved["curriculum"])
        epoch = int(saved["iteration"])
    apply_curriculum(curriculum, env, epoch, torch.Generator().manual_seed(int(store.cfg.seed)))
    env.set_conditions(dataclasses.replace(env.conditions, early_reset=False))
    env.reset(torch.ones(worlds, dtype=torch.bool))
    zeros, obs = torch.zeros(worlds, env.act_dim), env.observe()
    model = env.backend.model
    data, slots = mujoco.MjData(model), slot_geoms(model, env.layout.contacts)
    ended = torch.zeros(worlds, dtype=torch.bool)
    episode, length, ends = torch.zeros(worlds, len(TERMS)), torch.zeros(worlds), {}
    rows = []
    for step in range(1, env.T):
        obs, _, done, info = env.step(zeros if act is None else act(obs), auto_reset=False)
        on = ~ended  # (B,) the worlds whose episode this step belongs to
        s, demo = env.read(), env.task.contact_valid[env.t.clamp(max=env.T - 1)]  # (B, 2, N, K) each
        row = {"step": float(step), **{k: info[k][on].mean().item() for k in TERMS}}
        row.update(
            slots_demo=demo[on].float().sum((1, 2, 3)).mean().item(),
            slots_replay=s.contact_valid[on].float().sum((1, 2, 3)).mean().item(),
            slots_both=(s.contact_valid & demo)[on].float().sum((1, 2, 3)).mean().item(),
            gap_mm=_gap(env, model, data, slots, demo.cpu().numpy(), on.nonzero().flatten().tolist()),
            err_pos=info["err_pos"][on].mean().item(),
            running_task=(env.ep_sums[:, 0] / env.steps.clamp(min=1))[on].mean().item(),
            rise_mm=1000.0 * (s.obj[on, 2] - env.task.obj[0, 2]).mean().item(),
            demo_rise_mm=1000.0 * (env.task.obj[env.t.clamp(max=env.T - 1)[on], 2] - env.task.obj[0, 2]).mean().item(),
        )
        rows.append(row)
        new = done & on
        episode[new], length[new] = info["episode"][new].float(), info["length"][new].float()
        for k in (k for k in info if k.startswith("end_")):
            ends[k[4:]] = ends.get(k[4:], 0) + int((info[k] & new).sum())
        ended |= new
        if ended.all():
            break
    vc = curriculum if isinstance(curriculum, VirtualControllerCurriculum) else None
    return Replay(rows, episode, length, ends, vc, env.conditions)


def _gap(env, model: mujoco.MjModel, data: mujoco.MjData, slots: list, demo: np.ndarray, worlds: list[int]) -> float:
    """The mean over `worlds` of each one's `gap_mm` (demo (B, 2, N, K)); NaN where no world has a gap."""
    gaps = []
    for w in worlds:
        data.qpos[:] = env.backend.qpos[w].cpu().numpy()
        mujoco.mj_forward(model, data)
        gaps.append(gap_mm(model, data, slots, demo[w]))
    return float(np.nanmean(gaps)) if any(np.isfinite(gaps)) else float("nan")


def summary(r: Replay, what: str) -> None:
    """Print every tenth step, the means, why episodes ended and each curriculum gate against `what` did."""
    rows = r.rows
    every = max(1, len(rows) // 10)
    print(f"== {what}")
    print("  ".join(f"{c:>12}" for c in COLUMNS))
    for row in rows[::every] + rows[-1:]:
        print("  ".join(f"{row[c]:12.4f}" for c in COLUMNS))
    means = {c: float(np.nanmean([row[c] for row in rows])) for c in COLUMNS}  # gap_mm: steps with demo contact
    print("mean " + "  ".join(f"{c}={means[c]:.4f}" for c in COLUMNS[1:]))
    print(lift_line(rows))
    print(grasp_line(rows, r.length))
    ended = ", ".join(f"{k} {n}" for k, n in r.ends.items() if n) or "none"
    print(f"episodes: {len(r.length)}, {r.length.mean().item():.1f} steps on average; ended early by: {ended}")
    if r.curriculum is not None:
        c, weighted = r.curriculum, dict(zip(TERMS, r.episode.mean(0).tolist(), strict=True))
        gates = [(k, weighted[k], need) for k, need in c.thresholds.items()]
        gates.append(("length", r.length.mean().item(), c.episode_steps - c.length_slack))
        for k, got, need in gates:
            verdict = "passes" if got >= need else f"stays under it ({need / max(got, 1e-12):.1f}x short)"
            unit = "mean episode length" if k == "length" else "weighted mean a step"
            print(f"gate {k}: {unit} {got:.4f} against the threshold {need}: {what} {verdict}")


def lift_line(rows: list[dict[str, float]]) -> str:
    """'lift: the object rose at most 27.0 mm, 23 % of the demonstration's 115.0 mm' (over the steps)."""
    rise, demo = max(row["rise_mm"] for row in rows), max(row["demo_rise_mm"] for row in rows)
    share = f"{100.0 * rise / demo:.0f} % of" if demo > 1.0 else "against"
    return f"lift: the object rose at most {rise:.1f} mm, {share} the demonstration's {demo:.1f} mm"


def grasp_line(rows: list[dict[str, float]], length: torch.Tensor) -> str:
    """The grasp window's figures (see the module docstring), or why there is none."""
    start = next((i for i, row in enumerate(rows) if row["demo_rise_mm"] >= GRASP_RISE_MM), None)
    if start is None:
        return f"grasp: the demonstration's object never rises {GRASP_RISE_MM:.0f} mm"
    window = rows[start : start + GRASP_STEPS]
    first, last = int(window[0]["step"]), int(window[-1]["step"])
    gaps = [row["gap_mm"] for row in window if row["gap_mm"] == row["gap_mm"]]
    demo = sum(row["slots_demo"] for row in window)
    shared = sum(row["slots_both"] for row in window) / demo if demo else float("nan")
    rise = max(row["rise_mm"] for row in window) / max(row["demo_rise_mm"] for row in window)
    ended = int(((length >= first) & (length < last)).sum())
    gap = f"{float(np.median(gaps)):.1f} mm" if gaps else "-"
    return (
        f"grasp (steps {first}-{last}): median gap {gap}, shared slots {100 * shared:.0f} % of the demonstration's, "
        f"rise {100 * rise:.0f} % of the demonstrated, {ended} of {len(length)} episodes ended in it"
    )


def write_rows(path: Path, rows: list[dict[str, float]]) -> Path:
    with atomic_file(path, newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    return path


@stage_main(
    "terms", "reward terms of the kinematic replay (or a policy) under a method's training conditions", "eval.target"
)
def main(cfg: DictConfig) -> Path:
    out = Path(cfg.paths.outputs) / "terms"
    if cfg.eval.terms_gains not in ("first", "checkpoint"):
        raise StageError(f"eval.terms_gains={cfg.eval.terms_gains}: expected first or checkpoint")
    if cfg.eval.terms_gains == "checkpoint" and not cfg.eval.target:
        raise StageError("eval.terms_gains=checkpoint needs a trained run (eval.target or the positional argument)")
    if not cfg.eval.target:
        cfg.env.actions.mode = "kinematic"  # PD targets = the replayed retargeted joints (hybrid: 0 = mid-range)
        cfg.sim.backend = "cpu"  # a few worlds; C MuJoCo also measures the gaps
        r = replay_terms(Store(cfg))
        summary(r, "the replay")
        return write_rows(out / f"{cfg.hand.name}-{cfg.clip.name}-{cfg.method.name}{cfg.run.tag}.csv", r.rows)
    run_cfg, run_dir, checkpoint = resolve_target(cfg)  # a trained run: its own method, actions and rewards
    if checkpoint is None:
        h, c, m = run_cfg.hand.name, run_cfg.clip.name, run_cfg.method.name
        hint = f"python -m src.eval.terms hand={h} clip={c} method={m}"
        raise StageError(
            f"eval.target={cfg.eval.target}: {m} does not learn, so there is no policy; its replay: {hint}"
        )
    if cfg.eval.terms_gains == "checkpoint" and run_cfg.method.curriculum.type == "none":
        raise StageError(
            f"eval.terms_gains=checkpoint: {run_cfg.method.name} has no curriculum, so its conditions are those of"
            " every epoch; leave eval.terms_gains at first"
        )
    if run_cfg.sim.backend != "cpu":
        log.info("%s trained on %s: measured here on C MuJoCo", run_dir, run_cfg.sim.backend)
    run_cfg.sim.backend, run_cfg.device = "cpu", "cpu"
    ppo, state = load_ppo(checkpoint, run_cfg, WORLDS, torch.device("cpu"))

    def policy(deterministic: bool) -> Policy:
        return lambda obs: ppo.act(obs, deterministic=deterministic)[0]

    r = run_cfg
    stem = f"{r.rl.name}-{r.hand.name}-{r.clip.name}-{r.method.name}-seed{r.seed}{r.run.tag}{r.run.variant}"
    store, paths = Store(run_cfg), []
    saved = state if cfg.eval.terms_gains == "checkpoint" else None
    if saved is not None:
        log.info("%s: the conditions of its epoch %d (its saved curriculum)", checkpoint, saved["iteration"])
    fits = lambda env: check_fits(checkpoint, state, env)  # noqa: E731 (the env exists once built)
    for mode in ("mean", "sampled"):
        torch.manual_seed(int(run_cfg.seed))  # the sampled actions repeat from run to run
        steps = replay_terms(store, act=policy(mode == "mean"), fits=fits, saved=saved)
        summary(steps, f"{checkpoint.name}'s {mode} actions")
        name = f"{stem}-{checkpoint.stem}{'-saved' if saved is not None else ''}-{mode}.csv"
        paths.append(write_rows(out / name, steps.rows))
    print(paths[0], flush=True)  # the mean's; the sampled actions' is the last line
    return paths[1]


if __name__ == "__main__":
    main()
