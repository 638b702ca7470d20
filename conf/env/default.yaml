# The environment shared by every method (src/app/env.py builds it). A method preset (conf/method/*.yaml)
# writes its own env.* values over these through Hydra's composition, e.g. objdex's reward weights.
name: default
actions:
  mode: hybrid        # hybrid | absolute | residual | kinematic (src/rl/actions.py)
  wrist_trans_scale: 0.1   # m, s_T: wrist translation residual per unit action (reference: 0.1)
  wrist_rot_scale: 1.0     # rad, s_R: wrist rotation residual per unit action (reference: 1.0)
  wide_margin: [0.2, 0.5]  # m, rad: train-time wrist limits = the clip's range +- this (reference); also the
                           # joint ranges of the BC reward
  wrist_limits: clip       # hybrid wrist targets clamped to those limits (reference), or `joint`: to the
                           # joints' own range only (+-5 m, +-6.2 rad)
rewards:              # src/rl/rewards.py; weights and betas from the reference's example command
  weights: {task: 1.0, imitation: 0.3, bc: 0.3, contact: 3.0, action: 0.01, force: 0.1}
  task_betas: [10.0, 1.0, 5.0]   # position [1/m], rotation [1/rad], hinge [1/rad^2] (exp(-b d^2 / 2))
  imitation_beta: 20.0           # 1/m, keypoints
  wrist_betas: [3.0, 10.0]       # wrist rotation [1/rad], position [1/m]
  wrist_weight: 0.5              # the wrist's share of the imitation reward (reference -imw)
  bc_beta: 500.0                 # exp(-b (target - q_ref)^2 / (2 range))
  contact_beta: 10.0             # 1/m
  contact_dmax: 1.0              # m, distance charged when only one of policy/demo is in contact ...
  mask_zero_contact: true        # ... and when neither is (reference); false: the paper's text, such a slot pays 1
  force_threshold: 500.0         # N, contact force above this is penalised
terminations:         # src/rl/env.py; evaluation keeps only the fall
  drop_below: 0.35    # m below the support's top (0.6 m world: the reference's table height)
  early_task: 0.6     # the early reset: summed task reward < this x steps (in whole intervals); 0: off
  early_interval: 5   # steps
  max_keypoint_error: 0.0   # m, > 0 ends an episode whose mean keypoint error exceeds it (off: reference)
  max_object_error: 0.0     # m, the same for the object position error
  max_object_rotation: 0.0  # rad, the same for the object rotation error
observations:
  qvel: 0.1
  ang_vel: 0.25
  lin_vel: 2.0
  force: 0.01
  clip: 5.0
  distance_links: keypoints  # whose distance to each part is observed: every keypoint of each hand (a site
                             # per collision link and the tips, the reference's -obt) | tips (fingertips only)
probe_points: 300     # object surface points per part used for the keypoints' distances
stagger: false        # true: training starts every world at a random frame once, so episodes end out of step
                      # (the reference starts them all at frame 0)
virtual_controller:   # src/sim/virtual_controller.py; its gains come from method.curriculum
  kind: pd            # pd: the reference's PD force on the 7 object DoFs | weld: the legacy welds (ours_weld)
  impedance: 0.9      # weld only: share of the object's dynamics the weld overrides at full strength (0-1)
  torque_scale: 5.0   # weld only: weight of the welds' rotation rows against their position rows
