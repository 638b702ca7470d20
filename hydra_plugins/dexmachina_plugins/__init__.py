"""Hydra plugins of this project: the `clip` config source and the integer-range sweeper."""
