name: wandb
project: dexmachina-open
mode: offline   # offline never needs a network; set online to sync
