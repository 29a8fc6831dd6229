# Mirror the run log's curves in a Weights & Biases run, offline unless mode=online
defaults:
  - /schema/logger/wandb@_here_
  - _self_

name: wandb
mode: offline   # offline: files in <run dir>/wandb, no network (wandb sync uploads them) | online | disabled
project: farsa
entity: null
dir: null       # null: the run dir
