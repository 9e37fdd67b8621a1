"""One self-contained HTML page of models, proofs (and, added by sim, campaigns and runs):
the automata drawn by Graphviz as inline SVG, their check and verify verdicts as tables,
each failing property's witness stepped through its diagram, the certificates with the
independent checker's word on each.

Nothing is fetched: styles and the script are inline, and the page's Content Security
Policy (``default-src 'none'``) forbids the browser any request at all.  The script
(``des_auv/web/report.js``) only wires what the page already holds: search, a state's
transitions and reasons on click, the witness stepper, the run slider.  The data it
reads sits in one ``<script type="application/json">`` element; the tables and drawings
are HTML and SVG, readable with the script off.
"""

from __future__ import annotations

import html
import json
import re
import shutil
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from .algorithms.cycles import progress_masks
from .algorithms.reach import coreachable_mask, deadlock_mask, reachable_mask, shortest_paths
from .automaton import Automaton
from .check import CheckReport, check
from .errors import DesError, UsageError
from .io.dot import MAX_STATES, generate_dot
from .report import format_string
from .supervisor import SupervisorSpec
from .verify import VerifyReport, verify
from .version import __version__

__all__ = ["Section", "Page", "model_section", "verify_section", "certificates_section",
           "render_page", "svg_of"]

CSP = ("default-src 'none'; style-src 'unsafe-inline'; script-src 'unsafe-inline'; "
       "img-src data:")


@dataclass
class Section:
    """A part of the page: its heading, its HTML, and the data its script reads."""

    key: str  # "models", "verify", "certificates", "campaign", "runs"
    title: str
    html: str
    data: dict[str, Any] = field(default_factory=dict)


@dataclass
class Page:
    title: str
    sections: list[Section] = field(default_factory=list)


def esc(text: object) -> str:
    return html.escape(str(text), quote=True)


_DOT_IDS = re.compile(r'id="(graph|node|edge|clust|a_node|a_edge)(\d+)"')


def svg_of(dot_text: str, prefix: str) -> str:
    """Graphviz's SVG of ``dot_text``, ready to inline: no XML prolog or comments, and
    Graphviz's own ids (graph0, node1, …) prefixed so that several drawings share a page."""
    exe = shutil.which("dot")
    if exe is None:
        raise DesError("the report draws its automata with Graphviz's dot program: "
                       "apt-get install graphviz")
    proc = subprocess.run([exe, "-Tsvg"], input=dot_text.encode("utf-8"), capture_output=True)
    if proc.returncode != 0:
        msg = proc.stderr.decode(errors="replace").strip().splitlines()
        raise DesError(f"Graphviz's dot could not draw the report's diagram: "
                       f"{msg[-1] if msg else 'exit ' + str(proc.returncode)}")
    svg = proc.stdout.decode("utf-8")
    svg = svg[svg.index("<svg"):]
    svg = re.sub(r"<!--.*?-->", "", svg, flags=re.S)
    return _DOT_IDS.sub(lambda m: f'id="{prefix}_{m.group(1)}{m.group(2)}"', svg)


# ---------------------------------------------------------------------------- models
def _state_reasons(aut: Automaton, rep: CheckReport) -> list[list[str]]:
    """Why each state looks as it does: one short line per fact."""
    reach = reachable_mask(aut)
    coreach = coreachable_mask(aut)
    dead = deadlock_mask(aut)
    paths = shortest_paths(aut)
    pstate, _, source = progress_masks(aut, rep.progress)
    on_cycle: dict[int, list[int]] = {}
    for k, lv in enumerate(rep.livelock.livelocks, 1):
        for q in lv.cycle.states:
            on_cycle.setdefault(q, []).append(k)
    region = np.zeros(aut.n_states, dtype=bool)
    for r in rep.livelock.regions:
        region[r] = True
    initial = set(aut.initial_states.tolist())
    out = []
    for q in range(aut.n_states):
        why = []
        if q in initial:
            why.append("the initial state")
        if aut.marked_mask[q]:
            why.append("marked")
        if reach[q]:
            s = paths.names(q)
            if s:
                why.append(f"reached by {format_string(aut, s)} (shortest)")
        else:
            why.append("unreachable from the initial state")
        if reach[q] and not coreach[q]:
            why.append("blocking: no marked state is reachable from here")
        if dead[q]:
            why.append("deadlock: no event is enabled and it is not marked")
        if pstate[q] and rep.progress is not None:
            why.append(f"a progress state ({source})")
        if q in on_cycle:
            ks = ", ".join(str(k) for k in on_cycle[q][:6])
            why.append(f"on livelock {ks} — a cycle that never makes progress")
        elif region[q]:
            why.append("in a livelock region (a cycle through it avoids progress)")
        out.append(why)
    return out


def _steps(aut: Automaton, prefix: str, states: Sequence[int], events: Sequence[str]
           ) -> list[dict[str, Any]]:
    """A run as the stepper shows it — each state, and the arrow taken into it — from
    its states and events (so a nondeterministic automaton's run is drawn as found)."""
    steps: list[dict[str, Any]] = [{"state": states[0], "edge": None, "event": None,
                                    "text": aut.states[states[0]]}]
    for q, nxt, name in zip(states[:-1], states[1:], events, strict=True):
        e = aut.event_index(name)
        ctrl = int(bool(aut.controllable_mask[e]))
        steps.append({"state": nxt, "edge": f"{prefix}e{q}_{nxt}_{ctrl}",
                      "event": aut.event_label(e), "text": aut.states[nxt]})
    return steps


def _run_states(aut: Automaton, events: Sequence[str]) -> list[int]:
    """The states a string passes in a deterministic automaton, from its initial state."""
    q = aut.initial_index
    out = [q]
    for name in events:
        nxt = aut.step(q, aut.event_index(name))
        if nxt is None:
            raise DesError(f"{aut.name}: the witness {' '.join(events)} is not a run")
        q = nxt
        out.append(q)
    return out


def _witness(aut: Automaton, prefix: str, wid: str, title: str, states: Sequence[int],
             events: Sequence[str], loop: int | None = None) -> dict[str, Any]:
    """A witness to step through: ``loop`` the step a lasso's cycle starts from."""
    return {"id": wid, "model": prefix, "title": title,
            "steps": _steps(aut, prefix, states, events), "loop": loop}


def _to(aut: Automaton, state: str) -> tuple[list[int], list[str]]:
    """States and events of a shortest run from the initial state to ``state``."""
    paths = shortest_paths(aut)
    q = aut.state_index(state)
    return paths.state_path(q), [aut.events[e] for e in paths.event_path(q)]


def _verdict_rows(rep: CheckReport, prefix: str) -> tuple[list[list[str]], list[Any]]:
    aut = rep.automaton
    rows, witnesses = [], []
    lv = rep.livelock
    rows.append(["reachable", "holds" if not rep.unreachable else "fails",
                 f"{rep.reachable} of {aut.n_states} states"
                 + (f"; unreachable: {', '.join(rep.unreachable[:8])}" if rep.unreachable
                    else ""), ""])
    states_rows = (("nonblocking", "blocking", rep.blocking_count, rep.blocking,
                    "every reachable state can reach a marked state"),
                   ("deadlock-free", "deadlock", rep.deadlock_count, rep.deadlocks,
                    "no reachable unmarked state without an event"))
    for prop, kind, count, found, holds_text in states_rows:
        if not count:
            rows.append([prop, "holds", holds_text, ""])
            continue
        w = found[0]
        wid = f"{prefix}w_{kind}"
        states, events = _to(aut, w.state)
        witnesses.append(_witness(aut, prefix, wid, f"{kind} state {w.state}", states,
                                  events))
        rows.append([prop, "fails", f"{count} {kind} state(s); {w.state} after "
                     f"{format_string(aut, w.path)}", wid])
    if lv.found:
        for k, lk in enumerate(lv.livelocks[:12], 1):
            pre = [aut.events[e] for e in lk.prefix]
            cyc = [aut.events[e] for e in lk.cycle.events]
            wid = f"{prefix}w_livelock{k}"
            text = f"{format_string(aut, pre)} · ({format_string(aut, cyc)})^ω"
            entry = lk.cycle.states[0]
            states = [*shortest_paths(aut).state_path(entry), *lk.cycle.states[1:], entry]
            witnesses.append(_witness(aut, prefix, wid, f"livelock {k}: {text}", states,
                                      [*pre, *cyc], len(pre)))
            rows.append([f"no livelock ({k})" if k > 1 else "no livelock", "fails",
                         text + (" — all uncontrollable" if lk.uncontrollable else ""), wid])
        more = len(lv.livelocks) - 12
        if more > 0:
            rows.append(["no livelock", "fails", f"… and {more} more cycles "
                         f"({len(lv.regions)} region(s))", ""])
    else:
        rows.append(["no livelock", "holds", f"no reachable cycle avoids progress "
                     f"({lv.progress_source})", ""])
    return rows, witnesses


def _verdict_table(rows: list[list[str]], caption: str) -> str:
    out = [f'<table class="verdicts"><caption>{esc(caption)}</caption>',
           "<tr><th>property</th><th>verdict</th><th>detail</th><th>witness</th></tr>"]
    for prop, verdict, detail, wid in rows:
        button = (f'<button class="step-open" data-witness="{esc(wid)}">step through</button>'
                  if wid else "")
        out.append(f'<tr class="{esc(verdict)}"><td>{esc(prop)}</td>'
                   f'<td class="verdict">{esc(verdict)}</td><td>{esc(detail)}</td>'
                   f"<td>{button}</td></tr>")
    out.append("</table>")
    return "\n".join(out)


def _model_data(aut: Automaton, prefix: str, reasons: list[list[str]]) -> dict[str, Any]:
    ctrl = aut.controllable_mask
    return {
        "id": prefix, "name": aut.name,
        "states": [{"name": aut.states[q], "label": aut.state_labels[q] or "",
                    "marked": bool(aut.marked_mask[q]), "reasons": reasons[q]}
                   for q in range(aut.n_states)],
        "events": [{"name": e.name, "label": e.label or e.name,
                    "controllable": bool(e.controllable)} for e in aut.event_objects],
        "transitions": [[s, e, d, f"{prefix}e{s}_{d}_{int(bool(ctrl[e]))}"]
                        for s, e, d in zip(aut.src.tolist(), aut.ev.tolist(),
                                           aut.dst.tolist(), strict=True)],
    }


def _stepper(prefix: str) -> str:
    return (f'<div class="stepper" id="{prefix}_stepper" hidden>'
            f'<button class="prev" title="previous (←)">◀ previous</button> '
            f'<button class="next" title="next (→)">next ▶</button> '
            f'<span class="where"></span></div>')


def _model_html(aut: Automaton, prefix: str, source: str, svg: str,
                       table: str) -> str:
    return (f'<article class="model" id="{prefix}" data-model="{prefix}">'
            f"<h3>{esc(aut.name)} <small>{esc(source)} — {aut.n_states} states, "
            f"{aut.n_events} events, {aut.n_transitions} transitions</small></h3>"
            f'<input type="search" class="search" placeholder="search states and events" '
            f'aria-label="search {esc(aut.name)}"> <span class="matches"></span>'
            f"{_stepper(prefix)}"
            f'<div class="diagram">{svg}</div>'
            f'<aside class="info">Click a state for its transitions and why it is drawn '
            f"as it is.</aside>{table}</article>")


def model_section(models: Sequence[tuple[Automaton, str]]) -> Section:
    """The automata: each drawn, searchable, its check verdicts with their witnesses."""
    parts, data, witnesses = [], [], []
    for i, (aut, source) in enumerate(models):
        prefix = f"m{i}"
        if aut.n_states > MAX_STATES:
            raise UsageError(f"{source}: {aut.n_states} states is more than a legible "
                             f"diagram holds ({MAX_STATES}); report its components")
        rep = check(aut)
        rows, wit = _verdict_rows(rep, prefix)
        svg = svg_of(generate_dot(aut, ids=prefix), prefix)
        table = _verdict_table(rows, f"des-auv check {source}")
        parts.append(_model_html(aut, prefix, source, svg, table))
        data.append(_model_data(aut, prefix, _state_reasons(aut, rep)))
        witnesses += wit
    return Section("models", "Models", "\n".join(parts),
                   {"models": data, "witnesses": witnesses})


def _project(plant: Automaton, events: Sequence[str]) -> list[str]:
    """The plant's events of a closed-loop string (the supervisor's own are not drawn)."""
    known = set(plant.events)
    return [e for e in events if e in known]


def verify_section(plant: Automaton, plant_source: str, sup: SupervisorSpec,
                   sup_source: str, plant_prefix: str | None) -> Section:
    """``des-auv verify PLANT --supervisor SUP`` as a table; a failing property's witness
    steps through the plant's diagram (its plant events) when the plant is drawn."""
    rep: VerifyReport = verify(plant, sup)
    rows, witnesses = [], []
    for k, (name, res) in enumerate(rep.properties.items()):
        wid = ""
        detail = res.detail or ""
        if not res.holds:
            pre, cyc = (res.lasso if res.lasso is not None else (res.witness, ()))
            detail = (detail + "; " if detail else "") + (
                f"{' '.join(pre) or 'ε'} · ({' '.join(cyc)})^ω" if cyc else
                f"after {' '.join(pre) or 'ε'}")
            if plant_prefix is not None:
                wid = f"v{k}"
                ppre, pcyc = _project(plant, pre), _project(plant, cyc)
                w = _witness(plant, plant_prefix, wid, f"{name}: {detail}",
                             _run_states(plant, [*ppre, *pcyc]), [*ppre, *pcyc],
                             len(ppre) if pcyc else None)
                witnesses.append(w)
        rows.append([name, "holds" if res.holds else "fails", detail, wid])
    loop = rep.subject
    caption = (f"des-auv verify {plant_source} --supervisor {sup_source}: the closed loop "
               f"{loop.name}, {loop.n_states} states, {loop.n_transitions} transitions")
    html_text = (f'<article class="verify">{_verdict_table(rows, caption)}</article>')
    return Section("verify", "Supervisor", html_text, {"witnesses": witnesses})


# ---------------------------------------------------------------------- certificates
def certificates_section(folder: Path, checker: Path | None = None,
                         root: Path = Path(".")) -> Section:
    """Every certificate in ``folder`` (``des-auv prove -o DIR``), each given to the
    independent checker now: which theorem, which verdicts, accepted or not."""
    from .resources import packaged_checker

    files = sorted(folder.glob("*.json"))
    if not files:
        raise UsageError(f"--certificates {folder}: no certificate (*.json) there; "
                         f"des-auv prove THEOREMS -o {folder} writes them")
    exe = checker or packaged_checker()
    rows = []
    for f in files:
        try:
            cert = json.loads(f.read_text(encoding="utf-8"))
            verdicts = cert["verdicts"]
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise UsageError(f"{f}: not a des-auv certificate ({exc})") from None
        proc = subprocess.run([sys.executable, str(exe), str(f), "--root", str(root)],
                              capture_output=True, text=True)
        says = (proc.stdout if proc.returncode == 0 else proc.stderr).strip()
        subject = ", ".join(f"{k} {v.get('path', '')}" for k, v in
                            cert.get("inputs", {}).items() if isinstance(v, dict))
        rows.append((f.stem, subject, verdicts, proc.returncode == 0, says))
    out = ['<table class="certificates"><caption>certificates in '
           f"{esc(folder)}, each checked now by {esc(Path(exe).name)}</caption>",
           "<tr><th>theorem</th><th>inputs</th><th>verdicts</th><th>checker</th></tr>"]
    for stem, subject, verdicts, ok, says in rows:
        vs = ", ".join(f"{k} {'holds' if v.get('holds') else 'fails'}"
                       for k, v in verdicts.items())
        last = says.splitlines()[-1] if says else ""
        out.append(f'<tr class="{"holds" if ok else "fails"}"><td>{esc(stem)}</td>'
                   f"<td>{esc(subject)}</td><td>{esc(vs)}</td>"
                   f'<td class="verdict">{"accepted" if ok else "REJECTED"}'
                   f"<br><small>{esc(last)}</small></td></tr>")
    out.append("</table>")
    return Section("certificates", "Certificates", "\n".join(out),
                   {"certificates": [{"theorem": s, "accepted": ok}
                                     for s, _, _, ok, _ in rows]})


# ---------------------------------------------------------------------------- page
def _asset(name: str) -> str:
    return resources.files("des_auv").joinpath("web").joinpath(name).read_text(encoding="utf-8")


def render_page(page: Page) -> str:
    """The whole page as one HTML string."""
    data: dict[str, Any] = {"version": __version__, "models": [], "witnesses": [],
                            "runs": [], "campaign": None, "certificates": []}
    for s in page.sections:
        for k, v in s.data.items():
            if isinstance(data.get(k), list):
                data[k] += v
            else:
                data[k] = v
    # "<" only occurs inside JSON strings: as \u003c the blob can never close its script
    blob = json.dumps(data, separators=(",", ":")).replace("<", "\\u003c")
    nav = " · ".join(f'<a href="#sec-{esc(s.key)}">{esc(s.title)}</a>' for s in page.sections)
    body = "\n".join(f'<section id="sec-{esc(s.key)}"><h2>{esc(s.title)}</h2>\n{s.html}'
                     f"</section>" for s in page.sections)
    return (
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
        f'<meta http-equiv="Content-Security-Policy" content="{CSP}">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>{esc(page.title)}</title><style>{_asset('report.css')}</style></head>"
        f"<body><header><h1>{esc(page.title)}</h1><p>des-auv {esc(__version__)} · "
        f"{nav}</p></header>\n{body}\n"
        f'<script type="application/json" id="report-data">{blob}</script>'
        f"<script>{_asset('report.js')}</script></body></html>\n")
