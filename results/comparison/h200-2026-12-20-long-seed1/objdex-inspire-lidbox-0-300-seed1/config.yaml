hand:
  name: inspire
  source:
    root: ../shared/hands
    dir: inspire
  gains:
    finger:
      kp: 20
      kv: 1
      force: 50
    wrist_rot:
      kp: 80
      kv: 5
      force: 50
    wrist_trans:
      kp: 350
      kv: 12
      force: 50
  retarget:
    scaling: 1.2
    low_pass_alpha: 0.6
  left:
    mjcf: assets/hands/inspire/inspire_left.xml
    urdf: left_xyz_copy.urdf
    add_wrist: false
    wrist_link: base_link
    wrist_trans:
    - L_forearm_tx_link_joint
    - L_forearm_ty_link_joint
    - L_forearm_tz_link_joint
    wrist_rot:
    - L_forearm_roll_link_joint
    - L_forearm_pitch_link_joint
    - L_forearm_yaw_link_joint
    finger_joints:
    - L_TH_J1
    - L_TH_J2
    - L_FF_J1
    - L_MF_J1
    - L_RF_J1
    - L_LF_J1
    mimic:
      L_TH_J3:
      - L_TH_J2
      - 1
      - 0
      L_TH_J4:
      - L_TH_J2
      - 1.13
      - 0
      L_FF_J2:
      - L_FF_J1
      - 1.13
      - 0
      L_MF_J2:
      - L_MF_J1
      - 1.13
      - 0
      L_RF_J2:
      - L_RF_J1
      - 1.08
      - 0
      L_LF_J2:
      - L_LF_J1
      - 1.13
      - 0
    tip_links:
    - L_TH_Tip
    - L_FF_Tip
    - L_MF_Tip
    - L_RF_Tip
    - L_LF_Tip
    keypoint_links:
    - L_TH_Tip
    - L_FF_Tip
    - L_MF_Tip
    - L_RF_Tip
    - L_LF_Tip
    - base_link
    - L_TH_L1
    - L_TH_L2
    - L_TH_L3
    - L_TH_L4
    - L_FF_L1
    - L_FF_L2
    - L_MF_L1
    - L_MF_L2
    - L_RF_L1
    - L_RF_L2
    - L_LF_L1
    - L_LF_L2
    collision_links:
    - base_link
    - L_TH_L1
    - L_TH_L2
    - L_TH_L3
    - L_TH_L4
    - L_FF_L1
    - L_FF_L2
    - L_MF_L1
    - L_MF_L2
    - L_RF_L1
    - L_RF_L2
    - L_LF_L1
    - L_LF_L2
    retarget:
      origin_link: base_link
      target_links:
      - L_TH_Tip
      - L_FF_Tip
      - L_MF_Tip
      - L_RF_Tip
      - L_LF_Tip
      human_idx:
      - 16
      - 17
      - 18
      - 19
      - 20
  right:
    mjcf: assets/hands/inspire/inspire_right.xml
    urdf: right_xyz_copy.urdf
    add_wrist: false
    wrist_link: base_link
    wrist_trans:
    - R_forearm_tx_link_joint
    - R_forearm_ty_link_joint
    - R_forearm_tz_link_joint
    wrist_rot:
    - R_forearm_roll_link_joint
    - R_forearm_pitch_link_joint
    - R_forearm_yaw_link_joint
    finger_joints:
    - R_TH_J1
    - R_TH_J2
    - R_FF_J1
    - R_MF_J1
    - R_RF_J1
    - R_LF_J1
    mimic:
      R_TH_J3:
      - R_TH_J2
      - 1
      - 0
      R_TH_J4:
      - R_TH_J2
      - 1.13
      - 0
      R_FF_J2:
      - R_FF_J1
      - 1.13
      - 0
      R_MF_J2:
      - R_MF_J1
      - 1.13
      - 0
      R_RF_J2:
      - R_RF_J1
      - 1.08
      - 0
      R_LF_J2:
      - R_LF_J1
      - 1.13
      - 0
    tip_links:
    - R_TH_Tip
    - R_FF_Tip
    - R_MF_Tip
    - R_RF_Tip
    - R_LF_Tip
    keypoint_links:
    - R_TH_Tip
    - R_FF_Tip
    - R_MF_Tip
    - R_RF_Tip
    - R_LF_Tip
    - base_link
    - R_TH_L1
    - R_TH_L2
    - R_TH_L3
    - R_TH_L4
    - R_FF_L1
    - R_FF_L2
    - R_MF_L1
    - R_MF_L2
    - R_RF_L1
    - R_RF_L2
    - R_LF_L1
    - R_LF_L2
    collision_links:
    - base_link
    - R_TH_L1
    - R_TH_L2
    - R_TH_L3
    - R_TH_L4
    - R_FF_L1
    - R_FF_L2
    - R_MF_L1
    - R_MF_L2
    - R_RF_L1
    - R_RF_L2
    - R_LF_L1
    - R_LF_L2
    retarget:
      origin_link: base_link
      target_links:
      - R_TH_Tip
      - R_FF_Tip
      - R_MF_Tip
      - R_RF_Tip
      - R_LF_Tip
      human_idx:
      - 16
      - 17
      - 18
      - 19
      - 20
clip:
  name: lidbox-0-300
  obj: lidbox
  start: 0
  end: 300
  subject: s01
  use: u01
method:
  name: objdex
  learn: true
  curriculum:
    type: none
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
  num_envs: 4096
  horizon: 16
  max_iterations: 2000
  max_minutes: 6.03
  eval_every: 20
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
  dir: outputs/runs/default/inspire/lidbox-0-300/objdex/seed1
