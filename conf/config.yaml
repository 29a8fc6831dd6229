# farsa's primary config. Choose a robot and a task with +robot=... +task=...
defaults:
  - farsa_schema
  - engine: dynamic
  - network: layered
  - algorithm: steady_state
  - _self_

seed: 1
action: evolve  # evolve | compile | test
resume: false   # true: continue the run in hydra.run.dir from its checkpoint
test:
  run: null     # action=test: the run dir whose best individual is post-evaluated
  engine: null  # action=test: another engine to post-evaluate on (kinematic | dynamic)

hydra:
  callbacks:
    sweep_report:
      _target_: farsa.sweep_report.SweepReport
  job:
    name: farsa
    chdir: false
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S-%f}
  sweep:
    dir: outputs/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S-%f}
    subdir: ${hydra.job.num}
