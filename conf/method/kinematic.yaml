# @package _global_
# No learning: replay the retargeted joints as PD targets; evaluated like every other method.
method:
  name: kinematic
  learn: false
  curriculum: {type: none}
env:
  actions: {mode: kinematic}
