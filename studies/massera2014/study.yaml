# The paper's claims, each beside the run-log figure that measures it (python -m farsa.study massera2014 RUNS...).
title: "Massera, Ferrauto, Gigliotta & Nolfi (2014), Designing adaptive humanoid robots through the FARSA open-source framework, Adaptive Behavior 22(4)"
reference: paper
claims:
  - id: reach-close-to-optimal
    source: "section 4.2, Fig. 2: the best conditions reach 'close to optimal performance'"
    kind: at_least
    # Fig. 2 prints box plots, no figures; 90 % is our reading of 'close to optimal' (a
    # Jacobian-transpose servo reaches 99.9 % of the targets: docs/studies/massera2014.md, The reaching experiment)
    reference: 90.0
    reference_text: "close to optimal (read as >= 90 %)"
    unit: "% of 2304 targets within 5 cm"
    measured: {match: {task.name: reach, task.encoding: unsteady}, figure: reached_percent, take: highest}
    budget: {generations: 5000, replications: 6}
  - id: reach-unsteady-beats-steady
    source: "section 4.2, Fig. 2: unsteady 'significantly outperform[s]' steady"
    kind: above
    reference_text: "unsteady > steady"
    unit: "% of 2304 targets within 5 cm, best run of each"
    measured: {match: {task.name: reach, task.encoding: unsteady}, figure: reached_percent, take: highest}
    against: {match: {task.name: reach, task.encoding: steady}, figure: reached_percent, take: highest}
    budget: {generations: 5000, replications: 6}
  - id: reach-incremental-no-difference
    source: "section 4.2: incremental against not 'does not reveal significant differences'"
    kind: within
    tolerance: 10.0  # percentage points between the best runs: our reading of 'no significant difference'
    reference_text: "incremental ~ not incremental (within 10 points)"
    unit: "% of 2304 targets within 5 cm, best run of each"
    measured: {match: {task.name: reach, task.incremental: true}, figure: reached_percent, take: highest}
    against: {match: {task.name: reach, task.incremental: false}, figure: reached_percent, take: highest}
    budget: {generations: 5000, replications: 6}
  - id: grasp-best-replication
    source: "section 5, Table 2: the best replication grasps and holds 77 % of 100 balls"
    kind: at_least
    reference: 77.0
    reference_text: "77 %"
    unit: "% of 100 fresh balls held at the paper's test (10 steps without the table)"
    measured: {match: {task.name: reach_grasp}, figure: success_rate, scale: 100, take: highest}
    also: [held_long_rate, lifted_rate]  # farsa's stricter measures, shown beside it
    budget: {generations: 2000, replications: 5}
  - id: grasp-worst-replication
    source: "section 5, Table 2: the five replications score 77, 74, 69, 66 and 50 %"
    kind: at_least
    reference: 50.0
    reference_text: "50 % (the worst of five)"
    unit: "% of 100 fresh balls, the worst run"
    measured: {match: {task.name: reach_grasp}, figure: success_rate, scale: 100, take: lowest}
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
