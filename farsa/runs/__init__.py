"""A run's life: run.py (evolve, compile or test, and the run dir's checks), checkpoint.py and
resume.py (the state a run continues from, and what may change when it does), selection.py (which
genome is its result), post_evaluate.py (action=test), rerun.py (its individuals run again, for
tests, replays and analyses), recover.py (a torn log made whole), sweep_report.py (a sweep's
failed jobs)."""
