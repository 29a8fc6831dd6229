"""Baselines from outside evolution, measured on farsa's tasks: ppo.py (Stable-Baselines3, the rl extra)."""
