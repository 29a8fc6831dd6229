# Back-propagation from the task's teacher (Task.scripted_controller): each generation new
# demonstrations on the generation's trials, then 2 passes of mini-batch gradient descent
defaults:
  - /schema/algorithm/backprop@_here_
  - _self_

name: backprop
generations: 100
epochs: 2
batch_size: 256
learning_rate: 2.0
momentum: 0.9
initial_std: 0.5
weight_range: 5.0
