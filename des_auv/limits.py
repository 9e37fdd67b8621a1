"""The limits every loader and command enforces, in one place.

A file under a megabyte must never cost more than seconds or more than a gigabyte, so
each thing an input can make grow — bytes, YAML nodes after alias expansion, nesting,
digits of an integer, states, events, the word a history detector matches, cells of a
grid — has a bound here.  Crossing one is a user error (exit 2) naming the limit, never a
traceback, a hang or a memory blow-up.  The bounds are far above what the paper's models
and the benchmarks need; docs/formats.md lists them.
"""

from __future__ import annotations

__all__ = [
    "MAX_FILE_BYTES",
    "MAX_YAML_BYTES",
    "MAX_XML_BYTES",
    "MAX_YAML_NODES",
    "MAX_NESTING",
    "MAX_INT_DIGITS",
    "MAX_NAME_LENGTH",
    "MAX_STATES",
    "MAX_DECLARED_STATES",
    "MAX_EVENTS",
    "MAX_TRANSITIONS",
    "MAX_PATTERN_WORD",
    "MAX_EFA_STATES",
    "MAX_GRID_CELLS",
    "MAX_SCENE_DURATION",
    "MAX_OBSTACLES",
    "MAX_VERTICES",
    "MAX_COMPOSITE_STATES",
]

MAX_FILE_BYTES = 2 << 30  # 2 GiB: any file we read (a 10 M-state .gen is about 700 MB)
MAX_YAML_BYTES = 256 << 20  # YAML/JSON specs, supervisors, scenes, controllers, families
MAX_XML_BYTES = 256 << 20  # .wmod, UltraDES and libFAUDES XML
MAX_YAML_NODES = 2_000_000  # YAML nodes after alias expansion (billion-laughs guard)
MAX_NESTING = 64  # nested YAML/JSON collections, XML elements
MAX_INT_DIGITS = 18  # an integer in a YAML/JSON document (int64 range)
MAX_NAME_LENGTH = 4096  # characters of one state or event name
MAX_STATES = (1 << 31) - 1  # int32 indices
# States a file may declare without listing them (TCT's state size, libFAUDES's
# <Consecutive> ranges): a few bytes must not stand for billions of states.
MAX_DECLARED_STATES = 1_000_000
MAX_EVENTS = 1 << 24
MAX_TRANSITIONS = (1 << 31) - 1
MAX_PATTERN_WORD = 100_000  # len(pattern) × bound of a history detector or monitor
MAX_EFA_STATES = 1_000_000  # valuations of a group of coupled variables (flattened EFA)
MAX_GRID_CELLS = 16_000_000  # cells of the planner's occupancy grid
MAX_SCENE_DURATION = 200_000.0  # seconds of simulated time in one scene
MAX_OBSTACLES = 10_000
MAX_VERTICES = 10_000  # vertices of one polygon, cells of one heightmap row
MAX_COMPOSITE_STATES = 1 << 62  # mixed-radix codes of a composition must fit in int64
