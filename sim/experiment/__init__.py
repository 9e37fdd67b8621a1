"""Scenes as data and runs as experiments: the library, metrics, families, campaigns."""
