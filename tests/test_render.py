"""Diagrams: the field's conventions in the DOT we write, witnesses in colour, and real
SVG/PNG/PDF through Graphviz's dot (which `make test` installs)."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import des_auv
from des_auv import DesError, UsageError
from des_auv.algorithms.cycles import condensation
from des_auv.check import check
from des_auv.highlight import highlight_from
from des_auv.render import HIGHLIGHT, render, to_dot
from des_auv.supervisor import disabled_events
from tests.conftest import ROOT, SPECS


def edges(dot: str) -> dict[tuple[str, str], str]:
    return {(m.group(1), m.group(2)): m.group(3)
            for m in re.finditer(r"^\s*(s\d+) -> (s\d+) \[(.*)\];$", dot, re.M)}


def test_conventions(G):
    dot = to_dot(G)
    assert 's0 [label="S1\\ngo-to-destination", peripheries=2]' in dot  # marked: double
    assert "__entry -> s0;" in dot  # entry arrow on the initial state
    e = edges(dot)
    s1, s2, s4 = (f"s{G.state_index(x)}" for x in ("S1", "S2", "S4"))
    assert 'label="Σ41"' in e[(s4, s1)] and "arrowtail=tee" in e[(s4, s1)]  # controllable
    assert 'label="Σ12"' in e[(s1, s2)] and "style=dashed" in e[(s1, s2)]  # uncontrollable
    assert "cluster_legend" in dot and "controllable" in dot and "uncontrollable" in dot


def test_highlight_the_papers_cycle(G):
    hl = highlight_from(G, "cycle=s12,s24,s41")
    dot = to_dot(G, hl)
    lit = {k for k, v in edges(dot).items() if HIGHLIGHT in v}
    idx = {x: f"s{G.state_index(x)}" for x in ("S1", "S2", "S4")}
    assert lit == {(idx["S1"], idx["S2"]), (idx["S2"], idx["S4"]), (idx["S4"], idx["S1"])}
    assert "(Σ12 Σ24 Σ41)^ω" in dot


def test_highlight_livelock_and_blocking(G):
    rep = check(G)
    assert "livelock 1: Σ12 · (Σ24 Σ42)^ω" in to_dot(G, highlight_from(rep, "livelock"))
    with pytest.raises(UsageError, match="there are 21 livelocks"):
        highlight_from(rep, "livelock=99")
    with pytest.raises(DesError, match="no blocking state"):
        highlight_from(rep, "blocking")
    a = des_auv.Automaton(["q0", "q1"], ["a"], [("q0", "a", "q1")], "q0", ["q0"])
    dot = to_dot(a, highlight_from(check(a), "blocking"))
    assert f's1 [label="q1", color="{HIGHLIGHT}"' in dot
    with pytest.raises(DesError, match="no reachable cycle with the events s41,s12"):
        highlight_from(G, "cycle=s41,s12")
    with pytest.raises(UsageError, match="takes livelock"):
        highlight_from(G, "everything")


def test_closed_loop_shows_components_and_disabled_events(Gc):
    M = des_auv.load_supervisor(SPECS / "M.yaml")
    loop = des_auv.closed_loop(Gc, M)
    off = disabled_events(Gc, loop)
    q = loop.state_index("S1.X1.trap0.wander0.budget0")
    assert {Gc.events[e] for e in off[q]} == {"s10", "s19"}  # orders withheld when idle
    dot = to_dot(loop, disabled=off, plant=Gc, max_states=1000)
    assert "S1.X1.trap0.wander0.budget0\\ngo-to-destination / idle / trap0 / wander0 / " \
        "budget0" in dot
    assert 'label="Σ10", color="#a0a0a0"' in dot and "disabled by the supervisor" in dot


def test_too_large_is_refused_and_condensation_helps():
    import numpy as np

    n = 400
    a = des_auv.Automaton.from_arrays([f"q{i}" for i in range(n)], [des_auv.Event("a")],
                                      np.arange(n), np.zeros(n, int), (np.arange(n) + 1) % n,
                                      0, [0])
    with pytest.raises(DesError, match="400 states is more than a legible diagram holds "
                                       r"\(limit 300\); raise it with --max-states"):
        to_dot(a)
    c = condensation(a)
    assert c.n_states == 1 and "400 state(s)" in c.state_labels[0]


@pytest.mark.skipif(shutil.which("dot") is None,
                    reason="Graphviz's dot is not installed (make test installs it)")
@pytest.mark.parametrize("ext", ["svg", "png", "pdf", "dot"])
def test_render_files(tmp_path: Path, G, ext):
    out = tmp_path / f"G.{ext}"
    render(to_dot(G, highlight_from(check(G), "livelock=5")), out)
    data = out.read_bytes()
    assert data[:4] in {b"<?xm", b"<svg", b"\x89PNG", b"%PDF", b"digr"}
    if ext == "svg":
        assert "Σ41" in data.decode() and HIGHLIGHT in data.decode()


def test_render_refuses_unknown_extension(tmp_path: Path, G):
    with pytest.raises(UsageError, match=r"render writes .svg, .png, .pdf or .dot, not '.gif'"):
        render(to_dot(G), tmp_path / "G.gif")


def test_cli_render_and_stdout(tmp_path: Path):
    proc = subprocess.run([sys.executable, "-m", "des_auv", "render", "specs/G.yaml", "-o",
                           "-", "--highlight", "cycle=s12,s24,s41"], capture_output=True,
                          text=True, cwd=ROOT)
    assert proc.returncode == 0 and proc.stdout.startswith('digraph "G"')
    proc = subprocess.run([sys.executable, "-m", "des_auv", "render", "specs/G.yaml", "-o",
                           str(tmp_path / "G.gif")], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 2 and proc.stderr.startswith("error: ")
