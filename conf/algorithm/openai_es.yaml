# OpenAI-ES (Salimans et al. 2017) with evorobotpy2's defaults: 20 mirrored pairs (40 evaluations),
# noise 0.02, Adam at 0.01, no weight decay (evorobotpy2's wdecay=1 is weight_decay=0.005)
defaults:
  - /schema/algorithm/openai_es@_here_
  - _self_

name: openai_es
generations: 1000
samples: 20
noise_std: 0.02
step_size: 0.01
weight_decay: 0.0
weight_range: 5.0
