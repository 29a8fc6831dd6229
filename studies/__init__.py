"""Studies: what exists for a paper or a set of examples and not for the framework (their claims,
sweeps and results), read by `python -m farsa.study NAME`. Installed as farsa.studies."""
