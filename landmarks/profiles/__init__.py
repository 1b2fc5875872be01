"""Built-in correction profiles (TOML)."""
