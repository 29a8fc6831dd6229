# Paper Fig. 3: 15 sensors -> 7 leaky integrators -> 10 motors (evolved), plus the neck
# reflex (Fig. 3a): the red blob's image offset drives the neck motors through 4 weights
# and 2 biases set here by hand and never evolved.
defaults:
  - /schema/network/layered@_here_
  - _self_

name: layered
hidden: 7
neuron: leaky_integrator
frozen: {}
clamp: null
circuits:
  - sensor: red_blob      # [horizontal, vertical] offset in the image, 0.5 = centred
    actuator: neck        # [neck_pitch, neck_yaw] velocities, 0.5 = still
    weights: [[0.0, -8.0], [8.0, 0.0]]
    biases: [-4.0, 4.0]   # -weight/2: no motion once the ball is centred
