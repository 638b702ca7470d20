# Top-level configuration. Every stage (python -m src.<stage>) composes this file; pick options with
# group=option and change values with key=value, e.g. `hand=schunk rl.num_envs=8192 seed=3`.
defaults:
  - hand: allegro
  - clip: lidbox-0-100        # any <obj>-<start>-<end>[-sXX][-uYY] string (served by hydra_plugins)
  - method: ours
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
  root: null          # folder of the source data (see README, "Bring ARCTIC")
  mano_dir: null      # folder with MANO_LEFT.pkl / MANO_RIGHT.pkl, only for ARCTIC raw hands
  playback: demo      # demo: one demo frame per control step (as the reference); realtime: resample to the control rate
  seed: 0             # seed of the synthetic demonstrations

env:                  # the environment shared by every method (methods override parts of it)
  actions:
    mode: hybrid        # hybrid | absolute | residual | kinematic (src/rl/actions.py)
    wrist_trans_scale: 0.1   # m, s_T: wrist translation residual per unit action (paper: 10 cm)
    wrist_rot_scale: 1.0     # rad, s_R: wrist rotation residual per unit action (paper: 1 rad)
    wide_margin: [0.2, 0.5]  # m, rad: wrist limits of absolute/residual = the clip's range +- this (reference)
  rewards:              # paper section 4; weights and betas from the reference implementation
    weights: {task: 1.0, imitation: 0.3, bc: 0.3, contact: 3.0, action: 0.01, force: 0.1}
    task_betas: [10.0, 1.0, 5.0]   # position [1/m], rotation [1/rad], hinge [1/rad]
    imitation_beta: 20.0           # 1/m
    bc_beta: 10.0                  # 1/rad: paper form exp(-b |q - q_ref|)
    contact_beta: 10.0             # 1/m
    contact_dmax: 1.0              # m, distance charged when exactly one of policy/demo is in contact
    force_threshold: 500.0         # N, contact force above this is penalised
  terminations:
    drop_below: 0.30    # m below the support's top: the object fell
    early_task: 0.0     # >0 ends an episode whose running mean task reward falls below it
  observations: {qvel: 0.1, ang_vel: 0.25, lin_vel: 2.0, force: 0.01, clip: 5.0}
  probe_points: 300     # object surface points per part used for fingertip distances
  max_accel: [50.0, 50.0, 50.0, 500.0, 500.0, 500.0, 500.0]  # virtual controller limit per object DoF [m/s^2, rad/s^2]

bench:                # python -m src.sim.bench (num_envs=..., steps=... are short for bench.*)
  num_envs: ${rl.num_envs}
  steps: 200            # control steps timed (after warm-up)
  warmup: 10
  profile: true         # time the parts of an environment step (physics, observation, reward, ...)

run:
  tag: ""             # optional suffix that keeps runs with other settings apart
  dir: ${paths.outputs}/runs/${rl.name}/${hand.name}/${clip.name}/${method.name}/seed${seed}${run.tag}

hydra:
  run:
    dir: .            # stages choose where they write; Hydra itself writes nothing
  sweep:
    dir: ${paths.outputs}/sweeps/${now:%Y-%m-%d_%H-%M-%S}
    subdir: .
  output_subdir: null
  job:
    chdir: false
