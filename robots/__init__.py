"""Robot models and their builders, one folder per robot."""
