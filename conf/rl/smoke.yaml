# A handful of worlds and iterations: finishes on the CPU in under 2 minutes for any method.
name: smoke
num_envs: 8
