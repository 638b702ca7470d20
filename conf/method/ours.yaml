# @package _global_
# DexMachina as the reference release trains it: task + auxiliary rewards, hybrid actions, and the virtual
# object controller (a PD force on the object's 7 DoFs, src/sim/virtual_controller.py) on a curriculum of
# competence-gated decays (src/rl/curriculum.py). Values: the reference's example command.
method:
  name: ours
  learn: true
  curriculum:
    type: virtual_controller
    kp_init: 80.0         # N/m on the translations, N m/rad on the rotations and the hinge
    kv_init: 5.0          # N s/m, N m s/rad
    force_init: 50.0      # N, N m: limit of the force on each DoF
    decay: [0.9, 0.9, 1.0]     # upper kp, kv, force limit x this per decay
    lower: [0.8, 0.8, 1.0]     # after each change every world draws its gains per DoF in [lower x upper, upper]
    thresholds: {task: 0.6, imitation: 0.01, bc: 0.01, contact: 0.01}   # mean of each reward deque for a decay
    window: 30            # reset events in each deque
    wait: 100             # epochs before the first decay         } the reference's counts for its 5000-epoch
    gap: 40               # epochs between decays                 } budget (timing_epochs); they scale with
    dialback_wait: 500    # epochs without a decay before a dial-back } rl.max_epochs
    zero_epochs: 1000     # the gains are 0 for the last this many epochs }
    timing_epochs: 5000   # 0: use the four counts as they are
    length_slack: 2       # steps: decays need a mean episode length >= the clip's steps - this
    zero_kp: 0.05         # upper kp below this (or the force limit below zero_force): all gains 0
    zero_force: 0.01
    zero_lower_kp: 0.1    # lower kp below this: the lower gains are 0
    dialback_length: 80   # steps: a dial-back needs the achieved episode length (EMA) under this
    dialback_kp: 0.98     # a dial-back restores the previous gains, kp x this
    pace: false           # true: also decay when behind an even schedule to zero_kp at the hard stop (ours_weld)
