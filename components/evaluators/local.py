"""The population's whole batch in this process, on the engine's threads (the default)."""

from __future__ import annotations

from farsa.interfaces import Evaluator
from farsa.registry import register


@register("evaluator", "local")
class LocalEvaluator(Evaluator):
    def evaluate(self, params, trials, curriculum):
        return self.here(params, trials, curriculum)
