# No learning: replay the retargeted joints as PD targets; evaluated like every other method.
name: kinematic
learn: false
curriculum: {type: none}
actions: {mode: kinematic}
