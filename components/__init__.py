"""Built-in components, one file each, grouped by kind."""
