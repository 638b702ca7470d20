"""Stage `retarget`: batched kinematic retargeting of both hands and the object-aware physics replay.

Library entry: `ensure_retarget(cfg) -> Path` in src/retarget/pipeline.py. Modules: fk (pytorch-kinematics
chains and point Jacobians), wrist (human wrist -> robot base alignment), solver (batched
Levenberg-Marquardt), kinematic (the objective), replay (MuJoCo replay, penetration, tracking), show
(a PNG of a few frames), bench (timing against dex-retargeting).
"""
