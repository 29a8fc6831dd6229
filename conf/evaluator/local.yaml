# Evaluate in this process: one batch of (individuals x trials) simulations on engine.threads
defaults:
  - /schema/evaluator/local@_here_
  - _self_

name: local
