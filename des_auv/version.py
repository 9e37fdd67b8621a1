"""The version of des-auv (one place; the package and the CLI read it from here)."""

__version__ = "0.2.0"
