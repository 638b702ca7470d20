"""Typed settings of the learning side (conf/env/default.yaml, conf/method/*.yaml and conf/rl/*.yaml hold
the values; `src.settings.typed` builds them): the environment (actions, rewards, terminations,
observations, the virtual controller's kind), the method and the PPO run. Each class mirrors its node key
for key and holds no defaults."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

# the options that take one of a few names (checked before a stage starts: src.app.config.CHOICES)
ACTION_MODES = ("hybrid", "absolute", "residual", "kinematic")  # env.actions.mode (src/rl/actions.py)
CURRICULUM_TYPES = ("none", "virtual_controller", "maniptrans")  # method.curriculum.type (src/rl/curriculum.py)
BEST_BY = ("task", "eval")  # rl.best_by: what picks best.pt (src/app/training.py)
CAPTURE = ("auto", "on", "off")  # rl.capture: the rollout as a CUDA graph (src/rl/graphed.py)
ADVANTAGE_NORMS = ("batch", "minibatch")  # rl.ppo.advantage_norm (src/rl/loss.py)
DISTANCE_LINKS = ("keypoints", "tips")  # env.observations.distance_links (src/rl/observations.py)
WRIST_LIMITS = ("clip", "joint")  # env.actions.wrist_limits: the hybrid wrist target's clamp (src/rl/actions.py)


@dataclass(frozen=True)
class ActionSettings:
    """`env.actions` (src/rl/actions.py)."""

    mode: str  # hybrid | absolute | residual | kinematic
    wrist_trans_scale: float  # m per unit action
    wrist_rot_scale: float  # rad per unit action
    wide_margin: tuple[float, float]  # m, rad around the clip's wrist range
    wrist_limits: str  # clip | joint: the hybrid wrist target within the clip's range +- wide_margin, or the joints'


@dataclass(frozen=True)
class ObsScales:
    """`env.observations`: scales of the observation terms, the clip of the scaled values, and which of the
    hands' keypoints observe their distance to the object's parts."""

    qvel: float
    ang_vel: float
    lin_vel: float
    force: float
    clip: float
    distance_links: str  # keypoints: every keypoint (a site per collision link, the tips) | tips


@dataclass(frozen=True)
class RewardWeights:
    """`env.rewards.weights`: each term's weight (the action and force penalties subtract)."""

    task: float
    imitation: float
    bc: float
    contact: float
    action: float
    force: float


@dataclass(frozen=True)
class RewardConfig:
    """`env.rewards`."""

    weights: RewardWeights
    task_betas: tuple[float, float, float]  # position [1/m], rotation [1/rad], hinge [1/rad^2]
    imitation_beta: float  # keypoints [1/m]
    wrist_betas: tuple[float, float]  # wrist rotation [1/rad], position [1/m]
    wrist_weight: float  # share of the wrist term in the imitation reward
    bc_beta: float
    contact_beta: float  # 1/m
    contact_dmax: float  # m
    mask_zero_contact: bool  # a slot where neither hand nor demo touches scores exp(-beta d_max), not 1
    force_threshold: float  # N


@dataclass(frozen=True)
class TerminationConfig:
    """The terminations as the environment applies them (`TerminationSettings.config`)."""

    drop_below: float  # m (world): the object's base under this ends the episode
    early_task: float  # > 0: the early reset on the summed task reward (see the module docstring)
    early_interval: int  # steps
    # > 0 ends an episode whose error exceeds it (0: off): mean keypoint error (m), object position (m) and
    # rotation (rad). The ManipTrans curriculum sets its own schedule of these (Conditions.limits).
    max_errors: tuple[float, float, float]


@dataclass(frozen=True)
class PPOConfig:
    """`rl.ppo`."""

    hidden: tuple[int, ...]
    shared: bool
    lr: float
    lr_min: float
    lr_max: float
    kl_target: float
    gamma: float
    lmbda: float
    clip: float
    entropy: float
    critic_coef: float
    clip_value: bool
    epochs: int | str
    minibatches: int
    shuffle: bool  # a random permutation each mini-epoch; False: contiguous slices (rl_games)
    advantage_norm: str  # batch | minibatch
    max_grad_norm: float
    init_log_std: float
    init_mean_scale: float
    bounds_coef: float
    normalize_obs: bool
    reward_scale: float
    normalize_value: bool
    normalize_return: bool
    clip_obs: float

    def mini_epochs(self, num_envs: int) -> int:
        if self.epochs == "auto":
            return max(1, int(5 * num_envs / 4096))
        return int(self.epochs)


@dataclass(frozen=True)
class TerminationSettings:
    """`env.terminations` as configured (the fall height below the support's top)."""

    drop_below: float  # m below the support's top
    early_task: float
    early_interval: int
    max_keypoint_error: float  # m, 0: off
    max_object_error: float  # m, 0: off
    max_object_rotation: float  # rad, 0: off

    def config(self, support_top: float) -> TerminationConfig:
        """The terminations in world terms, for a support whose top is at `support_top` (m)."""
        limits = (self.max_keypoint_error, self.max_object_error, self.max_object_rotation)
        return TerminationConfig(support_top - self.drop_below, self.early_task, self.early_interval, limits)


@dataclass(frozen=True)
class ControllerSettings:
    """`env.virtual_controller`: which controller assists; its gains come from the method's curriculum."""

    kind: str  # pd | weld
    impedance: float  # weld only
    torque_scale: float  # weld only


@dataclass(frozen=True)
class EnvSettings:
    """`env`."""

    name: str
    actions: ActionSettings
    rewards: RewardConfig
    terminations: TerminationSettings
    observations: ObsScales
    probe_points: int  # object surface points per part for fingertip distances
    stagger: bool  # start every world at a random frame once
    virtual_controller: ControllerSettings


@dataclass(frozen=True)
class CsvLoggerSettings:
    """`logger=csv`: the CSV of every epoch and the progress line."""

    name: str
    print_every: int  # epochs between progress lines


@dataclass(frozen=True)
class WandbLoggerSettings:
    """`logger=wandb`: the CSV, and Weights & Biases."""

    name: str
    print_every: int
    project: str
    mode: str  # offline | online | disabled (wandb.init's)


LOGGERS = {"csv": CsvLoggerSettings, "wandb": WandbLoggerSettings}


@dataclass(frozen=True)
class MethodSettings:
    """`method`: its name, whether it learns, and its curriculum (typed by `src.rl.curriculum.make_curriculum`)."""

    name: str
    learn: bool
    curriculum: dict[str, Any]  # type: none | virtual_controller | maniptrans, and that curriculum's settings


@dataclass(frozen=True)
class RLSettings:
    """`rl`: the run's sizes and budget, and PPO."""

    name: str
    num_envs: int
    horizon: int
    max_epochs: int
    max_minutes: float
    eval_every: int
    checkpoint_every: int
    unstable_fraction: float
    unstable_epochs: int
    best_by: str  # task | eval
    capture: str  # auto | on | off
    profile: bool
    ppo: PPOConfig
