"""The paper's automata, supervisor and fuzzy controllers as data.

This folder ships inside the wheel as the data package ``des_auv.specs`` (see
pyproject.toml); read its files through :mod:`des_auv.resources`, never by a path
relative to the source tree.
"""
