"""Simulation: hand and object models, scene composition, batched MuJoCo Warp and C MuJoCo backends; the
hand-asset tooling (URDF -> MJCF, adding a hand) is the subpackage assets/, a layer above this runtime."""
