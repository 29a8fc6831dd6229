"""Built-in engines: how a batch of simulations advances (farsa.interfaces.Engine)."""
