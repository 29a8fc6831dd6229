"""Engines: what advances a batch of simulations by one control step."""
