"""Simulation: hand and object models, scene composition, batched MuJoCo Warp and C MuJoCo backends."""
