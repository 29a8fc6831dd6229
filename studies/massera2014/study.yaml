# The paper's claims, each beside the run-log figure that measures it (python -m farsa.study massera2014 RUNS...).
# Each measures the paper's GA (algorithm.name: steady_state): the other algorithms' runs kept beside it (CMA-ES, CMA-ME) are not its replications.
title: "Massera, Ferrauto, Gigliotta & Nolfi (2014), Designing adaptive humanoid robots through the FARSA open-source framework, Adaptive Behavior 22(4)"
reference: paper
# python -m farsa.analysis COMMAND: the paper's own figures, from run logs (one module each, here)
analyses: {reach-accuracy: reach_accuracy, grasp-success: grasp_success}
claims:
  - id: reach-close-to-optimal
    source: "section 4.2, Fig. 2: the best conditions reach 'close to optimal performance'"
    kind: at_least
    # Fig. 2 prints box plots, no figures; 90 % is our reading of 'close to optimal' (a
    # Jacobian-transpose servo reaches 99.9 % of the targets: docs/studies/massera2014.md, The reaching experiment)
    reference: 90.0
    reference_text: "close to optimal (read as >= 90 %)"
    unit: "% of 2304 targets within 5 cm"
    measured: {match: {algorithm.name: steady_state, task.name: reach, task.encoding: unsteady}, figure: reached_percent, take: highest}
    budget: {generations: 5000, replications: 6}
  - id: reach-unsteady-beats-steady
    source: "section 4.2, Fig. 2: unsteady 'significantly outperform[s]' steady"
    kind: above
    reference_text: "unsteady > steady"
    unit: "% of 2304 targets within 5 cm, best run of each"
    measured: {match: {algorithm.name: steady_state, task.name: reach, task.encoding: unsteady}, figure: reached_percent, take: highest}
    against: {match: {algorithm.name: steady_state, task.name: reach, task.encoding: steady}, figure: reached_percent, take: highest}
    budget: {generations: 5000, replications: 6}
  - id: reach-incremental-no-difference
    source: "section 4.2: incremental against not 'does not reveal significant differences'"
    kind: within
    tolerance: 10.0  # percentage points between the best runs: our reading of 'no significant difference'
    reference_text: "incremental ~ not incremental (within 10 points)"
    unit: "% of 2304 targets within 5 cm, best run of each"
    measured: {match: {algorithm.name: steady_state, task.name: reach, task.incremental: true}, figure: reached_percent, take: highest}
    against: {match: {algorithm.name: steady_state, task.name: reach, task.incremental: false}, figure: reached_percent, take: highest}
    budget: {generations: 5000, replications: 6}
  - id: grasp-best-replication
    source: "section 5, Table 2: the best replication grasps and holds 77 % of 100 balls"
    kind: at_least
    reference: 77.0
    reference_text: "77 %"
    unit: "% of 100 fresh balls held at the paper's test (10 steps without the table)"
    measured: {match: {algorithm.name: steady_state, task.name: reach_grasp}, figure: success_rate, scale: 100, take: highest}
    also: [held_long_rate, lifted_rate, held_lowered_rate]  # farsa's stricter measures, shown beside it
    budget: {generations: 2000, replications: 5}
  - id: grasp-worst-replication
    source: "section 5, Table 2: the five replications score 77, 74, 69, 66 and 50 %"
    kind: at_least
    reference: 50.0
    reference_text: "50 % (the worst of five)"
    unit: "% of 100 fresh balls, the worst run"
    measured: {match: {algorithm.name: steady_state, task.name: reach_grasp}, figure: success_rate, scale: 100, take: lowest}
    budget: {generations: 2000, replications: 5}
  - id: reach-simulation-speed
    source: "section 3: one core simulates the reach at 116x real time"
    kind: at_least
    reference: 116.0
    reference_text: "116x"
    unit: "x real time summed over the batch, one thread (python -m farsa.bench --out FILE)"
    measured: {bench: reach-dynamic, threads: 1, figure: x_real_time}
  - id: grasp-simulation-speed
    source: "section 3: one core simulates the reach-grasp at 2.6x real time"
    kind: at_least
    reference: 2.6
    reference_text: "2.6x"
    unit: "x real time summed over the batch, one thread"
    measured: {bench: reach_grasp-dynamic, threads: 1, figure: x_real_time}

# The conditions, as sweeps: python -m farsa.study massera2014 --sweep NAME [OVERRIDES...]
sweeps:
  fig2:
    what: "Fig. 2: steady or unsteady encoding, incremental or not, six replications of 5000 generations each"
    overrides: [+robot=icub, +task=reach]
    sweep: {task.encoding: [steady, unsteady], task.incremental: [false, true], seed: [1, 2, 3, 4, 5, 6]}
  table2:
    what: "Table 2: five replications of the reach-grasp-lift, 2000 generations each"
    overrides: [+robot=icub, +task=reach_grasp, algorithm.generations=2000]
    sweep: {seed: [1, 2, 3, 4, 5]}

# python -m farsa.bench: the paper's workloads, each measured against raw MuJoCo stepping and a Python
# loop of the same model. A case: overrides, and what --quick (or a full run) adds; "evolved": a run
# whose last population is evaluated instead of random genomes. "+early-end": trials end once the arm
# is still (the ball lost), and the steps they skip count as done, since the results do not change.
bench:
  cases:
    reach-kinematic: {overrides: [+robot=icub, +task=reach, engine=kinematic, task.settle.steps=0],
                      quick: [task.trials=40, task.duration_s=4], full: [task.trials=400]}
    reach-kinematic+early-end: {overrides: [+robot=icub, +task=reach, engine=kinematic],
                                quick: [task.trials=40, task.duration_s=4], full: [task.trials=400]}
    # the same trials for the 40 genomes of the paper-budget reach run's generation 5001
    reach-kinematic+early-end+evolved: {overrides: [+robot=icub, +task=reach, engine=kinematic],
                                        quick: [task.trials=40, task.duration_s=4], full: [task.trials=400],
                                        evolved: outputs/long-runs/reach-unsteady-urdf-farsa-ga-seed1}
    # stepped by farsa's step loop (numpy between the parts) instead of one compiled loop per trial
    reach-kinematic+early-end+step-loop: {overrides: [+robot=icub, +task=reach, engine=kinematic, engine.fused=false],
                                          quick: [task.trials=40, task.duration_s=4], full: [task.trials=400]}
    reach-dynamic: {overrides: [+robot=icub, +task=reach, engine=dynamic, task.settle.steps=0],
                    quick: [task.trials=4, task.duration_s=4], full: [task.trials=40]}
    reach-dynamic+early-end: {overrides: [+robot=icub, +task=reach, engine=dynamic],
                              quick: [task.trials=4, task.duration_s=4], full: [task.trials=40]}
    reach_grasp-dynamic: {overrides: [+robot=icub, +task=reach_grasp, engine=dynamic, task.end_lost_trials=false],
                          quick: [task.trial_steps=100]}
    reach_grasp-dynamic+early-end: {overrides: [+robot=icub, +task=reach_grasp, engine=dynamic], quick: [task.trial_steps=100]}
    # the grasp physics at 6 steps of 8.3 ms per 50 ms control step instead of 10 of 5 ms
    reach_grasp-dynamic+6-substeps: {overrides: [+robot=icub, +task=reach_grasp, engine=dynamic, task.end_lost_trials=false,
                                                 engine.substeps=6], quick: [task.trial_steps=100]}
    # the forearm and wrist as fitted capsules instead of their meshes' convex hulls (the pinch model's shapes)
    reach_grasp-dynamic+capsule-forearm: {overrides: [+robot=icub, +task=reach_grasp, engine=dynamic,
                                                      task.end_lost_trials=false, "robot.hull_links=[]"],
                                          quick: [task.trial_steps=100]}
  # the rows that also go through evaluator=ray, and engine=warp's workload
  ray: {reach-kinematic: [+robot=icub, +task=reach], reach_grasp-dynamic: [+robot=icub, +task=reach_grasp]}
  warp: [+robot=icub, +task=reach_grasp]
  # each a case against its baseline from the same run; steps: show the share of steps run; same_work:
  # both evaluate the same genomes on the same trials, so their fitness differs only by rounding
  comparisons:
    - {title: "Grasp trials of random genomes, ended once the ball is lost, against run to the end:",
       case: reach_grasp-dynamic+early-end, baseline: reach_grasp-dynamic, steps: true}
    - {title: "Grasp physics, 6 steps of 8.3 ms per control step against 10 of 5 ms (no early end in either):",
       case: reach_grasp-dynamic+6-substeps, baseline: reach_grasp-dynamic}
    - {title: "Grasp physics with the forearm and wrist as capsules against their convex hulls (the default):",
       case: reach_grasp-dynamic+capsule-forearm, baseline: reach_grasp-dynamic}
    - {title: "Reach trials in one compiled loop (engine.fused, the default: SIMD lanes, farsa's exp and sincos, fused\nmultiply-adds) against farsa's step loop (numpy, the reference):",
       case: reach-kinematic+early-end, baseline: reach-kinematic+early-end+step-loop, same_work: true}
    - {title: "Reach trials of an evolved population (generation 5000) against random genomes, both ended once the arm is still:",
       case: reach-kinematic+early-end+evolved, baseline: reach-kinematic+early-end, steps: true}
  # how long the paper's budget takes at each row's rate
  budgets:
    - {title: "The paper's full reaching replication (5000 generations x 40 individuals x 400 trials x 17.5 s):",
       rows: reach-, simulated_s: 1400000000}
  extras: bench  # studies/massera2014/bench.py: rows(quick) of the grasp's own measurements
