# Mirror the run log's curves in an MLflow run, in a local file store unless tracking_uri names a server
defaults:
  - /schema/logger/mlflow@_here_
  - _self_

name: mlflow
tracking_uri: null  # null: <run dir>/mlruns (mlflow ui --backend-store-uri <run dir>/mlruns)
experiment: farsa
