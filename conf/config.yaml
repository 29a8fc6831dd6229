# farsa's primary config. Choose a robot and a task with +robot=... +task=...
defaults:
  - farsa_schema
  - engine: dynamic
  - network: layered
  - algorithm: steady_state
  - evaluator: local  # where evaluations run: local (this process) | ray (workers on a Ray cluster)
  - logger: null      # a tracker mirroring the run log: tensorboard | wandb | mlflow (pip install -e ".[trackers]")
  - _self_

seed: 1
action: evolve  # evolve | compile | test
resume: false   # true: continue the run in hydra.run.dir from its checkpoint
test:
  run: null     # action=test: the run dir whose best individual is post-evaluated
  engine: null  # action=test: another engine to post-evaluate on (kinematic | dynamic)
  lesion: []    # action=test: neurons silenced (output 0), e.g. [hidden.2, motor.0]
  clamp: null   # action=test: neurons fixed at a value, e.g. {motor.3: 0.5}
  genome: null  # action=test: one individual, no selection: generation:K (its champion), candidate:K (final population) or result (as logged); null: select again
  cell: null    # action=test on a quality-diversity run: a cell's elite, [i, j] (grid indices) or best; no selection
  task: null    # action=test: the run's task settings changed for the test, e.g. {table_lowering_steps: 20}
selection:      # the genome post-evaluated at the end of a run and by action=test: the best of these on one fixed set of trials
  parents: true   # the final population's (a GA's parents)
  champions: 20   # and up to 20 distinct per-generation champions (the best logged fitness per trial)
  rank_by: null   # the figure they are ranked by; null: the task's headline (the paper's rule); the grasp also offers held_long_rate, lifted_rate
replay:         # full trials of the best individual, for Foxglove and videos: <run dir>/replays/
  on_improvement: true  # whenever the best fitness improves
  at_end: true          # and the last generation's best
  every: 0              # and every N generations (0: no)
  trial: 0              # which of the generation's trials
log:
  behaviours: false  # true: every individual's behaviour descriptors and fitness each generation (/farsa/behaviours), to compare any algorithm's coverage with a QD run's

hydra:
  callbacks:
    sweep_report:
      _target_: farsa.runs.sweep_report.SweepReport
  job:
    name: farsa
    chdir: false
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S-%f}
  sweep:
    dir: outputs/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S-%f}
    subdir: ${hydra.job.num}
