# @package _global_
# Task + auxiliary rewards and hybrid actions, no curriculum: the object is free from the start.
method:
  name: task_aux
  learn: true
  curriculum: {type: none}
