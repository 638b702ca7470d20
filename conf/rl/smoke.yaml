# A handful of worlds and epochs: finishes on the CPU in under 2 minutes for any method.
defaults:
  - default
  - _self_

name: smoke
num_envs: 4
horizon: 8
max_epochs: 3
max_minutes: 2
eval_every: 0
checkpoint_every: 1
ppo:
  hidden: [64, 64]
  epochs: 2
  minibatches: 2
