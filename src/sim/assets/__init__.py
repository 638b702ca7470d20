"""The hand-asset tooling: URDF parsing and conversion to MJCF (urdf), collision primitives fitted to meshes
(fit), guesses about a new hand (infer), building a hand's committed MJCF (build), adding a hand (addhand) and
a picture of a hand pair (show); the commands are `python -m src.sim.hands build | show | add`.

A developer's tools, above the simulation runtime in the layer order: they may use src/sim (the hand model
that the runtime loads), and nothing in the runtime imports them; normal runs only read the generated files
under assets/hands/.
"""
