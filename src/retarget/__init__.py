"""Stage `retarget`: batched kinematic retargeting of both hands and the object-aware physics replay.

Library: `provenance` and `build` in src/retarget/pipeline.py (the artifact store, src/app/store.py,
calls them); settings (the typed `retarget` node). Modules: fk (pytorch-kinematics
chains and point Jacobians), wrist (human wrist -> robot base alignment), solver (batched
Levenberg-Marquardt), kinematic (the objective), replay (MuJoCo replay, penetration, tracking), show
(a PNG of a few frames), bench (timing against dex-retargeting).
"""
