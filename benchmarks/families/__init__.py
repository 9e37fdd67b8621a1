"""The scalable families (defined in testsupport/families.py, which the tests share):
the transfer line, the dining philosophers, AGV zones, the cat-and-mouse tower.
``python -m benchmarks.families NAME SIZE… -o FILE.wmod`` writes one as a Waters module.
"""

from testsupport.families import (
    FAMILIES,
    Family,
    agv_zones,
    cat_mouse_tower,
    module_text,
    philosophers,
    philosophers_reachable,
    transfer_line,
)

__all__ = ["Family", "transfer_line", "philosophers", "agv_zones", "cat_mouse_tower",
           "philosophers_reachable", "FAMILIES", "module_text"]
