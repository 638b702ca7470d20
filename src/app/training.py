"""Training, as `python -m src.rl.train` runs it once it holds the run directory's lock.

One epoch, written out: collect `horizon` steps from every world (replayed from a CUDA graph where the backend
records one, src/rl/graphed.py) -> PPO update (GAE + clipped loss, src/rl/ppo.py)
-> curriculum update -> log -> checkpoint -> (every `eval_every` epochs) ADD-AUC evaluation. Then the best
checkpoint is evaluated (src/app/evaluation.py). A run resumes from its `last.pt` (same epoch, curriculum,
optimiser, RNG and simulator state); a finished run is not trained again; SIGINT/SIGTERM stop at the end
of an epoch with `last.pt` saved (src/rl/signals.py).
"""

from __future__ import annotations

import logging
import math
import shutil
import time
from collections import deque
from pathlib import Path

import torch
from omegaconf import DictConfig, OmegaConf

from src.app.config import logger_settings, plain, section, upgrade_run_config
from src.app.env import make_env
from src.app.evaluation import evaluate_run, rollout, score
from src.app.store import Store
from src.artifacts import Provenance, write_text_atomic
from src.errors import StageError
from src.rl import checkpoint as ckpt
from src.rl import signals
from src.rl.conditions import Conditions
from src.rl.curriculum import TERMS, ManipTransSchedule, VirtualControllerCurriculum, make_curriculum
from src.rl.env import BimanualEnv
from src.rl.graphed import CapturedRollout
from src.rl.logger import Logger
from src.rl.ppo import PPO
from src.rl.rollout import collect, make_buffer, profiled
from src.rl.settings import BEST_BY, CAPTURE, RLSettings
from src.sim.timing import sync

log = logging.getLogger("train")


def apply_curriculum(curriculum, env: BimanualEnv, epoch: int, generator: torch.Generator) -> dict[str, float]:
    """Set the task's conditions the curriculum gives for this epoch (src/rl/conditions.py); return its log."""
    if isinstance(curriculum, VirtualControllerCurriculum):
        env.set_conditions(Conditions(gains=curriculum.sample(env.num_envs, env.device, generator)))
    elif isinstance(curriculum, ManipTransSchedule):
        v = curriculum.values(epoch)
        limits = (v["eps_finger"], v["eps_pos"], v["eps_rot"])
        env.set_conditions(Conditions(gravity=(0.0, 0.0, -v["gravity"]), friction=v["friction"], limits=limits))
    return curriculum.log() if curriculum is not None else {}


def finished_episodes(infos: list[dict]) -> dict[str, torch.Tensor]:
    """The rollout's whole episodes: per finished episode the per-step reward terms (E, 4), length (E,),
    failed (E,); per reset event (a step at which any ended) the means of the terms (R, 4) and lengths (R,)."""
    done = torch.stack([i["done"] & i["counted"] for i in infos])  # (H, N) whole episodes only
    episode = torch.stack([i["episode"] for i in infos])  # (H, N, 4)
    length = torch.stack([i["length"] for i in infos]).float()  # (H, N)
    count = done.sum(1)  # (H,)
    event = count > 0
    per = count.clamp(min=1)[:, None]
    ends = {k: torch.stack([i[k] for i in infos])[done].float().mean().item() for k in infos[0] if k.startswith("end_")}
    return {
        "ends": ends,  # share of the finished episodes that ended for each reason (the rest: the clip's end)
        "episode": episode[done].cpu(),
        "length": length[done].cpu(),
        "failed": torch.stack([i["failed"] for i in infos])[done].cpu(),
        "event_means": ((episode * done[..., None]).sum(1) / per)[event].cpu(),
        "event_lengths": ((length * done).sum(1) / per[:, 0])[event].cpu(),
        "unstable": torch.stack([i["unstable"] for i in infos]).sum().item(),
        "nonfinite": torch.stack([i["nonfinite"] for i in infos]).sum().item(),
    }


def step_means(infos: list[dict], keys: tuple[str, ...]) -> dict[str, float]:
    return {k: torch.stack([i[k] for i in infos]).float().mean().item() for k in keys}


class Trainer:
    """Holds the pieces of one run; `run()` is the loop."""

    def __init__(self, store: Store, run_dir: Path):
        cfg = store.cfg
        self.store, self.cfg, self.run_dir = store, cfg, run_dir
        self.rl, self.eval = section(cfg, "rl"), section(cfg, "eval")
        self.best_by = best_rule(self.rl)
        ckpt.seed_everything(int(cfg.seed))
        self.max_epochs = self.rl.max_epochs
        steps = store.demo()["obj_pos"].shape[0] - 1  # an episode's steps: the environment's T - 1
        # typed before the environment is built (and its kernels compiled): a wrong key fails at once
        self.curriculum = make_curriculum(section(cfg, "method").curriculum, self.max_epochs, steps)
        self.env = make_env(store, self.rl.num_envs)
        assert self.env.T - 1 == steps
        self.ppo = PPO(self.env.obs_dim, self.env.act_dim, self.env.num_envs, self.rl.ppo, self.env.device)
        self.gen = torch.Generator().manual_seed(int(cfg.seed))
        self.iteration, self.env_steps, self.wall = 0, 0, 0.0
        self.setup = 0.0  # s spent before training by every process of this run (artifacts, kernel compiles)
        self.best, self.recent_task = -math.inf, deque(maxlen=100)
        self.eval_env: BimanualEnv | None = None
        self.finished = False
        self.obs: torch.Tensor | None = None  # the rollout's next observation
        self.collector = None  # what collects an epoch (`_rollout`), once `run` has started
        self.saver = ckpt.BackgroundSaver()
        self.resumed_env: dict | None = None  # the environment's snapshot of the checkpoint resumed from
        self.unstable_run = 0  # consecutive epochs with too many unstable worlds

    # ------------------------------------------------------------------------ checkpoints
    def state(self, with_env: bool = True) -> dict:
        env = {"env": self.env.state_dict(), "obs": self.obs.cpu()} if with_env and self.obs is not None else {}
        return {
            **env,
            "unstable_run": self.unstable_run,
            "ppo": self.ppo.state_dict(),
            "iteration": self.iteration,
            "env_steps": self.env_steps,
            "wall": self.wall,
            "setup": self.setup,
            "best": self.best,
            "recent_task": list(self.recent_task),
            "finished": self.finished,
            "curriculum": self.curriculum.state_dict() if self.curriculum is not None else None,
            "rng": ckpt.rng_state(),
            "generator": self.gen.get_state(),
            "config": plain(self.cfg),
            "obs_dim": self.env.obs_dim,
            "act_dim": self.env.act_dim,
        }

    def restore(self, s: dict) -> None:
        self.ppo.load_state_dict(s["ppo"])
        self.iteration, self.env_steps, self.wall = s["iteration"], s["env_steps"], s["wall"]
        self.setup = s.get("setup", 0.0)
        self.best, self.finished = s["best"], s["finished"]
        self.recent_task.extend(s["recent_task"])
        if self.curriculum is not None:
            self.curriculum.load_state_dict(s["curriculum"])
        ckpt.set_rng_state(s["rng"])
        self.gen.set_state(s["generator"])
        self.unstable_run = s.get("unstable_run", 0)
        if "env" in s:
            self.resumed_env = {"env": s["env"], "obs": s["obs"]}

    def save(self, name: str, background: bool = True, fallback: bool = False) -> None:
        """best.pt or last.pt (with the episodes in flight); written by a worker thread while training goes on,
        or now (`background=False`, after the earlier writes have finished). `fallback`: a best.pt that no
        score chose (the run's last state), dropped if the run trains on."""
        path, state = self.run_dir / f"{name}.pt", self.state(with_env=name == "last")
        if fallback:
            state["fallback"] = True
        if background:
            self.saver.save(path, state)
        else:
            self.saver.wait()
            ckpt.save(path, state)

    # ----------------------------------------------------------------------------- the loop
    def run(self) -> None:
        cfg, env = self.cfg, self.env
        logger = Logger(self.run_dir, logger_settings(cfg), resume_from=self.iteration if self.iteration else None)
        start, budget = time.perf_counter() - self.wall, 60.0 * self.rl.max_minutes
        logger.budget(self.max_epochs, budget)  # epoch i/N, elapsed and ETA on the progress line
        if self.resumed_env is None:
            settings = apply_curriculum(self.curriculum, env, self.iteration, self.gen)
            if cfg.env.stagger:
                env.stagger(self.gen)
            obs = env.observe()
        else:  # the episodes in flight, the gains each world drew and the next observation, as they were
            settings = self.curriculum.log() if self.curriculum is not None else {}
            env.load_state_dict(self.resumed_env["env"])
            obs = self.resumed_env["obs"].to(env.device)
        self.buffer = buffer = make_buffer(env, self.rl.horizon)  # the epoch's rollout storage
        log.info(
            "training %s: %d worlds, obs %d, actions %d, epoch %d of %d",
            self.run_dir,
            env.num_envs,
            env.obs_dim,
            env.act_dim,
            self.iteration,
            self.max_epochs,
        )
        parts: dict[str, float] = {}  # rl.profile: seconds per part of the collection, per iteration
        stepper, policy, reward_fn = env, self.ppo.explore, self.ppo.reward_fn
        if self.rl.profile:
            stepper, policy, reward_fn = profiled(env, policy, reward_fn, parts)
        self.collector = collect_epoch = self._rollout(stepper, policy, buffer, reward_fn)
        try:
            while (
                not signals.stop_requested()
                and self.iteration < self.max_epochs
                and time.perf_counter() - start < budget
            ):
                t0 = time.perf_counter()
                parts.clear()
                obs, infos = collect_epoch(obs)
                self.obs = obs
                sync(env.device)  # the update's and the collection's times apart (one wait an epoch)
                t1 = time.perf_counter()
                update = self.ppo.update(buffer, obs)
                t2 = time.perf_counter()
                if not all(math.isfinite(v) for v in update.values()):
                    raise StageError(
                        f"iteration {self.iteration}: non-finite PPO losses {update}; stopping (see log.csv)"
                    )
                self.iteration += 1
                self.env_steps += env.num_envs * self.rl.horizon
                row = self._bookkeeping(infos, update, settings)
                settings = row["settings"]
                self._check_stability(row["unstable"], row["nonfinite"], env.num_envs * self.rl.horizon)
                row.update(
                    iteration=self.iteration,
                    env_steps=self.env_steps,
                    wall_s=time.perf_counter() - start,
                    total_s=self.setup + time.perf_counter() - start,
                    env_steps_per_s=env.num_envs * self.rl.horizon / (t1 - t0),
                    time_collect_s=t1 - t0,
                    time_update_s=t2 - t1,
                    **{f"time_{k}_s": v for k, v in parts.items()},
                    **settings,
                )
                self.wall = time.perf_counter() - start
                every = self.rl.eval_every
                if every and self.iteration % every == 0:
                    row["add_auc"], row["add_auc_std"] = self.evaluate()
                    if self.best_by == "eval":
                        self._consider_best(row["add_auc"])
                row["time_iteration_s"] = time.perf_counter() - t0  # with bookkeeping, curriculum and evaluation
                logger.log(row)
                if self.iteration % self.rl.checkpoint_every == 0:
                    self.save("last")
        except BaseException:  # what is being written reaches the disk before the run's lock is released
            self.saver.wait(quiet=True)
            raise
        self.saver.wait()  # the epochs' checkpoints are on disk before the final ones
        self.finished = self.iteration >= self.max_epochs
        if not self.finished and not signals.stop_requested():
            log.info(
                "stopped by rl.max_minutes=%s at epoch %d of %d: re-run with a larger rl.max_minutes to continue",
                self.rl.max_minutes,
                self.iteration,
                self.max_epochs,
            )
        self.save("last", background=False)
        # the fallback best.pt of a run that never qualified one, written only once the run is finished: an
        # earlier one (at a stop) would be kept on resume and pass for this run's best over a later one
        if self.finished and not (self.run_dir / "best.pt").exists():
            self.save("best", background=False, fallback=True)
        logger.close()
        self._write_policy_artifact()

    def _rollout(self, stepper, policy, buffer, reward_fn):
        """`rollout(obs) -> (obs, infos)`: an epoch's collection, replayed from a CUDA graph (`rl.capture`)
        where the backend can record one, else the eager steps."""
        mode, env = self.rl.capture, self.env
        if mode not in CAPTURE:
            raise StageError(f"rl.capture '{mode}' is not one of {', '.join(CAPTURE)}")
        why_not = capture_unavailable(env, self.rl.profile)
        if mode == "on" and why_not:
            raise StageError(f"rl.capture=on: the rollout cannot be recorded as a CUDA graph here ({why_not})")
        if mode == "off" or why_not:
            return lambda obs: collect(stepper, policy, buffer, obs, reward_fn)
        self.ppo.capture = True  # the update's minibatch steps too (src/rl/update_graph.py)
        return CapturedRollout(env, policy, buffer, reward_fn, warmup=lambda o: self.ppo.act(o, deterministic=True))

    def _check_stability(self, unstable: int, nonfinite: int, world_steps: int) -> None:
        """Stop with a clear error when more than rl.unstable_fraction of the world-steps were unstable (the
        physics diverged) or had non-finite rewards in rl.unstable_epochs epochs in a row: nothing is learned.
        The message blames what happened: the physics, the rewards, or both."""
        fraction, epochs = self.rl.unstable_fraction, self.rl.unstable_epochs
        bad = unstable + nonfinite
        self.unstable_run = self.unstable_run + 1 if bad > fraction * world_steps else 0
        if epochs and self.unstable_run >= epochs:
            why = []
            if unstable:
                why.append(
                    f"{unstable} unstable (the physics diverges: check sim.timestep, the controller and hand gains)"
                )
            if nonfinite:
                why.append(f"{nonfinite} with non-finite rewards (check env.rewards and the demonstration's values)")
            log_csv = self.run_dir / "log.csv"
            raise StageError(
                f"epoch {self.iteration}: of {world_steps} world-steps, {' and '.join(why)}; over "
                f"rl.unstable_fraction={fraction} for {epochs} epochs in a row; stopping (see {log_csv})"
            )

    def _bookkeeping(self, infos: list[dict], update: dict, settings: dict) -> dict:
        row = step_means(infos, ("reward", "task", "imitation", "bc", "contact", "err_pos", "err_rot", "err_hinge"))
        ep = finished_episodes(infos)
        n = len(ep["length"])
        row.update(
            episodes=n,
            unstable=ep["unstable"],
            nonfinite=ep["nonfinite"],
            lr=update["lr"],
            kl=update["kl"],
            loss_actor=update["loss_actor"],
            loss_critic=update["loss_critic"],
            entropy=update["entropy"],
        )
        if n:
            row.update(
                episode_task=ep["episode"][:, 0].mean().item(),
                episode_length=ep["length"].float().mean().item(),
                failed=ep["failed"].float().mean().item(),
                **ep["ends"],
            )
            self.recent_task.extend(ep["episode"][:, 0].tolist())
        c = self.curriculum
        if isinstance(c, VirtualControllerCurriculum):
            c.record({k: ep["event_means"][:, i] for i, k in enumerate(TERMS)}, ep["event_lengths"])
        if c is not None and c.update(self.iteration):
            apply_curriculum(c, self.env, self.iteration, self.gen)
            # as the reference does on a change of gains: episodes of an easier task don't count toward best
            self.best, self.recent_task = -math.inf, deque(maxlen=100)
        if self.best_by == "task" and len(self.recent_task) >= min(20, self.recent_task.maxlen):
            self._consider_best(sum(self.recent_task) / len(self.recent_task))
        row["settings"] = c.log() if c is not None else settings
        return row

    def _consider_best(self, score: float) -> None:
        if self._stable_for_best() and score > self.best:
            self.best = score
            self.save("best")

    def _stable_for_best(self) -> bool:
        """Best checkpoints are only meaningful on the final task: the virtual controllers off, ManipTrans's
        gravity, friction and thresholds at their final values (episodes under its easier physics score higher)."""
        c = self.curriculum
        return c is None or c.settled(self.iteration)

    def evaluate(self) -> tuple[float, float]:
        if self.eval_env is None:
            self.eval_env = make_env(self.store, self.eval.episodes)
        e = self.eval_env
        achieved, alive = rollout(e, lambda o: self.ppo.act(o, deterministic=True)[0])
        auc = score(achieved, alive, e.task.obj, e.task.part_points, self.eval.tau_max)["add_auc"]
        return auc.mean().item(), auc.std(unbiased=False).item()

    def _write_policy_artifact(self) -> None:
        n = self.ppo.obs_norm
        ckpt.save_policy_artifact(
            self.run_dir / "policy.npz",
            n.mean,
            n.var.sqrt(),
            self.env.act_dim,
            Provenance("train", plain(self.cfg)),
            {"checkpoints": ["best.pt", "last.pt"], "iteration": self.iteration, "obs_dim": self.env.obs_dim},
        )


def capture_unavailable(env: BimanualEnv, profile: bool) -> str | None:
    """Why an epoch's rollout cannot be one CUDA graph here, or None when it can."""
    if not env.backend.capturable:
        return f"the {type(env.backend).__name__} on {env.device} records no CUDA graph"
    if env.controller != "pd":
        return f"env.virtual_controller.kind={env.controller} keeps state the graph would not see"
    if profile:
        return "rl.profile=true times each part with synchronisations"
    return None


def best_rule(rl: RLSettings) -> str:
    """`rl.best_by`, checked: what picks `best.pt`."""
    rule = rl.best_by
    if rule not in BEST_BY:
        raise StageError(f"rl.best_by '{rule}' is not one of {', '.join(BEST_BY)}")
    if rule == "eval" and rl.eval_every <= 0:
        raise StageError("rl.best_by=eval picks best.pt by the in-training evaluations: set rl.eval_every > 0")
    return rule


STALE_ON_FRESH_START = ("log.csv", "best.pt", "policy.npz", "eval")  # what an earlier attempt left


def prepare_run_dir(cfg: DictConfig, run_dir: Path) -> dict | None:
    """Create the run directory with its resolved config; return a checkpoint to resume from, if any.

    Without `last.pt` the run starts over: what an earlier attempt left (its log, best.pt, policy, evaluations)
    goes, so none of it passes for this run's. A resumed run keeps its log up to the checkpoint (Logger) and
    drops a best.pt saved after it."""
    resolved = plain(cfg)
    last = run_dir / "last.pt"
    state = None
    if last.exists():
        try:
            state = ckpt.load(last)
        except StageError as e:
            raise StageError(f"{e}; remove it to train this run from the start") from None
        saved = OmegaConf.to_container(upgrade_run_config(OmegaConf.create(state["config"])))
        diff = ckpt.config_difference(saved, resolved)
        if diff:
            raise StageError(
                f"{run_dir} holds a run with another config ({diff}); pick another run.tag=... or remove the directory"
            )
        _drop_later_best(run_dir, int(state["iteration"]))
    elif cfg.method.learn:
        stale = [run_dir / n for n in STALE_ON_FRESH_START if (run_dir / n).exists()]
        if stale:
            log.warning("%s: no last.pt, starting over; removing %s", run_dir, ", ".join(p.name for p in stale))
        for p in stale:
            shutil.rmtree(p) if p.is_dir() else p.unlink()
    run_dir.mkdir(parents=True, exist_ok=True)
    write_text_atomic(run_dir / "config.yaml", OmegaConf.to_yaml(OmegaConf.create(resolved)))
    if cfg.run.get("overrides"):
        write_text_atomic(run_dir / "overrides.yaml", OmegaConf.to_yaml(OmegaConf.create(list(cfg.run.overrides))))
    return state


def _drop_later_best(run_dir: Path, iteration: int) -> None:
    """A best.pt saved after the checkpoint a run resumes from belongs to iterations that are trained again."""
    best = run_dir / "best.pt"
    if not best.exists():
        return
    try:
        at = int(ckpt.load(best)["iteration"])
    except (StageError, KeyError, TypeError, ValueError):
        at = None
    if at is None or at > iteration:
        log.warning("%s: from iteration %s, after last.pt's %d (or unreadable); removed", best, at, iteration)
        best.unlink()


def _drop_finished_results(run_dir: Path) -> None:
    """What an earlier finish of a run that now trains on left: its fallback best.pt (the last state of a
    shorter budget, which would pass for this budget's best) and its evaluations."""
    best, stale = run_dir / "best.pt", []
    if best.exists():
        try:
            fallback = bool(ckpt.load(best).get("fallback", False))
        except StageError:
            fallback = True  # unreadable: nothing to keep
        if fallback:
            best.unlink()
            stale.append("best.pt (the fallback of an earlier finish)")
    if (run_dir / "eval").exists():
        shutil.rmtree(run_dir / "eval")
        stale.append("eval/ (of an earlier finish)")
    if stale:
        log.info("%s trains on: removed %s", run_dir, ", ".join(stale))


def train(cfg: DictConfig, run_dir: Path) -> Path:
    """Train (or, for a method that does not learn, evaluate) the run in `run_dir`, whose lock the caller
    holds; resume from its last.pt if there is one; evaluate the chosen checkpoint."""
    began = time.perf_counter()
    store = Store(cfg)
    state = prepare_run_dir(cfg, run_dir)
    if not cfg.method.learn:
        log.info("%s does not learn: evaluating the replay of the retargeted joints", cfg.method.name)
        evaluate_run(store, run_dir, None)
        return run_dir
    trainer = Trainer(store, run_dir)
    if state is not None:
        trainer.restore(state)
        trainer.finished = trainer.iteration >= trainer.max_epochs  # a larger rl.max_epochs trains on
        log.info("resuming %s at iteration %d of %d", run_dir, trainer.iteration, trainer.max_epochs)
        if not trainer.finished:
            _drop_finished_results(run_dir)
    if not trainer.finished:
        trainer.setup += time.perf_counter() - began  # total_s in log.csv counts it: time to solve includes it
        with signals.graceful_stop():
            trainer.run()
        signals.raise_if_stopped(trainer.iteration, run_dir)
    if not trainer.finished:  # stopped by rl.max_minutes: no evaluation of an unfinished run
        log.info("not evaluated: the run is at epoch %d of %d", trainer.iteration, trainer.max_epochs)
        return run_dir
    evaluate_run(store, run_dir, checkpoint_to_score(run_dir, trainer.eval.checkpoint), trainer.eval_env)
    return run_dir


def checkpoint_to_score(run_dir: Path, name: str) -> Path:
    """The finished run's checkpoint `name` (best or last). A best.pt that is missing or unreadable is
    removed with the evaluation that scored it, and last.pt is scored instead, with a warning that says so."""
    path = run_dir / f"{name}.pt"
    try:
        ckpt.load(path)
        return path
    except (StageError, OSError) as e:
        if name != "best":
            raise
        why = str(e)
    stale = [p for p in (path, run_dir / "eval" / "best-eval.npz") if p.exists()]
    for p in stale:
        p.unlink()
    log.warning(
        "%s (%s); removed %s; scoring last.pt instead", path, why, ", ".join(p.name for p in stale) or "nothing"
    )
    return run_dir / "last.pt"
