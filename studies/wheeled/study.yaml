# The wheeled examples' figures as farsa recorded them (docs/studies/wheeled.md), each with its budget.
title: "The wheeled examples: FARSA's Khepera, e-puck and marXbot tasks on farsa"
reference: docs/studies/wheeled.md
claims:
  - id: phototaxis-under-the-lamp
    source: "docs/studies/wheeled.md; tests/test_wheeled.py: 8 generations take the champion under the lamp"
    kind: at_least
    reference: 30.0
    reference_text: "> 30 % of steps (85 % at 20 generations)"
    unit: "% of post-evaluation steps within 10 cm of the lamp"
    measured: {match: {task.name: phototaxis}, figure: mean_near_fraction, scale: 100, take: highest}
    budget: {generations: 8, replications: 1}
  - id: obstacle-avoidance-speed
    source: "docs/studies/wheeled.md: 30 generations, the champion's mean phi 0.64"
    kind: at_least
    reference: 0.64
    reference_text: "0.64"
    unit: "post-evaluation mean phi, V (1 - sqrt dv)(1 - max IR)"
    measured: {match: {task.name: obstacle_avoidance}, figure: mean_phi, take: highest}
    budget: {generations: 30, replications: 1}
  - id: aggregation-spread
    source: "docs/studies/wheeled.md: 40 generations gather the group to 0.12 m around its centroid"
    kind: at_most
    reference: 0.12
    reference_text: "0.12 m"
    unit: "m, the robots' mean final distance to their centroid"
    measured: {match: {task.name: aggregation}, figure: mean_final_spread_m, take: lowest}
    budget: {generations: 40, replications: 1}

sweeps:
  examples:
    what: "phototaxis to 8 generations, three seeds"
    overrides: [+robot=khepera, +task=phototaxis, algorithm.generations=8]
    sweep: {seed: [1, 2, 3]}

# python -m farsa.bench: the wheeled examples, with their own trial counts
bench:
  cases:
    discrimination-kinematic2d: {overrides: [+robot=khepera, +task=discrimination], quick: [task.duration_s=4]}
    discrimination-dynamic: {overrides: [+robot=khepera, +task=discrimination, engine=dynamic], quick: [task.duration_s=4]}
    obstacle_avoidance-kinematic2d: {overrides: [+robot=epuck, +task=obstacle_avoidance], quick: [task.duration_s=4]}
    aggregation-kinematic2d: {overrides: [+robot=marxbot, +task=aggregation], quick: [task.duration_s=4]}
