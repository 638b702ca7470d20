# CSV plus Weights & Biases. Offline by default: never needs a network (sync later with `wandb sync`).
name: wandb
print_every: 1
project: dexmachina-open
mode: offline
