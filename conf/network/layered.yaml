# sensors -> hidden -> motors; input and output sizes come from the task's devices
defaults:
  - /schema/network/layered@_here_
  - _self_

name: layered
hidden: 4
neuron: logistic  # the hidden layer's: logistic | leaky_integrator | threshold | gaussian | ramp | periodic | winner_take_all
frozen: {}
circuits: []  # hand-set sub-networks: {sensor: <tag>, actuator: <tag>, weights, biases}
clamp: null
