# Evaluate on Ray actors (pip install -e ".[cluster]"): the same results as local, bit for bit
defaults:
  - /schema/evaluator/ray@_here_
  - _self_

name: ray
address: null       # null: a Ray of farsa's own on this machine (token auth on); auto or host:port: join a cluster (private network only)
workers: 2          # actors; each compiles the experiment once and evaluates a slice of each generation
cpus_per_worker: 1  # Ray CPUs per actor, and its engine.threads
restarts: 3         # times Ray restarts a dead actor
retries: 3          # times one slice is sent again after its worker died
