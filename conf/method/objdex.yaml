# @package _global_
# ObjDex as reimplemented in the paper: task reward only, hybrid actions, no curriculum.
method:
  name: objdex
  learn: true
  curriculum: {type: none}
env:
  rewards:
    weights: {task: 1.0, imitation: 0.0, bc: 0.0, contact: 0.0, action: 0.01, force: 0.1}
    task_betas: [1.0, 20.0, 5.0]   # the reference forces these for ObjDex
