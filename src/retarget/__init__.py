"""Stage `retarget`: batched kinematic retargeting of both hands and the object-aware physics replay."""
