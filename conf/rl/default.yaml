# PPO (src/rl/ppo.py) with the reference's network and losses; sizes follow the machine:
# ${if_cuda:<gpu>,<cpu>} resolves to the first value when CUDA is visible.
name: default
num_envs: ${if_cuda:16384,32}  # on the GPU 16384 learned faster than 8192 (README: "Worlds, horizon and
                               # minibatches")
horizon: 16                  # steps per world per iteration (reference)
max_iterations: ${if_cuda:2000,1000}
max_minutes: ${if_cuda:60,10}  # wall-clock budget; training stops at whichever comes first
eval_every: ${if_cuda:50,20}   # iterations between ADD-AUC evaluations (0: only at the end)
checkpoint_every: 10
best_by: task                # best.pt: task (highest mean task reward of the last 100 episodes, the reference's
                             # rule) or eval (highest in-training ADD-AUC, deterministic; needs eval_every > 0)
profile: false               # log the policy / environment / reward-normalisation share of each collection
                             # (synchronises the GPU around each part, so a little slower)
ppo:
  hidden: [512, 512, 256, 128]
  lr: 3.0e-4
  kl_target: 0.008
  gamma: 0.99
  lmbda: 0.95
  clip: 0.2
  entropy: 0.0
  critic_coef: 2.0
  epochs: 5
  minibatches: 4
  max_grad_norm: 1.0
  init_log_std: -1.0
  bounds_coef: 1.0e-4
  normalize_obs: true
  normalize_reward: true
