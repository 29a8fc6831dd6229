"""Built-in evaluators: where a batch of evaluations runs (farsa.interfaces.Evaluator)."""
