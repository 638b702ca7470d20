# PPO (src/rl/ppo.py) as the reference trains it (rl_games a2c_continuous, its example command); sizes follow
# the machine: ${if_cuda:<gpu>,<cpu>} resolves to the first value when CUDA is visible.
name: default
num_envs: ${if_cuda:4096,32}   # worlds (reference example: 4096; the paper's runs: 12,000)
horizon: 32                    # steps per world per epoch (reference: 32, rl_games' horizon_length; its script's
                               # --horizon 16 sets a key that rl_games never reads)
max_epochs: ${if_cuda:5000,600}  # the budget, in epochs (one rollout + one PPO update each; reference: 5000)
max_minutes: ${if_cuda:600,15}   # a wall-clock safety net only: training stops there even before max_epochs
eval_every: ${if_cuda:500,50}  # epochs between deterministic ADD-AUC evaluations (0: only at the end)
checkpoint_every: ${if_cuda:250,10}  # epochs between last.pt saves (written in the background; a stop saves it too)
unstable_fraction: 0.5       # training stops with an error when more than this share of the world-steps are
unstable_epochs: 3           # unstable or non-finite in this many epochs in a row (0: never)
best_by: task                # best.pt: task (highest mean task reward of the last 100 episodes once the
                             # curriculum has settled, the reference's rule) or eval (highest in-training ADD-AUC)
capture: auto                # auto: on a CUDA backend, each epoch's rollout replays one CUDA graph (src/rl/graphed.py);
                             # on: the same, an error where it cannot; off: eager steps (what the CPU runs)
profile: false               # log the policy / environment / reward share of each collection (synchronises
                             # the GPU around each part, so a little slower)
ppo:
  hidden: [512, 512, 256, 128]
  shared: true               # one ELU trunk for the actor and the critic (rl_games separate: False)
  lr: 3.0e-4
  lr_min: 1.0e-6
  lr_max: 1.0e-2
  kl_target: 0.008           # adaptive lr: /1.5 above 2x, x1.5 below 0.5x
  gamma: 0.99
  lmbda: 0.95
  clip: 0.2
  entropy: 0.0
  critic_coef: 4.0           # weight of (V - R)^2 / 2, rl_games' convention
  clip_value: true
  epochs: auto               # mini-epochs per update; auto: max(1, int(5 num_envs / 4096)) (reference)
  minibatches: 4             # minibatch = num_envs x horizon / this (reference: num_envs x 8, i.e. 4 at horizon 32)
  shuffle: false             # false: minibatches are contiguous slices of the batch, as rl_games takes them;
                             # true: a new random permutation each mini-epoch (the former default)
  advantage_norm: batch      # batch: advantages normalised once over the whole batch (rl_games); minibatch: per
                             # minibatch, as TorchRL's ClipPPOLoss (the former default)
  max_grad_norm: 1.0
  init_log_std: 0.0          # a fixed-at-start, learned log std; 0: std 1 (reference)
  init_mean_scale: 0.01      # bound of the uniform init of the action-mean layer's weights
  bounds_coef: 1.0e-4
  normalize_obs: false       # running mean/std of the observations (reference: off; observations are clipped)
  reward_scale: 0.1          # rewards x this before the returns (rl_games scale_value)
  normalize_value: true      # the critic learns returns normalised by their running mean and std
  normalize_return: false    # true: the former default, rewards divided by a running std of the return
  clip_obs: 5.0              # normalised observations are clipped to this (with normalize_obs)
