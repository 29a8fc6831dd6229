# sensors -> hidden -> motors; input and output sizes come from the task's devices
defaults:
  - /schema/network/layered@_here_
  - _self_

name: layered
hidden: 4
neuron: logistic  # logistic | leaky_integrator | threshold
frozen: {}
circuits: []  # hand-set sub-networks: {sensor: <tag>, actuator: <tag>, weights, biases}
clamp: null
