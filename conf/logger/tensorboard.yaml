# Mirror the run log's curves in TensorBoard event files: tensorboard --logdir <run or sweep dir>
defaults:
  - /schema/logger/tensorboard@_here_
  - _self_

name: tensorboard
dir: null  # null: <run dir>/tensorboard
