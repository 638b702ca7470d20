hand:
  name: allegro
  source:
    root: ../shared/hands
    dir: allegro
  gains:
    finger:
      kp: 30
      kv: 2
      force: 100
    wrist_rot:
      kp: 60
      kv: 5
      force: 100
    wrist_trans:
      kp: 350
      kv: 20
      force: 100
  retarget:
    scaling: 1.7
    low_pass_alpha: 1.0
  left:
    mjcf: assets/hands/allegro/allegro_left.xml
    urdf: allegro_hand_left_6dof.urdf
    add_wrist: false
    wrist_link: base_dummy_link
    wrist_trans:
    - L_forearm_tx_link_joint
    - L_forearm_ty_link_joint
    - L_forearm_tz_link_joint
    wrist_rot:
    - L_forearm_roll_link_joint
    - L_forearm_pitch_link_joint
    - L_forearm_yaw_link_joint
    finger_joints:
    - joint_0.0
    - joint_1.0
    - joint_2.0
    - joint_3.0
    - joint_4.0
    - joint_5.0
    - joint_6.0
    - joint_7.0
    - joint_8.0
    - joint_9.0
    - joint_10.0
    - joint_11.0
    - joint_12.0
    - joint_13.0
    - joint_14.0
    - joint_15.0
    mimic: {}
    tip_links:
    - link_15.0_tip
    - link_11.0_tip
    - link_7.0_tip
    - link_3.0_tip
    keypoint_links:
    - link_15.0_tip
    - link_11.0_tip
    - link_7.0_tip
    - link_3.0_tip
    - base_link
    - link_0.0
    - link_1.0
    - link_2.0
    - link_3.0
    - link_4.0
    - link_5.0
    - link_6.0
    - link_7.0
    - link_8.0
    - link_9.0
    - link_10.0
    - link_11.0
    - link_12.0
    - link_13.0
    - link_14.0
    - link_15.0
    collision_links:
    - base_link
    - link_0.0
    - link_1.0
    - link_2.0
    - link_3.0
    - link_3.0_tip
    - link_4.0
    - link_5.0
    - link_6.0
    - link_7.0
    - link_7.0_tip
    - link_8.0
    - link_9.0
    - link_10.0
    - link_11.0
    - link_11.0_tip
    - link_12.0
    - link_13.0
    - link_14.0
    - link_15.0
    - link_15.0_tip
    retarget:
      origin_link: base_dummy_link
      target_links:
      - link_15.0_tip
      - link_11.0_tip
      - link_7.0_tip
      - link_3.0_tip
      human_idx:
      - 16
      - 17
      - 18
      - 19
  right:
    mjcf: assets/hands/allegro/allegro_right.xml
    urdf: allegro_hand_right_6dof.urdf
    add_wrist: false
    wrist_link: base_dummy_link
    wrist_trans:
    - R_forearm_tx_link_joint
    - R_forearm_ty_link_joint
    - R_forearm_tz_link_joint
    wrist_rot:
    - R_forearm_roll_link_joint
    - R_forearm_pitch_link_joint
    - R_forearm_yaw_link_joint
    finger_joints:
    - joint_0.0
    - joint_1.0
    - joint_2.0
    - joint_3.0
    - joint_4.0
    - joint_5.0
    - joint_6.0
    - joint_7.0
    - joint_8.0
    - joint_9.0
    - joint_10.0
    - joint_11.0
    - joint_12.0
    - joint_13.0
    - joint_14.0
    - joint_15.0
    mimic: {}
    tip_links:
    - link_15.0_tip
    - link_3.0_tip
    - link_7.0_tip
    - link_11.0_tip
    keypoint_links:
    - link_15.0_tip
    - link_3.0_tip
    - link_7.0_tip
    - link_11.0_tip
    - base_link
    - link_0.0
    - link_1.0
    - link_2.0
    - link_3.0
    - link_4.0
    - link_5.0
    - link_6.0
    - link_7.0
    - link_8.0
    - link_9.0
    - link_10.0
    - link_11.0
    - link_12.0
    - link_13.0
    - link_14.0
    - link_15.0
    collision_links:
    - base_link
    - link_0.0
    - link_1.0
    - link_2.0
    - link_3.0
    - link_3.0_tip
    - link_4.0
    - link_5.0
    - link_6.0
    - link_7.0
    - link_7.0_tip
    - link_8.0
    - link_9.0
    - link_10.0
    - link_11.0
    - link_11.0_tip
    - link_12.0
    - link_13.0
    - link_14.0
    - link_15.0
    - link_15.0_tip
    retarget:
      origin_link: base_dummy_link
      target_links:
      - link_15.0_tip
      - link_3.0_tip
      - link_7.0_tip
      - link_11.0_tip
      human_idx:
      - 16
      - 17
      - 18
      - 19
clip:
  name: lidbox-0-100
  obj: lidbox
  start: 0
  end: 100
  subject: s01
  use: u01
env:
  name: default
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
      imitation: 0.0
      bc: 0.0
      contact: 0.0
      action: 0.01
      force: 0.1
    task_betas:
    - 1.0
    - 20.0
    - 5.0
    imitation_beta: 20.0
    wrist_betas:
    - 3.0
    - 10.0
    wrist_weight: 0.5
    bc_beta: 500.0
    contact_beta: 10.0
    contact_dmax: 1.0
    mask_zero_contact: true
    force_threshold: 500.0
  terminations:
    drop_below: 0.35
    early_task: 0.6
    early_interval: 5
    max_keypoint_error: 0.0
    max_object_error: 0.0
    max_object_rotation: 0.0
  observations:
    qvel: 0.1
    ang_vel: 0.25
    lin_vel: 2.0
    force: 0.01
    clip: 5.0
  probe_points: 300
  stagger: false
  virtual_controller:
    kind: pd
    impedance: 0.9
    torque_scale: 5.0
method:
  name: objdex
  learn: true
  curriculum:
    type: none
sim:
  name: warp
  backend: warp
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
    hand_gravcomp: 0.8
  collision:
    hand_self: true
    hand_hand: false
  warp:
    nconmax: 64
    njmax: null
    compile_workers: auto
rl:
  name: default
  num_envs: 4096
  horizon: 16
  max_epochs: 1000
  max_minutes: 14.5
  eval_every: 500
  checkpoint_every: 10
  unstable_fraction: 0.5
  unstable_epochs: 3
  best_by: task
  profile: false
  ppo:
    hidden:
    - 512
    - 512
    - 256
    - 128
    shared: true
    lr: 0.0003
    lr_min: 1.0e-06
    lr_max: 0.01
    kl_target: 0.008
    gamma: 0.99
    lmbda: 0.95
    clip: 0.2
    entropy: 0.0
    critic_coef: 4.0
    clip_value: true
    epochs: auto
    minibatches: 2
    max_grad_norm: 1.0
    init_log_std: 0.0
    init_mean_scale: 0.01
    bounds_coef: 0.0001
    normalize_obs: false
    reward_scale: 0.1
    normalize_value: true
    normalize_return: false
    clip_obs: 5.0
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
  terms_gains: first
  squeeze:
  - 0.0
  - 0.02
  - 0.04
  - 0.08
  collect_to: null
  log_rows: 500
  index: results/index.yaml
  report: docs/results.md
  readmes: null
  headline: README.md
  headline_out: null
logger:
  name: csv
  print_every: 1
seed: 2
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
bench:
  num_envs: 4096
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
  variant: ''
  overrides: []
  dir: outputs/runs/default/allegro/lidbox-0-100/objdex/seed2
