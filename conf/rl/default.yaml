# PPO defaults. Sizes follow the machine: GPU values first, CPU values second (${if_cuda:gpu,cpu}).
name: default
num_envs: ${if_cuda:8192,32}
