hand:
  name: schunk
  source:
    root: ../shared/hands
    dir: schunk
  gains:
    finger:
      kp: 80
      kv: 4.5
      force: 80
    wrist_rot:
      kp: 80
      kv: 5
      force: 100
    wrist_trans:
      kp: 350
      kv: 8
      force: 100
  retarget:
    scaling: 1.3
    low_pass_alpha: 1.0
  left:
    mjcf: assets/hands/schunk/schunk_left.xml
    urdf: schunk_hand_left_6dof.urdf
    add_wrist: false
    wrist_link: left_hand_base_link
    wrist_trans:
    - L_forearm_tx_link_joint
    - L_forearm_ty_link_joint
    - L_forearm_tz_link_joint
    wrist_rot:
    - L_forearm_roll_link_joint
    - L_forearm_pitch_link_joint
    - L_forearm_yaw_link_joint
    finger_joints:
    - left_hand_Thumb_Opposition
    - left_hand_Thumb_Flexion
    - left_hand_Ring_Finger
    - left_hand_Finger_Spread
    - left_hand_Pinky
    - left_hand_Index_Finger_Proximal
    - left_hand_Index_Finger_Distal
    - left_hand_Middle_Finger_Proximal
    - left_hand_Middle_Finger_Distal
    mimic:
      left_hand_j3:
      - left_hand_Thumb_Flexion
      - 1.01511
      - 0
      left_hand_j4:
      - left_hand_Thumb_Flexion
      - 1.44889
      - 0
      left_hand_j5:
      - left_hand_Thumb_Opposition
      - -1
      - 0
      left_hand_ring_spread:
      - left_hand_Finger_Spread
      - 0.5
      - 0
      left_hand_j12:
      - left_hand_Ring_Finger
      - 1.3588
      - 0
      left_hand_j16:
      - left_hand_Ring_Finger
      - 1.42093
      - 0
      left_hand_j13:
      - left_hand_Pinky
      - 1.3588
      - 0
      left_hand_j17:
      - left_hand_Pinky
      - 1.42307
      - 0
      left_hand_index_spread:
      - left_hand_Finger_Spread
      - 0.5
      - 0
      left_hand_j14:
      - left_hand_Index_Finger_Distal
      - 1.045
      - 0
      left_hand_j15:
      - left_hand_Middle_Finger_Distal
      - 1.0454
      - 0
    tip_links:
    - thtip
    - fftip
    - mftip
    - rftip
    - lftip
    keypoint_links:
    - thtip
    - fftip
    - mftip
    - rftip
    - lftip
    - left_hand_base_link
    - left_hand_e1
    - left_hand_z
    - left_hand_a
    - left_hand_b
    - left_hand_c
    - left_hand_e2
    - left_hand_virtual_j
    - left_hand_j
    - left_hand_n
    - left_hand_r
    - left_hand_virtual_i
    - left_hand_i
    - left_hand_m
    - left_hand_q
    - left_hand_virtual_l
    - left_hand_l
    - left_hand_p
    - left_hand_t
    - left_hand_virtual_k
    - left_hand_k
    - left_hand_o
    - left_hand_s
    collision_links:
    - left_hand_base_link
    - left_hand_e1
    - left_hand_z
    - left_hand_a
    - left_hand_b
    - left_hand_c
    - left_hand_e2
    - left_hand_virtual_j
    - left_hand_j
    - left_hand_n
    - left_hand_r
    - left_hand_virtual_i
    - left_hand_i
    - left_hand_m
    - left_hand_q
    - left_hand_virtual_l
    - left_hand_l
    - left_hand_p
    - left_hand_t
    - left_hand_virtual_k
    - left_hand_k
    - left_hand_o
    - left_hand_s
    retarget:
      origin_link: left_hand_base_link
      target_links:
      - thtip
      - fftip
      - mftip
      - rftip
      - lftip
      - left_hand_b
      - left_hand_p
      - left_hand_o
      - left_hand_n
      - left_hand_i
      human_idx:
      - 16
      - 17
      - 18
      - 19
      - 20
      - 14
      - 2
      - 5
      - 11
      - 8
  right:
    mjcf: assets/hands/schunk/schunk_right.xml
    urdf: schunk_hand_right_6dof.urdf
    add_wrist: false
    wrist_link: right_hand_base_link
    wrist_trans:
    - R_forearm_tx_link_joint
    - R_forearm_ty_link_joint
    - R_forearm_tz_link_joint
    wrist_rot:
    - R_forearm_roll_link_joint
    - R_forearm_pitch_link_joint
    - R_forearm_yaw_link_joint
    finger_joints:
    - right_hand_Thumb_Opposition
    - right_hand_Thumb_Flexion
    - right_hand_Ring_Finger
    - right_hand_Finger_Spread
    - right_hand_Pinky
    - right_hand_Index_Finger_Proximal
    - right_hand_Index_Finger_Distal
    - right_hand_Middle_Finger_Proximal
    - right_hand_Middle_Finger_Distal
    mimic:
      right_hand_j3:
      - right_hand_Thumb_Flexion
      - 1.01511
      - 0
      right_hand_j4:
      - right_hand_Thumb_Flexion
      - 1.44889
      - 0
      right_hand_j5:
      - right_hand_Thumb_Opposition
      - 1
      - 0
      right_hand_ring_spread:
      - right_hand_Finger_Spread
      - 0.5
      - 0
      right_hand_j12:
      - right_hand_Ring_Finger
      - 1.3588
      - 0
      right_hand_j16:
      - right_hand_Ring_Finger
      - 1.42093
      - 0
      right_hand_j13:
      - right_hand_Pinky
      - 1.3588
      - 0
      right_hand_j17:
      - right_hand_Pinky
      - 1.42307
      - 0
      right_hand_index_spread:
      - right_hand_Finger_Spread
      - 0.5
      - 0
      right_hand_j14:
      - right_hand_Index_Finger_Distal
      - 1.045
      - 0
      right_hand_j15:
      - right_hand_Middle_Finger_Distal
      - 1.0454
      - 0
    tip_links:
    - thtip
    - fftip
    - mftip
    - rftip
    - lftip
    keypoint_links:
    - thtip
    - fftip
    - mftip
    - rftip
    - lftip
    - right_hand_base_link
    - right_hand_e1
    - right_hand_z
    - right_hand_a
    - right_hand_b
    - right_hand_c
    - right_hand_e2
    - right_hand_virtual_j
    - right_hand_j
    - right_hand_n
    - right_hand_r
    - right_hand_virtual_i
    - right_hand_i
    - right_hand_m
    - right_hand_q
    - right_hand_virtual_l
    - right_hand_l
    - right_hand_p
    - right_hand_t
    - right_hand_virtual_k
    - right_hand_k
    - right_hand_o
    - right_hand_s
    collision_links:
    - right_hand_base_link
    - right_hand_e1
    - right_hand_z
    - right_hand_a
    - right_hand_b
    - right_hand_c
    - right_hand_e2
    - right_hand_virtual_j
    - right_hand_j
    - right_hand_n
    - right_hand_r
    - right_hand_virtual_i
    - right_hand_i
    - right_hand_m
    - right_hand_q
    - right_hand_virtual_l
    - right_hand_l
    - right_hand_p
    - right_hand_t
    - right_hand_virtual_k
    - right_hand_k
    - right_hand_o
    - right_hand_s
    retarget:
      origin_link: right_hand_base_link
      target_links:
      - thtip
      - fftip
      - mftip
      - rftip
      - lftip
      - right_hand_b
      - right_hand_p
      - right_hand_o
      - right_hand_n
      - right_hand_i
      human_idx:
      - 16
      - 17
      - 18
      - 19
      - 20
      - 14
      - 2
      - 5
      - 11
      - 8
clip:
  name: lidbox-0-300
  obj: lidbox
  start: 0
  end: 300
  subject: s01
  use: u01
method:
  name: maniptrans
  learn: true
  curriculum:
    type: maniptrans
    interval: 0.1
    final: 0.7
    gravity:
    - 9.81
    - 0.005
    friction:
    - 4.0
    - 1.0
    eps_finger:
    - 0.1
    - 0.05
    eps_pos:
    - 0.1
    - 0.03
    eps_rot:
    - 1.57
    - 0.52
  terminations:
    early_task: 0.0
sim:
  name: cpu
  backend: cpu
  timestep: 0.008333333
  substeps: 2
  integrator: implicitfast
  solver: newton
  cone: pyramidal
  iterations: 20
  ls_iterations: 10
  scene:
    floor: true
    support:
      enabled: true
      xy:
      - 0.0
      - -0.08
      top: 0.95
      size:
      - 0.2
      - 0.2
      - 0.1
      friction: 1.0
    object_pos:
    - 0.0
    - 0.0
    - 0.0
    hand_gravcomp: 1.0
  collision:
    hand_self: false
    hand_hand: false
  warp:
    nconmax: 64
    njmax: null
    compile_workers: auto
rl:
  name: default
  num_envs: 64
  horizon: 16
  max_iterations: 100000
  max_minutes: 50
  eval_every: 100
  checkpoint_every: 10
  best_by: task
  profile: false
  ppo:
    hidden:
    - 512
    - 512
    - 256
    - 128
    lr: 0.0003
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
    bounds_coef: 0.0001
    normalize_obs: true
    normalize_reward: true
eval:
  name: default
  episodes: 20
  checkpoint: best
  tau_max: 0.1
  thresholds: 101
  target: null
  sweep_dir: null
  figures_dir: null
  grid: null
  solve_marks:
  - 2
  - 4
  - 8
  solve_bar: 0.8
  startup_s: 0.0
  squeeze:
  - 0.0
  - 0.02
  - 0.04
  - 0.08
logger:
  name: csv
  print_every: 1
seed: 1
dry_run: false
device: auto
paths:
  outputs: outputs
  cache: outputs/devcache
data:
  format: auto
  root: null
  mano_dir: null
  processed_dir: null
  playback: demo
  seed: 0
  surface_points: 800
  hinge_margin: 0.1
  object:
    density: 500.0
    min_part_mass: 0.005
    friction: 1.0
    hinge_damping: 0.02
    hinge_armature: 0.001
  coacd:
    threshold: 0.08
    max_convex_hull: 12
    max_ch_vertex: 48
    preprocess_mode: auto
    preprocess_resolution: 30
    resolution: 1000
    mcts_nodes: 12
    mcts_iterations: 60
    mcts_max_depth: 2
    seed: 0
    timeout_s: 180
  synthetic:
    hand_scale: 1.0
    clearance: 0.0015
    pregrasp: 0.04
    lift:
    - 0.08
    - 0.12
    rotate_deg:
    - 20
    - 40
    tilt_deg:
    - 5
    - 12
    lid_deg:
    - 60
    - 85
env:
  actions:
    mode: hybrid
    wrist_trans_scale: 0.1
    wrist_rot_scale: 1.0
    wide_margin:
    - 0.2
    - 0.5
  rewards:
    weights:
      task: 1.0
      imitation: 0.3
      bc: 0.3
      contact: 3.0
      action: 0.01
      force: 0.1
    task_betas:
    - 10.0
    - 1.0
    - 5.0
    imitation_beta: 20.0
    bc_beta: 10.0
    contact_beta: 10.0
    contact_dmax: 1.0
    force_threshold: 500.0
  terminations:
    drop_below: 0.3
    early_task: 0.5
    max_keypoint_error: 0.08
    max_object_error: 0.05
    max_object_rotation: 0.0
  observations:
    qvel: 0.1
    ang_vel: 0.25
    lin_vel: 2.0
    force: 0.01
    clip: 5.0
  probe_points: 300
  stagger: true
  virtual_controller:
    impedance: 0.9
    torque_scale: 5.0
bench:
  num_envs: 64
  steps: 200
  warmup: 10
  profile: true
prebuild:
  arch: 90
  sm_count: 132
  format: cubin
  cache: null
  threads: 2
retarget:
  demo: null
  device: auto
  threads: 1
  iterations: 20
  tol: 0.002
  damping: 1.0
  huber_delta: 0.02
  vector_weight: 1.0
  position_weights:
    wrist: 0.05
    tips: 0.1
    other: 0.0
  smooth:
    finger: 0.004
    wrist_rot: 0.004
    wrist_trans: 4.0
  prior:
    finger: 0.0001
    wrist_rot: 0.0
    wrist_trans: 0.0
  finger_init: mid
  wrist_init: mano
  replay:
    steps: 60
    backend: null
  tracking: true
contact:
  gamma: 0.01
  max_points: 50
run:
  tag: ''
  dir: outputs/runs/default/schunk/lidbox-0-300/maniptrans/seed1
