"""Diagrams through Graphviz: DOT text (:func:`des_auv.io.dot.generate_dot`) turned into
SVG, PNG or PDF by the ``dot`` program.  What to draw in colour comes from
:mod:`des_auv.highlight`; what a supervisor disables from
:func:`des_auv.supervisor.disabled_events`.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from .errors import DesError, UsageError
from .io.dot import GREY, HIGHLIGHT, MAX_STATES, Highlight, generate_dot

__all__ = ["render", "to_dot", "Highlight", "HIGHLIGHT", "GREY", "MAX_STATES", "FORMATS"]

FORMATS = ("svg", "png", "pdf", "dot")
to_dot = generate_dot


def render(dot_text: str, out: str | Path) -> None:
    """Write DOT text as ``out`` (.dot, .svg, .png or .pdf, by extension)."""
    p = Path(out)
    fmt = p.suffix.lower().lstrip(".")
    if fmt not in FORMATS:
        raise UsageError(f"{out}: render writes .svg, .png, .pdf or .dot, not "
                         f"{p.suffix or '(no extension)'!r}")
    if fmt == "dot":
        p.write_text(dot_text, encoding="utf-8")
        return
    exe = shutil.which("dot")
    if exe is None:
        raise DesError(f"rendering {p.suffix} needs Graphviz's dot program: apt-get install "
                       f"graphviz (or write .dot)")
    proc = subprocess.run([exe, f"-T{fmt}", "-o", str(p)], input=dot_text.encode("utf-8"),
                          capture_output=True)
    if proc.returncode != 0:
        # Our DOT is escaped; a failure here is Graphviz's (e.g. a layout limit).
        msg = proc.stderr.decode(errors="replace").strip().splitlines()
        raise DesError(f"Graphviz's dot could not draw {out}: "
                       f"{msg[-1] if msg else 'exit ' + str(proc.returncode)}")
