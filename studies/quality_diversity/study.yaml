# Quality diversity against the GA on one budget (docs/studies/quality-diversity.md): MAP-Elites,
# CMA-ME and novelty search beside the steady-state GA, 40 evaluations a generation each, every
# individual's behaviour logged (log.behaviours) so `python -m farsa.analysis coverage` measures
# them all on one grid.
title: "Quality diversity: MAP-Elites, CMA-ME and novelty search against the GA"
reference: docs/studies/quality-diversity.md
claims:
  - id: phototaxis-map-elites-under-the-lamp
    source: "docs/studies/quality-diversity.md: 100 generations, 3 seeds; the selected elite near the lamp"
    kind: at_least
    reference: 85.0
    reference_text: "> 85 % of steps"
    unit: "% of post-evaluation steps within 10 cm of the lamp"
    measured: {match: {task.name: phototaxis, algorithm.name: map_elites}, figure: mean_near_fraction, scale: 100, take: highest}
    budget: {generations: 100, replications: 3}
  - id: phototaxis-cma-me-as-good-as-the-ga
    source: "docs/studies/quality-diversity.md: CMA-ME's best post-evaluated elite against the GA's result"
    kind: within
    tolerance: 0.05
    reference_text: "within 0.05"
    unit: "post-evaluation near fraction, CMA-ME vs the GA"
    measured: {match: {task.name: phototaxis, algorithm.name: cma_me}, figure: mean_near_fraction, take: highest}
    against: {match: {task.name: phototaxis, algorithm.name: steady_state}, figure: mean_near_fraction, take: highest}
    budget: {generations: 100, replications: 3}

sweeps:
  phototaxis:
    what: "the Khepera's phototaxis: four algorithms, three seeds, 100 generations of 40 evaluations"
    overrides: [+robot=khepera, +task=phototaxis, algorithm.generations=100, log.behaviours=true]
    sweep: {seed: [1, 2, 3], algorithm: [steady_state, map_elites, cma_me, novelty]}
  grasp:
    what: "the reach-grasp-lift: the GA, MAP-Elites and CMA-ME, three seeds, 15 generations of 40 evaluations"
    overrides: [+robot=icub, +task=reach_grasp, algorithm.generations=15, log.behaviours=true]
    sweep: {seed: [1, 2, 3], algorithm: [steady_state, map_elites, cma_me]}
