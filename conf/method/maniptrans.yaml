# ManipTrans curriculum (paper appendix): exponential schedules of gravity 0 -> 9.81, friction 4 -> 1 and
# early-termination thresholds, with task + auxiliary rewards and hybrid actions.
name: maniptrans
learn: true
curriculum:
  type: maniptrans
  interval: 0.1         # schedule steps every this fraction of the training budget (iterations or minutes)
  final: 0.7            # values reach their final settings at this fraction
  gravity: [9.81, 0.005]     # pseudo value g_bar (applied gravity = 9.81 - g_bar)
  friction: [4.0, 1.0]
  eps_finger: [0.1, 0.05]    # m, mean keypoint error that ends an episode
  eps_pos: [0.1, 0.03]       # m
  eps_rot: [1.57, 0.52]      # rad
terminations:
  early_task: 0.0       # its schedule of error thresholds replaces env.terminations.max_*; the measured recipe
                        # (README) ended no episode on the task reward
