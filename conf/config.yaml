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
