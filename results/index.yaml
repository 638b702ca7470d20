# The index of the current results: `python -m src.eval.report` reads it and the files it names, and writes
# docs/results.md, a README.md in every folder listed here and the headline table of the top-level README.
# A folder is one batch: runs or benchmark logs made by one command on one machine. Every number on those
# pages comes from the folders' files (eval summaries, training logs, benchmark logs, run configs), none from
# here. `git` is the commit that added a folder (the code that ran is at or before it); `sharing` counts the
# runs that shared the card; `startup` names a file whose "<what>: <seconds> s" line is a one-off build the
# runs' wall times do not hold.

recipes:
  weld: >-
    the method up to git 5260e2b: each object part is held to its demonstrated pose by a MuJoCo weld (the
    virtual object controller), whose strength `ours` decays on a reward-gated curriculum that is also
    paced to end by a fixed share of the budget; training ends episodes early on a low task reward and on
    the object and keypoint errors (`maniptrans` keeps its own schedule)

  reference: >-
    the reference release's recipe (issue 43): a PD force on the object's 7 DoFs in physical units (kp 80,
    kv 5, 50 N limit, gravity uncompensated), the epoch-gated curriculum with per-world gains, dial-back and
    hard stop, the reference's rewards (masked contact), early reset and rl_games-style PPO

solve_marks: [2, 4]
solve_bar: 0.8

headline:              # README's table: throughput on this card and the comparison's cells of this hand
  bench: training-throughput
  card: NVIDIA H100 80GB HBM3
  worlds: 4096
  bench_clip: lidbox-0-100
  grid: reference-seeds
  hand: allegro

folders:
  cpu-2026-12-25-touch:
    card: CPU, 2 cores
    date: '2026-12-25'
    git: 4398e1c
    recipe: reference
    command:
    - python -m src.eval.touch hand=<hand> clip=<ketchup-0-100 | laptop-0-300> data.format=dexmachina data.root=<the development clips> sim=cpu
    - python -m src.eval.touch hand=<hand> clip=lidbox-0-100 sim=cpu
    budget: 'every frame of each clip'
    note: >-
      Today's retargeting (no contact term) in the reference's scene, the six hands on the development clips
      (DexMachina's processed ARCTIC s01 ketchup and laptop, not committed) and the synthetic short clip; the
      object pinned at the demonstration's pose, C MuJoCo. `src/eval/touch.py` was added in the commit after
      the recorded revision, which holds the retargeting that was measured.
  h200-2026-12-25-train-bench:
    card: NVIDIA H200
    date: '2026-12-25'
    git: daeac1f
    recipe: reference
    command:
    - bash ops/device/rlbench.sh   # STEPS="captured sized eager share2 share4 main" EPOCHS=50 SHARE_EPOCHS=20
    - python -m src.rl.bench hand=allegro clip=lidbox-0-100 method=ours sim=warp rl.capture=on bench.epochs=50
    - python -m src.rl.bench hand=allegro clip=lidbox-0-100 method=ours sim=warp rl.capture=on bench.epochs=50 sim.warp.nconmax=16 sim.warp.njmax=256
    - python -m src.rl.bench hand=allegro clip=lidbox-0-100 method=ours sim=warp rl.capture=on bench.epochs=20 seed=<1..k>   # k = 2, then 4 at once
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours sim=warp rl.horizon=32 rl.ppo.minibatches=4 rl.max_minutes=0.8   # at git 9c2d662
    budget: '50 epochs after 5 of warm-up (sharing: 20, before: 46)'
    note: >-
      One H200 session, kernels prebuilt on a CPU, the scene as it was before the reference's collisions,
      joint dynamics and masses became the defaults (git daeac1f: the rollout and the update's minibatch
      steps replayed from CUDA graphs, a fused Adam). `nconmax_16-njmax_256` sizes the contact pool and the
      constraint rows from the use measured here (at most 26 contacts in a world, 4 on average; at most 113
      rows). `before` is the code of git 9c2d662 at the same settings, timed by its log. The eager step of
      this call failed in the benchmark's own update check (fixed afterwards); the lines' `rev` field read
      the device copy's stale git metadata. Two or four runs sharing the card make no more samples per second
      together than one alone (318 k and 314 k against 362 k): one run already keeps the card busy.
  h100-2026-12-25-train-bench:
    card: NVIDIA H100 80GB HBM3
    date: '2026-12-25'
    git: 4cf31c0
    recipe: reference
    command:
    - bash ops/device/rlbench.sh   # STEPS="captured share" EPOCHS=50 SHARE=4 SHARE_EPOCHS=10, then STEPS="eager main" (see the note)
    - python -m src.rl.bench hand=allegro clip=lidbox-0-100 method=ours sim=warp rl.capture=on bench.epochs=50
    - python -m src.rl.bench hand=allegro clip=lidbox-0-100 method=ours sim=warp rl.capture=on bench.epochs=10 seed=<1..4>   # four at once
    - python -m src.rl.bench hand=allegro clip=lidbox-0-100 method=ours sim=warp rl.capture=off bench.epochs=15
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours sim=warp rl.horizon=32 rl.ppo.minibatches=4 rl.max_minutes=0.5   # at git 9c2d662
    budget: '50 epochs after 5 of warm-up (4 sharing: 10, eager: 15, before: 24)'
    note: >-
      One H100 session, kernels prebuilt on a CPU. `trainbench-4096` is the default (the rollout replayed from
      one CUDA graph) at git 4cf31c0, as are the four sharing runs; `eager` ran at aa9001c, before the rollout's
      sample stopped calling torch.normal (whose std check waits for the GPU once a step); `before` is the code
      of git 9c2d662, the last before this work, trained at the same settings and timed by its own log
      (time_iteration_s of epochs 6-29). The lines' `rev` field read the device copy's stale git metadata
      (9c2d662-dirty for all); the revisions above are the code that ran. The last field `graph_vs_eager`
      (3.1e-01) is within what MuJoCo Warp itself gives twice from one state on this card: two eager epochs
      differed by up to 7.3 in an observation (4.6e-05 in the reward after one step), from its atomic
      accumulations.
  bench-cpu-2026-12-20:
    card: CPU, 2 cores
    date: '2026-12-20'
    git: f1a1405
    recipe: weld
    command:
    - python -m src.sim.bench hand=allegro clip=lidbox-0-300 sim=cpu num_envs=16 steps=100
    - python -m src.sim.bench hand=allegro clip=lidbox-0-300 sim=cpu num_envs=64 steps=100
    - python -m src.sim.bench hand=allegro clip=lidbox-0-300 sim=cpu num_envs=64 steps=100 env.terminations.early_task=0
      env.terminations.max_keypoint_error=0 env.terminations.max_object_error=0
    budget: '100 control steps after 10 of warm-up'
    note: Allegro, the long clip's lidbox, two runs of each on a 2-core CPU, whose speed varies by about a fifth
      from run to run. The limits-off runs turn the early endings off.
  bench-h100-2026-12-14:
    card: NVIDIA H100 80GB HBM3
    date: '2026-12-14'
    git: bddef98
    recipe: weld
    command:
    - python -m src.sim.bench hand=allegro clip=lidbox-0-300 sim=warp num_envs=8192 steps=100
    - python -m src.sim.bench hand=allegro clip=lidbox-0-300 sim=warp num_envs=16384 steps=100
    - python -m src.retarget.bench dex=false retarget.device=cuda sim=warp
    budget: '100 control steps after 10 of warm-up'
    note: Allegro, the long clip's lidbox, with code from before the episode limits on object and keypoint errors
      and before fingertip distances became one matrix product per part. `retarget-gpu.txt` times retargeting and
      replay on the card (docs/retarget.md).
  bench-h200-2026-12-20:
    card: NVIDIA H200
    date: '2026-12-20'
    git: ed29f3d
    recipe: weld
    command:
    - python -m src.sim.bench hand=allegro clip=lidbox-0-300 sim=warp num_envs=8192 steps=100
    - python -m src.sim.bench hand=allegro clip=lidbox-0-300 sim=warp num_envs=16384 steps=100
    budget: '100 control steps after 10 of warm-up'
    note: Allegro, the long clip's lidbox. The kernels were compiled beforehand and loaded.
  comparison/cpu-2026-12-14-hands:
    card: CPU, 2 cores
    date: '2026-12-14'
    git: 7f98d19
    recipe: weld
    command:
    - python -m src.rl.train -m hand=inspire,schunk clip=lidbox-0-100,lidbox-0-300 method=kinematic seed=0
    note: The `kinematic` replays of Schunk and Inspire (no training), on the CPU's C MuJoCo twin.
  comparison/cpu-2026-12-14-inspire-maniptrans:
    card: CPU, 2 cores
    date: '2026-12-14'
    git: fa5ce57
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-100 method=maniptrans seed=0 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    - python -m src.eval.evaluate outputs/runs/default/inspire/lidbox-0-100/maniptrans/seed0 eval.checkpoint=last
    note: 'One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it. The comparison counts this run''s last checkpoint: its best was picked by the rule of that
      day, under the ManipTrans schedule''s raised friction, and that evaluation is in git history (5260e2b) only;
      best checkpoints now wait for the schedule to settle.'
  comparison/cpu-2026-12-14-schunk-maniptrans:
    card: CPU, 2 cores
    date: '2026-12-14'
    git: a115045
    recipe: weld
    command:
    - python -m src.rl.train hand=schunk clip=lidbox-0-100 method=maniptrans seed=0 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    - python -m src.rl.train hand=schunk clip=lidbox-0-300 method=maniptrans seed=0 sim=cpu rl.num_envs=64 rl.max_minutes=50
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-15-inspire-ours:
    card: CPU, 2 cores
    date: '2026-12-15'
    git: 48f3f3d
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-100 method=ours seed=0 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-15-inspire-taskaux:
    card: CPU, 2 cores
    date: '2026-12-15'
    git: 9f8e849
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-100 method=task_aux seed=0 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-15-schunk-objdex:
    card: CPU, 2 cores
    date: '2026-12-15'
    git: f269ee9
    recipe: weld
    command:
    - python -m src.rl.train hand=schunk clip=lidbox-0-100 method=objdex seed=0 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-15-schunk-ours:
    card: CPU, 2 cores
    date: '2026-12-15'
    git: 455d4c0
    recipe: weld
    command:
    - python -m src.rl.train hand=schunk clip=lidbox-0-100 method=ours seed=0 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-15-schunk-taskaux:
    card: CPU, 2 cores
    date: '2026-12-15'
    git: d69d7dc
    recipe: weld
    command:
    - python -m src.rl.train hand=schunk clip=lidbox-0-100 method=task_aux seed=0 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-17-inspire-objdex:
    card: CPU, 2 cores
    date: '2026-12-17'
    git: 422a07f
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-100 method=objdex seed=0 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-17-schunk-maniptrans-seed1:
    card: CPU, 2 cores
    date: '2026-12-17'
    git: ef6b188
    recipe: weld
    command:
    - python -m src.rl.train hand=schunk clip=lidbox-0-100 method=maniptrans seed=1 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-17-schunk-objdex-seed1:
    card: CPU, 2 cores
    date: '2026-12-17'
    git: c3e69af
    recipe: weld
    command:
    - python -m src.rl.train hand=schunk clip=lidbox-0-100 method=objdex seed=1 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-17-schunk-objdex-seed2:
    card: CPU, 2 cores
    date: '2026-12-17'
    git: 9365bc7
    recipe: weld
    command:
    - python -m src.rl.train hand=schunk clip=lidbox-0-100 method=objdex seed=2 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-17-schunk-ours-seed1:
    card: CPU, 2 cores
    date: '2026-12-17'
    git: 77662dc
    recipe: weld
    command:
    - python -m src.rl.train hand=schunk clip=lidbox-0-100 method=ours seed=1 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-17-schunk-ours-seed2:
    card: CPU, 2 cores
    date: '2026-12-17'
    git: 9a3dae1
    recipe: weld
    command:
    - python -m src.rl.train hand=schunk clip=lidbox-0-100 method=ours seed=2 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-17-schunk-taskaux-seed1:
    card: CPU, 2 cores
    date: '2026-12-17'
    git: b816f93
    recipe: weld
    command:
    - python -m src.rl.train hand=schunk clip=lidbox-0-100 method=task_aux seed=1 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-17-schunk-taskaux-seed2:
    card: CPU, 2 cores
    date: '2026-12-17'
    git: 9057e8b
    recipe: weld
    command:
    - python -m src.rl.train hand=schunk clip=lidbox-0-100 method=task_aux seed=2 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-18-inspire-maniptrans-seed1:
    card: CPU, 2 cores
    date: '2026-12-18'
    git: c315a38
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-100 method=maniptrans seed=1 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-18-inspire-maniptrans-seed2:
    card: CPU, 2 cores
    date: '2026-12-18'
    git: d1c03b8
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-100 method=maniptrans seed=2 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-18-inspire-objdex-seed1:
    card: CPU, 2 cores
    date: '2026-12-18'
    git: '0647056'
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-100 method=objdex seed=1 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-18-inspire-objdex-seed2:
    card: CPU, 2 cores
    date: '2026-12-18'
    git: 5b5229e
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-100 method=objdex seed=2 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-18-inspire-ours-seed1:
    card: CPU, 2 cores
    date: '2026-12-18'
    git: a422649
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-100 method=ours seed=1 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-18-inspire-ours-seed2:
    card: CPU, 2 cores
    date: '2026-12-18'
    git: 38243f1
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-100 method=ours seed=2 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-18-inspire-taskaux-seed1:
    card: CPU, 2 cores
    date: '2026-12-18'
    git: 812888d
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-100 method=task_aux seed=1 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-18-inspire-taskaux-seed2:
    card: CPU, 2 cores
    date: '2026-12-18'
    git: 14698af
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-100 method=task_aux seed=2 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-18-schunk-maniptrans-long-seed1:
    card: CPU, 2 cores
    date: '2026-12-18'
    git: be72c76
    recipe: weld
    command:
    - python -m src.rl.train hand=schunk clip=lidbox-0-300 method=maniptrans seed=1 sim=cpu rl.num_envs=64 rl.max_minutes=50
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-18-schunk-maniptrans-seed2:
    card: CPU, 2 cores
    date: '2026-12-18'
    git: 5d2de5d
    recipe: weld
    command:
    - python -m src.rl.train hand=schunk clip=lidbox-0-100 method=maniptrans seed=2 sim=cpu rl.num_envs=64 rl.max_minutes=60
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/cpu-2026-12-19-schunk-maniptrans-long-seed2:
    card: CPU, 2 cores
    date: '2026-12-19'
    git: 06798dd
    recipe: weld
    command:
    - python -m src.rl.train hand=schunk clip=lidbox-0-300 method=maniptrans seed=2 sim=cpu rl.num_envs=64 rl.max_minutes=50
      rl.max_iterations=100000 rl.eval_every=100
    note: One run at a time on a 2-core CPU with the C MuJoCo twin (`mujoco.rollout`), because no GPU machine was
      available for it.
  comparison/h100-2026-12-14-defaults:
    card: NVIDIA H100 80GB HBM3
    date: '2026-12-14'
    git: 89c63ac
    recipe: weld
    command:
    - python -m src.rl.train -m hydra/launcher=joblib hydra.launcher.n_jobs=6 hand=allegro clip=lidbox-0-100,lidbox-0-300
      method=ours,task_aux,objdex seed=0 sim=warp rl.num_envs=4096 rl.max_minutes=4.93 rl.eval_every=20
    sharing: 6
    startup: solve.txt
    note: Six runs side by side on a fresh machine, after it built the kernels (`solve.txt`, counted into the minutes).
  comparison/h100-2026-12-14-maniptrans-kinematic:
    card: NVIDIA H100 80GB HBM3
    date: '2026-12-14'
    git: bddef98
    recipe: weld
    command:
    - python -m src.rl.train -m hydra/launcher=joblib hydra.launcher.n_jobs=4 hand=allegro clip=lidbox-0-100,lidbox-0-300
      method=maniptrans,kinematic seed=0 sim=warp rl.num_envs=4096 rl.max_minutes=2.5 rl.eval_every=10
    sharing: 4
    note: The `maniptrans` and `kinematic` runs of the first H100 call with welds, before training ended episodes
      on the object and keypoint errors, which neither uses (`maniptrans` keeps its own schedule, `kinematic` learns
      nothing). The two learners shared the card with the two replays; the call's other runs used earlier defaults
      and are in git history.
  comparison/h100-2026-12-15-inspire-maniptrans-long:
    card: NVIDIA H100 80GB HBM3
    date: '2026-12-15'
    git: fc8848e
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-300 method=maniptrans seed=0 sim=warp rl.num_envs=4096 rl.max_minutes=3.07
      rl.eval_every=20
    note: Alone on the card, on the machine of the six-run call of the same day.
  comparison/h100-2026-12-15-long:
    card: NVIDIA H100 80GB HBM3
    date: '2026-12-15'
    git: fc8848e
    recipe: weld
    command:
    - python -m src.rl.train -m hydra/launcher=joblib hydra.launcher.n_jobs=6 hand=inspire,schunk clip=lidbox-0-300
      method=ours,task_aux,objdex seed=0 sim=warp rl.num_envs=4096 rl.max_minutes=6.03 rl.eval_every=20
    sharing: 6
    note: Six runs side by side; the kernels were compiled beforehand on a CPU (`python -m src.sim.prebuild`) and
      loaded.
  comparison/h200-2026-12-20-allegro-long-seeds:
    card: NVIDIA H200
    date: '2026-12-20'
    git: 056efa7
    recipe: weld
    command:
    - python -m src.rl.train -m hydra/launcher=joblib hydra.launcher.n_jobs=6 hand=allegro clip=lidbox-0-300 method=ours,task_aux,objdex
      seed=1,2 sim=warp rl.num_envs=4096 rl.max_minutes=4.93 rl.eval_every=20
    sharing: 6
  comparison/h200-2026-12-20-allegro-maniptrans-seeds:
    card: NVIDIA H200
    date: '2026-12-20'
    git: 056efa7
    recipe: weld
    command:
    - python -m src.rl.train -m hydra/launcher=joblib hydra.launcher.n_jobs=4 hand=allegro clip=lidbox-0-100,lidbox-0-300
      method=maniptrans seed=1,2 sim=warp rl.num_envs=4096 rl.max_minutes=2.5 rl.eval_every=10
    sharing: 4
    note: Four `maniptrans` runs side by side, where seed 0 shared its card with two replays that train nothing,
      so these made fewer iterations in the same minutes.
  comparison/h200-2026-12-20-allegro-short-seeds:
    card: NVIDIA H200
    date: '2026-12-20'
    git: 056efa7
    recipe: weld
    command:
    - python -m src.rl.train -m hydra/launcher=joblib hydra.launcher.n_jobs=6 hand=allegro clip=lidbox-0-100 method=ours,task_aux,objdex
      seed=1,2 sim=warp rl.num_envs=4096 rl.max_minutes=4.93 rl.eval_every=20
    sharing: 6
  comparison/h200-2026-12-20-inspire-maniptrans-long-seed1:
    card: NVIDIA H200
    date: '2026-12-20'
    git: 056efa7
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-300 method=maniptrans seed=1 sim=warp rl.num_envs=4096 rl.max_minutes=3.07
      rl.eval_every=20
  comparison/h200-2026-12-20-inspire-maniptrans-long-seed2:
    card: NVIDIA H200
    date: '2026-12-20'
    git: ed29f3d
    recipe: weld
    command:
    - python -m src.rl.train hand=inspire clip=lidbox-0-300 method=maniptrans seed=2 sim=warp rl.num_envs=4096 rl.max_minutes=3.07
      rl.eval_every=20
  comparison/h200-2026-12-20-long-seed1:
    card: NVIDIA H200
    date: '2026-12-20'
    git: 056efa7
    recipe: weld
    command:
    - python -m src.rl.train -m hydra/launcher=joblib hydra.launcher.n_jobs=6 hand=inspire,schunk clip=lidbox-0-300
      method=ours,task_aux,objdex seed=1 sim=warp rl.num_envs=4096 rl.max_minutes=6.03 rl.eval_every=20
    sharing: 6
  comparison/h200-2026-12-20-long-seed2:
    card: NVIDIA H200
    date: '2026-12-20'
    git: ed29f3d
    recipe: weld
    command:
    - python -m src.rl.train -m hydra/launcher=joblib hydra.launcher.n_jobs=6 hand=inspire,schunk clip=lidbox-0-300
      method=ours,task_aux,objdex seed=2 sim=warp rl.num_envs=4096 rl.max_minutes=6.03 rl.eval_every=20
    sharing: 6
  h100-2026-12-14-terms:
    card: NVIDIA H100 80GB HBM3
    date: '2026-12-14'
    git: 564a3b3
    recipe: weld
    command:
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours seed=0 sim=warp rl.num_envs=4096 rl.max_minutes=3.88
      rl.eval_every=20 env.terminations.early_task=0.5 env.terminations.max_object_error=0.05 env.terminations.max_keypoint_error=0.08
      method.curriculum.pace=true run.tag=-early_task_0.5_max_object_error_0.05_max_keypoint_error_0.08_pace_true
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours seed=0 sim=warp rl.num_envs=4096 rl.max_minutes=3.88
      rl.eval_every=20 env.terminations.early_task=0.5 env.terminations.max_object_error=0 env.terminations.max_keypoint_error=0
      method.curriculum.pace=true run.tag=-early_task_0.5_pace_true
    sharing: 2
    startup: solve.txt
    note: Two variants side by side on a fresh machine, after it built the kernels (`solve.txt`, counted into the
      minutes); start both commands together.
  h100-2026-12-22-reference:
    card: NVIDIA H100 80GB HBM3
    date: '2026-12-22'
    git: e322fde
    recipe: reference
    command:
    - python -m src.rl.train hand=allegro clip=lidbox-0-300 method=ours seed=0 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    - python -m src.rl.train hand=allegro clip=lidbox-0-300 method=task_aux seed=0 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=objdex seed=0 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=task_aux seed=0 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    budget: 'rl.max_epochs=1000 of 4096 worlds x 16 steps (65.5 M samples) per run, all finished'
    sharing: 4
    note: Kernels compiled beforehand on a CPU and loaded. Trained over three device calls with `ops/device/train.sh`
      (each call resuming from last.pt on the same warm machine); three runs shared the card for epochs 0-374,
      and four (the short clip's task_aux joining at epoch 374 of the others) from then on. The curriculum's
      counts are the reference's scaled to 1000 epochs (wait 20, gap 8, dial-back 100, gains 0 from epoch 800).
  h100-2026-12-22-reference-2:
    card: NVIDIA H100 80GB HBM3
    date: '2026-12-22'
    git: 72f78b6
    recipe: reference
    command:
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours seed=0 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours seed=1 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours seed=2 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    - python -m src.rl.train hand=allegro clip=lidbox-0-300 method=objdex seed=0 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    budget: 'rl.max_epochs=1000 of 4096 worlds x 16 steps (65.5 M samples) per run, all finished'
    sharing: 4
    note: Kernels compiled beforehand on a CPU and loaded. The four runs shared the card from the first epoch to the
      last over three device calls with `ops/device/train.sh` (each call resuming from last.pt on the same warm
      machine); training loop 1427-1442 s per run, about 182 k samples/s on the card in all. The curriculum's
      counts are the reference's scaled to 1000 epochs (wait 20, gap 8, dial-back 100, gains 0 from epoch 800).
  h100-2026-12-23-reference-3:
    card: NVIDIA H100 80GB HBM3
    date: '2026-12-23'
    git: 9f9ebd2
    recipe: reference
    command:
    - python -m src.rl.train hand=allegro clip=lidbox-0-300 method=ours seed=1 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    - python -m src.rl.train hand=allegro clip=lidbox-0-300 method=task_aux seed=1 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=task_aux seed=1 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    budget: 'rl.max_epochs=1000 of 4096 worlds x 16 steps (65.5 M samples) per run, all finished'
    sharing: 3
    note: Kernels compiled beforehand on a CPU and loaded. The three runs shared the card from the first epoch to the
      last over three device calls with `ops/device/train.sh` (each call resuming from last.pt on the same warm
      machine); training loop 1109-1129 s per run, about 174 k samples/s on the card in all. The curriculum's
      counts are the reference's scaled to 1000 epochs (wait 20, gap 8, dial-back 100, gains 0 from epoch 800).
  h200-2026-12-24-reference-4:
    card: NVIDIA H200
    date: '2026-12-24'
    git: 3fb5a0d
    recipe: reference
    command:
    - python -m src.rl.train hand=allegro clip=lidbox-0-300 method=ours seed=2 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    - python -m src.rl.train hand=allegro clip=lidbox-0-300 method=task_aux seed=2 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=objdex seed=1 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=task_aux seed=2 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    budget: 'rl.max_epochs=1000 of 4096 worlds x 16 steps (65.5 M samples) per run, all finished'
    sharing: 4
    note: Kernels compiled beforehand on a CPU and loaded. Trained with `ops/device/train.sh` over several device
      calls and sessions, each call stopped by `rl.max_minutes` and resumed from last.pt on a fresh machine (fresh
      episodes, the same weights, optimiser and curriculum state). The long clip's two runs shared the card two at a
      time for epochs 1-939 (four calls, 2026-12-23 and 24), then four at a time with the short clip's two, which
      went on three at a time from epochs 609-613 on a second machine; training loop 819-854 s per run. The
      curriculum's counts are the reference's scaled to 1000 epochs (wait 20, gap 8, dial-back 100, gains 0 from
      epoch 800).
  h200-2026-12-24-reference-5:
    card: NVIDIA H200
    date: '2026-12-24'
    git: 0e8c577
    recipe: reference
    command:
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=objdex seed=2 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    - python -m src.rl.train hand=allegro clip=lidbox-0-300 method=objdex seed=1 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    - python -m src.rl.train hand=allegro clip=lidbox-0-300 method=objdex seed=2 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500
    budget: 'rl.max_epochs=1000 of 4096 worlds x 16 steps (65.5 M samples) per run, all finished'
    sharing: 3
    note: Kernels compiled beforehand on a CPU and loaded. Trained with `ops/device/train.sh` over several device
      calls, each stopped by `rl.max_minutes` and resumed from last.pt (fresh episodes, the same weights, optimiser
      and curriculum state). The short clip's seed 2 trained epochs 1-356 three at a time on another H200 on
      2026-12-24 (beside `h200-2026-12-24-reference-4`'s short-clip runs) and epochs 357-1000 two at a time with
      the long clip's seed 1, which went on alone to epoch 699 and then two at a time with seed 2 to its end; seed
      2 trained its last 61 epochs alone. About 90 k samples/s per run while two shared the card (160-180 k on the
      card in all); training loop 540-836 s per run. The curriculum's counts are the reference's scaled to 1000
      epochs.
  cpu-2026-12-22-reference-kinematic:
    card: CPU, 2 cores
    date: '2026-12-22'
    git: 72f78b6
    recipe: reference
    command:
    - python -m src.rl.train -m hand=allegro clip=lidbox-0-100,lidbox-0-300 method=kinematic seed=0
    note: The `kinematic` replay of the retargeted joints (no training) under today's defaults, on the CPU's C
      MuJoCo twin; 22 s for both clips.
  h200-2026-12-22-reference:
    card: NVIDIA H200
    date: '2026-12-22'
    git: a736aef
    recipe: reference
    command:
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours seed=0 sim=warp rl.num_envs=4096 rl.max_epochs=1000
      rl.eval_every=500 rl.max_minutes=4.1
    budget: 'rl.max_epochs=1000 of 4096 worlds x 16 steps; stopped by rl.max_minutes=4.1 at epoch 651 (42.7 M samples)'
    note: Alone on the card, kernels compiled beforehand on a CPU and loaded. The curriculum's counts are the
      reference's scaled to 1000 epochs (wait 20, gap 8, dial-back 100, gains 0 from epoch 800). The device
      session's time ran out at epoch 651, with kp at 4.65 after 27 decays; the evaluated checkpoint is the
      last policy, scored with the controller off.
  h200-2026-12-20-ours-alone:
    card: NVIDIA H200
    date: '2026-12-20'
    git: ed29f3d
    recipe: weld
    command:
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours seed=0 sim=warp rl.num_envs=8192 rl.max_minutes=6.4
      rl.eval_every=20
    note: Alone on the card, kernels compiled beforehand on a CPU and loaded. It ran with 8192 worlds, the GPU default
      until the tuning runs.
  h200-2026-12-20-ours-sharing4:
    card: NVIDIA H200
    date: '2026-12-20'
    git: ed29f3d
    recipe: weld
    command:
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours seed=0 sim=warp rl.num_envs=2048 rl.max_minutes=4.93
      rl.eval_every=20 run.tag=-num_envs_2048
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours seed=0 sim=warp rl.num_envs=4096 rl.max_minutes=4.93
      rl.eval_every=20 run.tag=-num_envs_4096
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours seed=0 sim=warp rl.num_envs=4096 rl.max_minutes=4.93
      rl.eval_every=20 method.curriculum.hard_stop=0.5 run.tag=-num_envs_4096_hard_stop_0.5
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours seed=0 sim=warp rl.num_envs=8192 rl.max_minutes=4.93
      rl.eval_every=20 run.tag=-num_envs_8192
    sharing: 4
    note: Four variants side by side on one card; start the four commands together.
  h200-2026-12-21-tuning:
    card: NVIDIA H200
    date: '2026-12-21'
    git: 29d3773
    recipe: weld
    command:
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours seed=0 sim=warp rl.num_envs=8192 rl.max_minutes=6.4
      rl.eval_every=10 rl.horizon=32 run.tag=-horizon_32
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours seed=0 sim=warp rl.num_envs=8192 rl.max_minutes=6.4
      rl.eval_every=20 rl.ppo.minibatches=2 run.tag=-minibatches_2
    - python -m src.rl.train hand=allegro clip=lidbox-0-100 method=ours seed=0 sim=warp rl.num_envs=16384 rl.max_minutes=6.4
      rl.eval_every=10 run.tag=-num_envs_16384
    note: Three calls on one machine, each run alone on the card; the 16384-world and horizon-32 runs evaluate every
      10 iterations, so every run evaluates after as many samples as the 8192-world baseline (`h200-2026-12-20-ours-alone`)
      every 20.

tables:
  - id: touch
    title: Where the retargeted hands touch
    kind: touch
    question: >-
      Does the retargeted motion touch the object where the demonstration does, before and after the
      object-aware replay, with the object pinned?
    prose: >-
      `python -m src.eval.touch`, per frame with the object at the demonstration's pose: the demonstration's
      contact slots a frame ((hand, part, link) pairs of the contacts artifact), those whose link is within
      2 mm of the part, the median signed slot gap (negative: inside), the shares of slots within -5..+2 mm
      and beyond 10 mm, and the p95 of how deep links are inside the object where they are. The bars of a
      retargeting that grasps where the human grasped: median gap <= 2 mm, >= 60 % within -5..+2 mm, <= 10 %
      beyond 10 mm, penetration p95 <= 10 mm; today's retargeting meets none of them on the real clips.
    files:
      - cpu-2026-12-25-touch/touch-ability-ketchup-0-100.json
      - cpu-2026-12-25-touch/touch-ability-laptop-0-300.json
      - cpu-2026-12-25-touch/touch-ability-lidbox-0-100.json
      - cpu-2026-12-25-touch/touch-allegro-ketchup-0-100.json
      - cpu-2026-12-25-touch/touch-allegro-laptop-0-300.json
      - cpu-2026-12-25-touch/touch-allegro-lidbox-0-100.json
      - cpu-2026-12-25-touch/touch-dexrobot-ketchup-0-100.json
      - cpu-2026-12-25-touch/touch-dexrobot-laptop-0-300.json
      - cpu-2026-12-25-touch/touch-dexrobot-lidbox-0-100.json
      - cpu-2026-12-25-touch/touch-inspire-ketchup-0-100.json
      - cpu-2026-12-25-touch/touch-inspire-laptop-0-300.json
      - cpu-2026-12-25-touch/touch-inspire-lidbox-0-100.json
      - cpu-2026-12-25-touch/touch-schunk-ketchup-0-100.json
      - cpu-2026-12-25-touch/touch-schunk-laptop-0-300.json
      - cpu-2026-12-25-touch/touch-schunk-lidbox-0-100.json
      - cpu-2026-12-25-touch/touch-xhand-ketchup-0-100.json
      - cpu-2026-12-25-touch/touch-xhand-laptop-0-300.json
      - cpu-2026-12-25-touch/touch-xhand-lidbox-0-100.json

  - id: training-throughput
    title: Training throughput
    kind: train_bench
    question: >-
      How many samples per second does training take on one card at the reference's epoch (4096 worlds x 32
      steps, 4 minibatches, 5 mini-epochs), how close is that to the physics alone, and where does an epoch go?
    prose: >-
      Allegro, `ours` on the short clip's lidbox, `python -m src.rl.bench`: 50 real training epochs timed end
      to end, then the physics alone and the policy alone on the same state. An epoch's parts: physics (the
      physics-only time of its 32 control steps, 2 substeps each), env (the rest of the collection), policy,
      update (GAE and 20 minibatch steps), bookkeeping; the ratio is end to end over physics-only. `before`
      is the code before this benchmark existed, trained at the same settings; `k sharing` are k runs at
      once on the card. The H100 rows ran the rollout's graph with an eager update (git 4cf31c0), the H200
      rows the update's graphs too (daeac1f): the cards differ in the code as well. The reference's full run
      (655 M samples) takes 655 M / (samples/s).
    files:
      - h200-2026-12-25-train-bench/trainbench-4096.txt
      - h200-2026-12-25-train-bench/trainbench-4096-nconmax_16-njmax_256.txt
      - h200-2026-12-25-train-bench/trainbench-4096-before.txt
      - h200-2026-12-25-train-bench/trainbench-4096-2-sharing-run1.txt
      - h200-2026-12-25-train-bench/trainbench-4096-2-sharing-run2.txt
      - h200-2026-12-25-train-bench/trainbench-4096-4-sharing-run1.txt
      - h200-2026-12-25-train-bench/trainbench-4096-4-sharing-run2.txt
      - h200-2026-12-25-train-bench/trainbench-4096-4-sharing-run3.txt
      - h200-2026-12-25-train-bench/trainbench-4096-4-sharing-run4.txt
      - h100-2026-12-25-train-bench/trainbench-4096.txt
      - h100-2026-12-25-train-bench/trainbench-4096-eager.txt
      - h100-2026-12-25-train-bench/trainbench-4096-before.txt
      - h100-2026-12-25-train-bench/trainbench-4096-4-sharing-run1.txt
      - h100-2026-12-25-train-bench/trainbench-4096-4-sharing-run2.txt
      - h100-2026-12-25-train-bench/trainbench-4096-4-sharing-run3.txt
      - h100-2026-12-25-train-bench/trainbench-4096-4-sharing-run4.txt

  - id: throughput
    title: Environment throughput of the former recipe
    kind: bench
    question: How many environment steps per second does one machine simulate, two Allegro hands and the long clip's box?
    prose: >-
      An environment step is a whole control step under random actions: actions, the virtual controller, physics
      (2 substeps of 1/120 s), rewards, terminations, resets and observations; physics alone is timed with
      constant controls, counting substeps. The H100 and H200 rows ran different code on different days and
      machines, so they do not rank the two cards.
    files:
      - bench-h200-2026-12-20/bench-8192.txt
      - bench-h200-2026-12-20/bench-16384.txt
      - bench-h100-2026-12-14/bench-8192.txt
      - bench-h100-2026-12-14/bench-16384.txt
      - bench-cpu-2026-12-20/bench-16-run1.txt
      - bench-cpu-2026-12-20/bench-16-run2.txt
      - bench-cpu-2026-12-20/bench-64-run1.txt
      - bench-cpu-2026-12-20/bench-64-run2.txt

  - id: reference-seeds
    title: The reference's recipe, methods x clips over seeds
    kind: grid
    question: >-
      Do `ours`, `task_aux` and `objdex` as the reference release trains them lift the box and follow the clip, at
      one budget for every run (1000 epochs of 4096 worlds x 16 steps, 65.5 M samples), and does `ours` beat the
      baselines most on the long clip?
    prose: >-
      Allegro; every run trained 1000 epochs of 4096 worlds x 16 steps (65.5 M samples), three or four runs
      sharing an H100 (training loop 17-24 minutes a run, about 174-200 k samples/s on the card in all) or two to
      four sharing an H200 (9-14 minutes a run, 158-195 k samples/s on the card in all), with the
      curriculum's counts scaled to 1000 epochs (wait 20, gap 8, dial-back 100, gains 0 from epoch 800). A cell is
      the mean over seeds of each run's best checkpoint (20 deterministic episodes); n says how many seeds a cell
      has. The `kinematic` column is the replay of the retargeted joints under today's defaults, on a CPU.
      `ours` lifts the short clip's box in two seeds of three (0.777 and 0.742) and stays at the floor in the
      third (0.350 for its best checkpoint, 0.397 for its last); no seed reaches 0.8. What separates the seeds is
      when the contact gate opens (mean weighted contact reward of the last 30 reset events >= 0.01): at epoch 427
      in seed 0 and 504 in seed 2, after which the gains fell every 8 epochs to kp 0.6 and 2.0 by the hard stop;
      in seed 1 it rose from 0.0001 to 0.0087 by epoch 791 and had not passed when the hard stop set the gains to
      0 at epoch 800, so the box fell and the episodes ended by the early reset at 88 steps, as the baselines' do.
      When the gate opens is learned, not set by the scaled counts; the reference's 5000 epochs leave 4000 before
      the hard stop where these leave 800. On the long clip `ours` leaves the floor in two seeds of three (seed 1:
      0.293 and seed 2: 0.336, the box following the demonstration for 146-149 and 165 of the clip's 299 steps;
      seed 0: 0.130), so its mean, 0.253, is 0.118 above `task_aux`'s 0.135, the 0.1 the paper's ordering asks
      for; in both learning seeds the contact gate opened (epochs 311 and 455), but the length gate (the mean
      episode length of the last 30 reset events at least 297 steps) held most decays back, so kp was still 31
      and 42.5 after 9 and 6 decays when the hard stop came (seed 2 from epoch 601 to 799: a median 266 steps,
      37 % of the episodes ending early under kp 42.5). `task_aux` and `objdex` stay at the floor on both clips in
      all three seeds; the run-by-run table says why.
    folders: [h100-2026-12-22-reference, h100-2026-12-22-reference-2, h100-2026-12-23-reference-3,
      h200-2026-12-24-reference-4, h200-2026-12-24-reference-5, cpu-2026-12-22-reference-kinematic]

  - id: reference
    title: The reference's recipe, run by run
    kind: runs
    question: >-
      Do `ours`, `task_aux` and `objdex` as the reference release trains them (PD controller, gated curriculum,
      reference rewards, early reset and PPO) lift the box and follow the clip, at 1000 epochs of 4096 worlds?
    prose: >-
      Allegro; the H100 and H200 runs at 1000 epochs are those of the seeds table above, each with its own row. The short clip's `ours`
      of an earlier stop ran alone on an H200 and was stopped by the wall-clock cap at epoch 651 when the device
      time ran out, with kp at 4.65 after 27 decays: with the controller off its last policy scored 0.837;
      seed 0 run again at the full budget, through the hard stop at epoch 800, scores 0.777. `task_aux` and `objdex`
      never lift the box: their episodes end by the early reset at 81-91 of the clip's steps on both clips from
      epoch 100 on (task reward 0.56-0.61 a step, under the 0.6 a step the early reset asks), with the box near
      where it starts (6-7 cm from the demonstration); the kinematic replay of the retargeted joints with no
      controller gets no further (its running task reward falls under 0.6 at about step 82 of the short clip;
      `python -m src.eval.terms method=task_aux`, on a CPU); seed 1 of `task_aux` (three runs sharing the card)
      ends the same way on both clips. The long clip's `ours` in seed 0 held the box with the
      controller at kp 80 for 800 epochs with no decay: its episodes reached the clip's end (298 of 299 steps) and
      its task reward rose from 0.64 to 0.80, but the contact gate never passed (0.0002-0.002 against 0.01, not
      rising); at epoch 800 the hard stop set the gains to 0, the box fell and the episodes ended early again (86
      steps). In seed 1 its contact gate passed at epoch 311 (0.010, then up to 0.027 by epoch 700), but with 3-7 %
      of its episodes still ending early the mean episode length of the last 30 reset events sat at 285-296
      steps, under the 297 the length gate asks, so only 9 decays came (kp 31 at the hard stop); after the hard
      stop its episodes ended by the early reset at about 115 steps, the box following the demonstration for
      146-149 steps in evaluation (0.293). Seed 2 (on an H200) went the same way: contact gate open at epoch
      455, 6 decays by epoch 585 (kp 42.5), none after; at the hard stop every episode ended early, at 24 steps,
      then at 127 by epoch 1000, and in evaluation the box followed the demonstration for 165 steps (0.336).
      `task_aux` seed 2 and `objdex` seed 1 (H200) end by the early reset at 88-90 steps as the others do, and so
      do `objdex`'s long-clip seeds 1 and 2 (89-92 steps). Its short-clip seed 2 learned, from epoch 450-500 on,
      to keep its episodes going to 97-98 of the clip's 100 steps (episode task reward 0.60-0.63 a step, just over
      the early reset's 0.6; 2-15 % of them ending early) by leaving the box alone: contact reward under 0.0007 a
      step throughout, the box's rotation error 0.03-0.05 rad in the last epochs where seeds 0 and 1, whose hands
      knock it, have 0.15-0.34, so the rotation term keeps the running task reward over 0.6 while the
      demonstration lifts the box away from step 46 on. Its evaluation runs the whole clip at the floor (0.397;
      floor 0.398); `python -m src.eval.terms` on its best checkpoint (C MuJoCo, 4 worlds): 0 of the
      demonstration's 22-26 contact slots shared, its links 73-131 mm from the box over those slots, the box
      12 cm from the demonstration at the clip's end, the running task reward 0.65. The replay under the same
      controller passes every gate on both clips (`python -m src.eval.terms method=ours clip=<clip>`: weighted contact 0.032 a step on the short clip, 0.033 on the long one; task 0.74
      and 0.72), although its links touch the box in only 1.2-1.3 of the 16-22 (hand, part, link) slots the
      demonstration has in contact a step, and over those slots a replayed link is a median 13-15 mm from the box
      (`gap_mm`, the mean over the 4 worlds). The trained policies' BC reward stays at 0.09-0.18 against the replay's 1.0 (finger targets are
      absolute in the hybrid action space, so a zero action is mid-range), in the runs whose gate passed as in
      those whose gate did not: BC does not separate them, contact does (0.013-0.037 a step unweighted at epoch
      1000 in the short clip's seeds 0 and 2 and 0.025 in the long clip's seed 1; never above 0.0017-0.0031 in
      the short clip's seed 1 and the long clip's seed 0).
      Noise is not what keeps BC low: `python -m src.eval.terms <run dir>` (on C MuJoCo, the policies having
      trained on MuJoCo Warp; 4 worlds, the first epoch's kp 80; from the runs' checkpoints, which `results/`
      does not keep) gives the short clip's
      best checkpoints BC 0.13-0.14 for the mean of their actions in seeds 0 and 2, 0.11 in seed 1. The two that
      learned grasp the box their own way, away from the retargeted joints: 2.3 and 4.4 of the demonstration's
      contact slots shared a step (the replay 1.2), a median link-to-box gap of 34 and 11 mm over those slots
      in the first world (the replay 15 mm there); seed 1's (its epoch-801 checkpoint, after 800 epochs under kp
      80) shares 0.5 at 65 mm. The long clip's seed 1 (its best checkpoint, epoch 998) shares 1.3 slots a step
      (the replay 1.3) at a median 54 mm over the 4 worlds (the replay 15 mm), weighted contact 0.026 a step: it
      touches the box as often as the replay, elsewhere. Exploration is still
      broad at this budget: the action noise falls from std 1.0 to 0.59-0.80 in 1000 epochs (from the logged
      entropy), where the reference trains 5000.
    runs:
      - path: h200-2026-12-22-reference/ours-allegro-lidbox-0-100-seed0
        label: ours, short clip (H200, alone, stopped at epoch 651)
      - path: h100-2026-12-22-reference/task_aux-allegro-lidbox-0-100-seed0
        label: task_aux, short clip
      - path: h100-2026-12-22-reference/objdex-allegro-lidbox-0-100-seed0
        label: objdex, short clip
      - path: h100-2026-12-22-reference/ours-allegro-lidbox-0-300-seed0
        label: ours, long clip
      - path: h100-2026-12-22-reference/task_aux-allegro-lidbox-0-300-seed0
        label: task_aux, long clip
      - path: h100-2026-12-22-reference-2/ours-allegro-lidbox-0-100-seed0
        label: ours, short clip, seed 0
      - path: h100-2026-12-22-reference-2/ours-allegro-lidbox-0-100-seed1
        label: ours, short clip, seed 1
      - path: h100-2026-12-22-reference-2/ours-allegro-lidbox-0-100-seed2
        label: ours, short clip, seed 2
      - path: h100-2026-12-22-reference-2/objdex-allegro-lidbox-0-300-seed0
        label: objdex, long clip
      - path: h100-2026-12-23-reference-3/task_aux-allegro-lidbox-0-100-seed1
        label: task_aux, short clip, seed 1
      - path: h100-2026-12-23-reference-3/ours-allegro-lidbox-0-300-seed1
        label: ours, long clip, seed 1
      - path: h100-2026-12-23-reference-3/task_aux-allegro-lidbox-0-300-seed1
        label: task_aux, long clip, seed 1
      - path: h200-2026-12-24-reference-4/ours-allegro-lidbox-0-300-seed2
        label: ours, long clip, seed 2 (H200)
      - path: h200-2026-12-24-reference-4/task_aux-allegro-lidbox-0-300-seed2
        label: task_aux, long clip, seed 2 (H200)
      - path: h200-2026-12-24-reference-4/objdex-allegro-lidbox-0-100-seed1
        label: objdex, short clip, seed 1 (H200)
      - path: h200-2026-12-24-reference-4/task_aux-allegro-lidbox-0-100-seed2
        label: task_aux, short clip, seed 2 (H200)
      - path: h200-2026-12-24-reference-5/objdex-allegro-lidbox-0-100-seed2
        label: objdex, short clip, seed 2 (H200)
      - path: h200-2026-12-24-reference-5/objdex-allegro-lidbox-0-300-seed1
        label: objdex, long clip, seed 1 (H200)
      - path: h200-2026-12-24-reference-5/objdex-allegro-lidbox-0-300-seed2
        label: objdex, long clip, seed 2 (H200)

  - id: time-to-solve
    title: Time to solve the short clip
    kind: runs
    question: How many minutes of wall time until `ours` reaches ADD-AUC 0.8 on lidbox-0-100 with Allegro, on one card?
    prose: >-
      Minutes count from the start of the training command, the scene build included, and for the H100 run the
      kernel build a fresh machine does first; the H200 runs loaded kernels compiled beforehand
      (`python -m src.sim.prebuild`). Alone on the card, more worlds per iteration reached the bar sooner. A run
      that shares the card makes fewer iterations in the same minutes (see "Four `ours` runs sharing the card").
    runs:
      - path: h200-2026-12-21-tuning/ours-allegro-lidbox-0-100-seed0-num_envs_16384
        label: ours, 16384 worlds (the GPU default)
      - path: h200-2026-12-20-ours-alone/ours-allegro-lidbox-0-100-seed0
        label: ours, 8192 worlds
      - path: h100-2026-12-14-terms/ours-allegro-lidbox-0-100-seed0-early_task_0.5_max_object_error_0.05_max_keypoint_error_0.08_pace_true
        label: ours, 4096 worlds, two runs sharing

  - id: comparison
    title: Method x hand comparison
    kind: grid
    question: >-
      Which method makes the object follow the demonstration best, per hand and clip, within minutes of a GPU or
      an hour of a 2-core CPU?
    prose: >-
      A cell is the mean over seeds of 20 deterministic episodes of each run's best checkpoint, the one with the
      highest running task reward once the object is free (the reference's rule). Budgets differ between cells:
      Allegro's cells and the long clip of Schunk and Inspire trained for minutes on a GPU with several runs
      sharing the card; Schunk's and Inspire's short clip, and Schunk's long-clip `maniptrans`, trained for an
      hour on a 2-core CPU, one run at a time, because no GPU machine was free. Within these budgets
      `maniptrans` leads the short clip on Allegro and Schunk and `task_aux` on Inspire; `objdex` stays at the
      floor everywhere, the box never leaving its support; on the long clip no method comes near 0.8 and the
      seeds spread widely. These are minutes of training, not the paper's hours.
    folders: [comparison]

  - id: tuning
    section: Ablations
    title: Worlds, horizon and minibatches, `ours` alone on the card
    kind: runs
    question: Which PPO sizes let a lone `ours` run solve the short clip soonest?
    prose: >-
      One seed each, Allegro, lidbox-0-100, each run alone on an H200 for the same budget; each evaluates after
      as many samples as the baseline. 16384 worlds became the GPU default (`rl.num_envs`); the horizon stayed
      16 and the minibatches 4. With one seed each, the order of the runs that reached 0.8 is not separated from
      their seeds.
    runs:
      - path: h200-2026-12-20-ours-alone/ours-allegro-lidbox-0-100-seed0
        label: baseline, 8192 worlds x 16 steps, 4 minibatches
      - path: h200-2026-12-21-tuning/ours-allegro-lidbox-0-100-seed0-horizon_32
        label: rl.horizon=32
      - path: h200-2026-12-21-tuning/ours-allegro-lidbox-0-100-seed0-minibatches_2
        label: rl.ppo.minibatches=2
      - path: h200-2026-12-21-tuning/ours-allegro-lidbox-0-100-seed0-num_envs_16384
        label: rl.num_envs=16384

  - id: error-limits
    section: Ablations
    title: Early endings on the object and keypoint errors
    kind: runs
    question: Does ending an episode once the object or the hand keypoints stray from the demonstration let `ours` learn the lift?
    prose: >-
      Two runs side by side on an H100, alike but for the two limits (object 5 cm, keypoints 8 cm); both end
      episodes on a low running task reward and pace the curriculum. Without the limits the box stayed on its
      support. The limits became defaults of this recipe.
    runs:
      - path: h100-2026-12-14-terms/ours-allegro-lidbox-0-100-seed0-early_task_0.5_max_object_error_0.05_max_keypoint_error_0.08_pace_true
        label: with the limits
      - path: h100-2026-12-14-terms/ours-allegro-lidbox-0-100-seed0-early_task_0.5_pace_true
        label: without them

  - id: sharing
    section: Ablations
    title: Four `ours` runs sharing the card
    kind: runs
    question: With four runs sharing one card, do more or fewer worlds, or an earlier end of the curriculum, rescue `ours`?
    prose: >-
      None of the four lifted the box in its budget, whatever its worlds or `method.curriculum.hard_stop`.
      Together they collected close to what one run alone collects, but each made fewer iterations than a lone
      run in the same minutes.
    runs:
      - path: h200-2026-12-20-ours-sharing4/ours-allegro-lidbox-0-100-seed0-num_envs_2048
        label: 2048 worlds
      - path: h200-2026-12-20-ours-sharing4/ours-allegro-lidbox-0-100-seed0-num_envs_4096
        label: 4096 worlds
      - path: h200-2026-12-20-ours-sharing4/ours-allegro-lidbox-0-100-seed0-num_envs_4096_hard_stop_0.5
        label: 4096 worlds, method.curriculum.hard_stop=0.5
      - path: h200-2026-12-20-ours-sharing4/ours-allegro-lidbox-0-100-seed0-num_envs_8192
        label: 8192 worlds

  - id: limits-cost
    section: Ablations
    title: What the early-ending checks cost a step, on the CPU
    kind: bench
    question: How much slower is an environment step with the error limits on?
    prose: >-
      The CPU benchmark at 64 worlds with the limits on (the defaults) and off. Under random actions the limits
      end more episodes, so resets cost more as well as the checks.
    files:
      - bench-cpu-2026-12-20/bench-64-run1.txt
      - bench-cpu-2026-12-20/bench-64-run2.txt
      - bench-cpu-2026-12-20/bench-64-limits-off-run1.txt
      - bench-cpu-2026-12-20/bench-64-limits-off-run2.txt

changes:
  - "git 973dba3 (2026-12-14): first GPU results, with an explicit PD virtual controller; superseded by the welds, kept in git history."
  - "git bddef98: the virtual object controller became a MuJoCo weld (recipe `weld`); the benchmark was measured again."
  - "git 564a3b3: early endings on the object and keypoint errors, and a paced `ours` curriculum, became defaults; the comparison's `ours`, `task_aux` and `objdex` cells were trained again with them."
  - "git 29d3773: the GPU default became 16384 worlds (was 8192); the comparison's GPU runs name their 4096 worlds."
  - "issue 46: results keep eval summaries instead of per-frame arrays, and logs of more than 500 rows thinned; the 60-minute CPU runs on the long clip, the gate and PD variants and the earlier-default runs left for git history (5260e2b has them all)."
