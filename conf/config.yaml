# Top-level configuration. Every stage (python -m src.<stage>) composes this file; pick options with
# group=option and change values with key=value, e.g. `hand=schunk rl.num_envs=8192 seed=3`.
defaults:
  - hand: allegro
  - clip: lidbox-0-100        # any <obj>-<start>-<end>[-sXX][-uYY] string (served by hydra_plugins)
  - env: default              # the environment every method shares (conf/env/default.yaml) ...
  - method: ours              # ... then the method, which may set env.* itself (conf/method/*.yaml)
  - sim: auto
  - rl: default
  - eval: default
  - logger: csv
  - override hydra/sweeper: range   # adds seed=0-4 style integer ranges to Hydra's sweep syntax
  - override hydra/job_logging: none
  - _self_

seed: 0
dry_run: false        # compose the config, print the job line, build nothing
device: auto          # torch device for retargeting and learning: auto | cpu | cuda | cuda:<n>

paths:
  outputs: outputs
  cache: ${paths.outputs}/cache          # stage artifacts and generated assets, keyed by provenance

data:
  format: auto        # auto (synthetic objects built in, else needs data.root) | synthetic | arctic_raw | arctic_processed | dexmachina
  root: null          # folder of the source data (see docs/data.md, "Bring ARCTIC")
  mano_dir: null      # folder with MANO_LEFT.pkl / MANO_RIGHT.pkl, only for ARCTIC raw hands
  processed_dir: null # ARCTIC processed seqs (holding sXX/<seq>.npy) when not under data.root
  playback: demo      # demo: one demo frame per control step (as the reference); realtime: resample to the control rate
  seed: 0             # seed of the synthetic demonstrations and of the surface point sampling
  surface_points: 800 # P: dense surface points per object part (evaluation, contacts)
  hinge_margin: 0.1   # rad added on both sides of the demonstrated hinge range for the joint limits (lower >= 0),
                      # where the hinge's range is the clip's (data.object.hinge_limits)
  object:             # physics of the generated object models
    density: 500.0        # kg/m^3 -> part masses and inertias (a hollow household object)
    min_part_mass: 0.005  # kg, floor for tiny parts such as a bottle cap
    friction: 1.0         # sliding friction of the collision hulls
    hinge_damping: 0.1    # N m s / rad (reference: 0.1 on the hinge, whatever its URDF says)
    hinge_armature: 0.001 # kg m^2, steadies a light lid
    masses: source        # source: the source's own part masses and inertias (DexMachina: the decomp URDF's,
                          # e.g. ketchup 0.57 kg; the synthetic objects: ARCTIC-like masses, the lidbox 1.09 kg
                          # as ARCTIC's box), else from density | density: always from density
    hinge_limits: source  # source: the hinge range of the source's URDF (reference) where it has one | clip:
                          # the clip's demonstrated range +- hinge_margin
  coacd:              # convex decomposition of the part meshes (cached by mesh hash in <paths.cache>/coacd)
    threshold: 0.08         # concavity tolerance; lower = more hulls
    max_convex_hull: 12     # hull cap per part: collision cost matters on the GPU
    max_ch_vertex: 48       # vertices per hull (also MuJoCo's maxhullvert)
    preprocess_mode: auto   # remesh only non-manifold input
    preprocess_resolution: 30
    resolution: 1000
    mcts_nodes: 12          # search sizes, small so a part takes seconds on 2 cores
    mcts_iterations: 60
    mcts_max_depth: 2
    seed: 0
    timeout_s: 180          # slower than this: one convex hull instead (with a warning)
  synthetic:          # the built-in demonstrations (lidbox, booklet, clamshell); see docs/data.md
    hand_scale: 1.0       # human hand size (1.0: 18.9 cm long adult hand)
    clearance: 0.0015     # m between finger surfaces and the object when grasping
    pregrasp: 0.04        # m, how far from the object the hands start and retreat to
    lift: [0.08, 0.12]    # m, lift height range (drawn per object with data.seed)
    rotate_deg: [20, 40]  # rotation about the vertical while lifted
    tilt_deg: [5, 12]     # tilt toward the person while lifted
    lid_deg: [60, 85]     # how far the lid is opened

bench:                # python -m src.sim.bench (num_envs=..., steps=... are short for bench.*)
  num_envs: ${rl.num_envs}
  steps: 200            # control steps timed (after warm-up)
  warmup: 10
  profile: true         # time the parts of an environment step (physics, observation, reward, ...)
  epochs: 50            # python -m src.rl.bench: training epochs timed, after warmup_epochs (graphs recorded)
  warmup_epochs: 5

prebuild:             # python -m src.sim.prebuild: a scene's MuJoCo Warp kernels compiled for a GPU, on any machine
  arch: 90              # CUDA compute capability of the card (H100 and H200: 90)
  sm_count: 132         # its multiprocessors (H100 SXM and H200: 132); mujoco_warp sizes some grids by it
  format: cubin         # cubin | ptx: what Warp on the GPU machine loads (cubin when its driver is older
                        # than Warp's bundled toolkit, as on our device machine: driver 13.0, toolkit 13.4)
  cache: null           # kernel cache folder to fill (null: Warp's, ~/.cache/warp or $WARP_CACHE_PATH)
  threads: 2            # kernels compiled at once (NVRTC, one core each)

retarget:             # src/retarget: kinematic retargeting of both hands, then the object-aware replay
  demo: null          # path of a demo artifact to use instead of preparing the clip (custom data, tests)
  device: ${device}   # torch device of the optimisation: auto | cpu | cuda | cuda:<n>
  threads: 1          # torch CPU threads while optimising: its tensors are small, so more threads mostly wait
  iterations: 20      # Levenberg-Marquardt steps at most (accepted or rejected)
  tol: 2.0e-3         # stop when an accepted step lowers the clip's cost by less than this fraction
  damping: 1.0        # initial Marquardt damping (times diag(H)); shrinks x0.3 per accepted step
  huber_delta: 0.02   # m, smooth-L1 beta of both objectives (dex-retargeting's default)
  vector_weight: 1.0  # origin-to-link vectors vs the scaled human wrist-to-joint vectors
  position_weights:   # robot keypoints vs the unscaled human ones; this alone places the wrist translation
    wrist: 0.05       # origin link vs the human wrist joint
    tips: 0.1         # fingertip targets vs the human fingertips (so the fingers reach the object)
    other: 0.0        # other targets (e.g. Schunk's and Ability's proximal links)
  smooth:             # weight of (x[t+1] - x[t])^2 per joint group (rad or m); replaces the reference's warm start
    finger: 4.0e-3
    wrist_rot: 4.0e-3
    wrist_trans: 4.0
  prior:              # weight of (x - start)^2: fixes joints that the targets leave free
    finger: 1.0e-4
    wrist_rot: 0.0
    wrist_trans: 0.0
  finger_init: mid    # start of the fingers: mid (middle of the range, as dex-retargeting) | rest
  wrist_init: mano    # mano: human wrist_quat + palm alignment fitted per clip | palm: human palm frame per frame
  replay:
    steps: 60         # physics steps (1/120 s) with the object pinned at each frame's state
    wrist_gain_scale: 1.0  # the wrist servos' kp and kv times this during the replay: above 1 the wrist stays
                           # where the solve put it while contacts push the fingers out (1: the scene's gains)
    backend: null     # null: sim.backend (warp on a GPU, else cpu)
  tracking: true      # also measure free-space PD tracking of the kinematic trajectory (reported in meta;
                      # always on the C MuJoCo twin: one world stepped frame by frame)

contact:              # src/contact: demonstrated contacts assigned to robot collision links
  gamma: 0.01         # m, an object surface point within this of the human hand surface is in contact
  max_points: 50      # N_c: farthest-point subsample of the contact points per frame and hand

run:
  tag: ""             # optional suffix of your own
  variant: ""         # set from the command's overrides, e.g. -rl.ppo.lr_0.001 (src/rundir.py); a sweep needs no tag
  overrides: []       # the overrides that made run.variant (also in <run dir>/overrides.yaml)
  dir: ${paths.outputs}/runs/${rl.name}/${hand.name}/${clip.name}/${method.name}/seed${seed}${run.tag}${run.variant}

hydra:
  run:
    dir: .            # stages choose where they write; Hydra itself writes nothing
  sweep:
    dir: ${paths.outputs}/sweeps/${now:%Y-%m-%d_%H-%M-%S}
    subdir: .
  output_subdir: null
  job:
    chdir: false
