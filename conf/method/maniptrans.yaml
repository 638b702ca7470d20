# @package _global_
# ManipTrans curriculum (paper appendix; reference envs/maniptrans_curr.py): exponential schedules of gravity
# 0 -> 9.81, friction 4 -> 1 and early-termination error thresholds, with task + auxiliary rewards and hybrid
# actions; no virtual object controller.
method:
  name: maniptrans
  learn: true
  curriculum:
    type: maniptrans
    interval_epochs: 500  # schedule steps every this many epochs  } at timing_epochs; both scale with
    zero_epochs: 1000     # final values for the last this many     } rl.max_epochs
    timing_epochs: 5000
    gravity: [9.81, 0.005]     # pseudo value g_bar (applied gravity = 9.81 - g_bar)
    friction: [4.0, 1.0]
    eps_finger: [0.1, 0.05]    # m, mean keypoint error that ends an episode
    eps_pos: [0.1, 0.03]       # m
    eps_rot: [1.57, 0.52]      # rad
