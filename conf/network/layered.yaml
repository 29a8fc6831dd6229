# sensors -> hidden -> motors; input and output sizes come from the task's devices
defaults:
  - /schema/network/layered@_here_
  - _self_

name: layered
hidden: 4
neuron: logistic  # the hidden layer's: logistic | leaky_integrator | threshold | gaussian | ramp | periodic | winner_take_all
motor_neuron: logistic  # the evolved motors' type
recurrent_hidden: false  # Evonet's options: hidden -> hidden from the previous step,
recurrent_motors: false  # motors -> motors from the previous step,
input_to_motors: false  # sensors -> motors beside the hidden layer,
hidden_bias: true  # and a bias per layer
motor_bias: true
plasticity: none  # hebbian: the sensor -> hidden and hidden -> motor weights learn during a trial
hebbian_rule: abcd  # hebb | oja | abcd (evolved coefficients A-D), with an evolved learning rate per layer
max_learning_rate: 0.1
frozen: {}
circuits: []  # hand-set sub-networks: {sensor: <tag>, actuator: <tag>, weights, biases}
clamp: null
