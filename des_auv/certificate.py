"""Certificates: for every verdict of ``check`` and ``verify``, evidence that a small
independent program (``proofs/checker.py``) confirms in one linear pass, without
trusting the code that found it.

A holding property comes with the invariant it rests on — the *proof*; a failing one
with its witness — the *counterexample*:

* **nonblocking** holds → a rank per state, its distance to a marked state (-1: none):
  0 exactly on marked states, one more than the least successor's elsewhere;
* **deadlock_free** holds → one enabled event per state (the least by name);
* **livelock_bounded** holds → the reachable pairs (loop state, matched length of the
  pattern monitor), closed under every transition and never at the full match;
* **interventions_bounded** / **no non-progress cycle** holds → a ranking on the
  non-progress part: never increasing along a non-progress transition, strictly
  decreasing along a counted one (no cycle can take it) — for ``check``, the longest
  non-progress path from each state, which falls along every non-progress transition
  (no non-progress cycle at all);
* **transparent** holds → the reachable pairs (reference state, loop state): closed
  under the reference's events, each enabled in the loop;
* **admissible** and **reset** are local (one look per state or transition): the
  checker decides them itself on the loop it built;
* a failing verdict → its witness string (or lasso) and the state it reaches, which the
  checker replays on its own automaton;
* **supcon** (``synth``, and ``verify --maximal``) → every state of plant ‖ spec that
  supcon kept, with its rank (distance to a marked state among the kept), and every
  state it removed, with the round and the reason: an uncontrollable event the plant
  allows that the spec refuses or that leads to a state removed earlier, or *blocking* —
  no state of the round's blocking set is marked and none leaves it except to states
  removed earlier.  By induction on the rounds no controllable nonblocking sublanguage
  reaches a removed state, and the kept part is controllable and nonblocking: it is the
  supremal one (Wonham & Ramadge 1987), checked in one pass;
* **maximal** fails → a string supcon allows (its states all kept) that the loop,
  projected on the plant's events, refuses.

Ranks, events and sets are canonical (exact distances, least events, exactly the
reachable pairs), so that any single change to a certificate makes the checker reject
it — except the intervention ranking, which any valid ranking satisfies.

The certificate names the spec files and their SHA-256; states are named as the closed
loop names them (``S4.X1.trap3.wander0.budget0``), so the checker's own construction must
agree state for state (Necula's proof-carrying code, 1997, is the pattern: the producer
is untrusted, the checker is small).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import numpy as np
from scipy.sparse import csgraph, csr_matrix

from .automaton import Automaton

__all__ = ["FORMAT", "sha256", "file_entry", "verify_certificate", "check_certificate",
           "synth_certificate", "supcon_evidence", "write_certificate", "distance_to_marked",
           "acyclic_rank", "dag_rank"]

FORMAT = "des-auv-certificate/1"
npt_int = Any  # an int64 array (kept loose: numpy's typing of dijkstra is loose too)


def sha256(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def file_entry(path: str | Path) -> dict[str, str]:
    return {"path": str(path), "sha256": sha256(path)}


def distance_to_marked(aut: Automaton) -> npt_int:
    """Breadth-first distance from each state to a marked state (-1: none)."""
    n = aut.n_states
    marked = np.flatnonzero(aut.marked_mask)
    if n == 0 or marked.size == 0:
        return np.full(n, -1, dtype=np.int64)
    rev = csr_matrix((np.ones(aut.n_transitions), (aut.dst, aut.src)), shape=(n, n))
    d = csgraph.dijkstra(rev, indices=marked, min_only=True, unweighted=True)
    out = np.where(np.isfinite(d), d, -1).astype(np.int64)
    return out


def _kahn(n: int, src: npt_int, dst: npt_int) -> npt_int | None:
    """Rank per node of a directed graph: 0 on sinks, 1 + the largest successor rank
    elsewhere (the longest path to a sink); None when the graph has a cycle.  Kahn's
    algorithm (1962) on the reversed graph: a node is ranked once all its successors are,
    so one pass over the edges (no pass per level: a chain of a million is one pass)."""
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    s_order = np.argsort(src, kind="stable")
    s_ptr = np.concatenate([[0], np.cumsum(np.bincount(src, minlength=n))]).tolist()
    succ = dst[s_order].tolist()
    p_order = np.argsort(dst, kind="stable")
    p_ptr = np.concatenate([[0], np.cumsum(np.bincount(dst, minlength=n))]).tolist()
    pred = src[p_order].tolist()
    outdeg = np.bincount(src, minlength=n).tolist()
    rank = [0] * n
    todo = [q for q in range(n) if outdeg[q] == 0]
    done = 0
    while todo:
        v = todo.pop()
        done += 1
        a, b = s_ptr[v], s_ptr[v + 1]
        if b > a:
            rank[v] = 1 + max(rank[t] for t in succ[a:b])
        for k in range(p_ptr[v], p_ptr[v + 1]):
            u = pred[k]
            outdeg[u] -= 1
            if outdeg[u] == 0:
                todo.append(u)
    if done != n:
        return None
    return np.asarray(rank, dtype=np.int64)


def acyclic_rank(aut: Automaton, keep: npt_int, nodes: npt_int) -> npt_int | None:
    """A rank per state strictly decreasing along every kept transition between kept
    ``nodes`` (None: those transitions hold a cycle)."""
    use = keep & nodes[aut.src] & nodes[aut.dst]
    return _kahn(aut.n_states, aut.src[use], aut.dst[use])


def dag_rank(aut: Automaton, keep: npt_int) -> npt_int:
    """A rank per state never increasing along a kept transition, equal exactly within a
    strongly connected component of the kept transitions (the condensation's order)."""
    n = aut.n_states
    g = csr_matrix((np.ones(int(keep.sum())), (aut.src[keep], aut.dst[keep])), shape=(n, n))
    nc, comp = csgraph.connected_components(g, directed=True, connection="strong")
    cs, cd = comp[aut.src[keep]], comp[aut.dst[keep]]
    between = cs != cd
    crank = _kahn(nc, cs[between], cd[between])
    assert crank is not None  # a condensation is acyclic
    out: npt_int = crank[comp]
    return out


def _names(aut: Automaton) -> list[str]:
    return [aut.states[i] for i in range(aut.n_states)]


def _first_enabled(aut: Automaton) -> list[str | None]:
    """Per state, the least enabled event by name (None: none) — canonical, so that a
    changed entry is a wrong entry."""
    out: list[str | None] = [None] * aut.n_states
    if not aut.n_transitions:
        return out
    names = aut.events
    by_name = np.empty(aut.n_events, dtype=np.int64)
    by_name[sorted(range(aut.n_events), key=names.__getitem__)] = np.arange(aut.n_events)
    best = np.full(aut.n_states, aut.n_events, dtype=np.int64)
    np.minimum.at(best, aut.src, by_name[aut.ev])
    order = sorted(names)
    for q in np.flatnonzero(best < aut.n_events).tolist():
        out[q] = order[int(best[q])]
    return out


def _failure(p: Any) -> dict[str, Any]:
    out: dict[str, Any] = {"holds": False, "witness": list(p.witness), "state": p.state,
                           "detail": p.detail}
    if p.lasso is not None:
        out["lasso"] = {"prefix": list(p.lasso[0]), "cycle": list(p.lasso[1])}
    if isinstance(p.evidence, dict) and "loop_run" in p.evidence:
        out["loop_run"] = p.evidence["loop_run"]
        out["refused"] = p.evidence["refused"]
    return out


def verify_certificate(rep: Any, plant_path: str | Path, supervisor_path: str | Path,
                       supervisor: Any, maximal: dict[str, Any] | None = None
                       ) -> dict[str, Any]:
    """The certificate of a ``verify`` report of ``supervisor`` on the plant file;
    ``maximal`` describes the spec of ``--maximal`` (``{"file": PATH}`` or
    ``{"pattern": [...], "bound": K}``) when the report has that property."""
    loop: Automaton = rep.subject
    inputs = {"plant": file_entry(plant_path), "supervisor": file_entry(supervisor_path),
              "automaton": file_entry(supervisor.automaton_path)}
    if supervisor.transparent_reference is not None:
        inputs["reference"] = file_entry(supervisor.transparent_reference)
    verdicts: dict[str, Any] = {}
    props = rep.properties
    for name, p in props.items():
        if name == "maximal":
            if maximal is None:
                raise ValueError("a maximal verdict needs the description of its spec")
            if "file" in maximal:
                inputs["maximal"] = file_entry(maximal["file"])
            syn = p.evidence["synthesis"]
            verdicts[name] = {"holds": p.holds, "witness": list(p.witness),
                              "detail": p.detail,
                              "spec": {k: v for k, v in maximal.items() if k != "file"},
                              "supcon": {"holds": not syn.empty,
                                         **supcon_evidence(rep.plant, syn)}}
            continue
        if not p.holds:
            verdicts[name] = _failure(p)
            continue
        if name == "nonblocking":
            verdicts[name] = {"holds": True, "rank": distance_to_marked(loop).tolist()}
        elif name == "deadlock_free":
            verdicts[name] = {"holds": True, "enabled": _first_enabled(loop)}
        elif name == "livelock_bounded":
            ev = p.evidence or {}
            verdicts[name] = {"holds": True, "pattern": list(supervisor.livelock_pattern),
                              "bound": supervisor.livelock_bound,
                              "interleaved": list(supervisor.livelock_interleaved),
                              "invariant": [[q, int(m[1:]) if m != "matched" else -1]
                                            for q, m in ev.get("invariant", [])]}
        elif name == "interventions_bounded":
            verdicts[name] = {"holds": True, **_bounded_evidence(loop, p)}
        elif name == "transparent":
            verdicts[name] = {"holds": True,
                              "pairs": (p.evidence or {}).get("pairs", [])}
        else:  # admissible, reset: local, decided by the checker itself
            verdicts[name] = {"holds": True}
    return {"format": FORMAT, "command": "verify", "inputs": inputs,
            "subject": {"name": loop.name, "states": loop.n_states,
                        "transitions": loop.n_transitions},
            "states": _names(loop), "verdicts": verdicts}


def supcon_evidence(plant: Automaton, syn: Any) -> dict[str, Any]:
    """The kept and removed states of a :class:`~des_auv.algorithms.control.Synthesis`
    as (plant state, spec state) names, with ranks and (round, reason)."""
    tr = syn.trace
    if tr is None:
        raise ValueError("the synthesis carries no trace")
    p_names, s_names = plant.states, tr.spec.states
    pairs = tr.digits.tolist()
    rank = distance_to_marked(syn.supervisor).tolist()
    kept = [[p_names[pairs[i][0]], s_names[pairs[i][1]], r]
            for i, r in zip(tr.kept.tolist(), rank, strict=True)]
    E = plant.n_events
    removed = []
    cause, stage = tr.cause.tolist(), tr.stage.tolist()
    for i in np.flatnonzero(tr.cause >= 0).tolist():
        reason = "blocking" if cause[i] == E else plant.events[cause[i]]
        removed.append([p_names[pairs[i][0]], s_names[pairs[i][1]], stage[i], reason])
    return {"kept": kept, "removed": removed}


def synth_certificate(plant: Automaton, syn: Any, plant_path: str | Path,
                      spec: dict[str, Any], uncontrollable: list[str]) -> dict[str, Any]:
    """The certificate of ``synth``: the supervisor exists (or not) and is supcon.
    ``spec`` is ``{"file": PATH}`` or ``{"pattern": [...], "bound": K}``;
    ``uncontrollable`` the plant events made uncontrollable for this synthesis."""
    inputs = {"plant": file_entry(plant_path)}
    if "file" in spec:
        inputs["spec"] = file_entry(spec["file"])
    desc = {k: v for k, v in spec.items() if k != "file"}
    v = {"holds": not syn.empty, **supcon_evidence(plant, syn)}
    return {"format": FORMAT, "command": "synth", "inputs": inputs, "spec": desc,
            "uncontrollable": sorted(uncontrollable),
            "subject": {"name": syn.supervisor.name, "states": syn.supervisor.n_states,
                        "transitions": syn.supervisor.n_transitions},
            "verdicts": {"supervisor_exists": v}}


def _bounded_evidence(loop: Automaton, p: Any) -> dict[str, Any]:
    """The ranking of verify's own reading (what counts, what is progress)."""
    ev = p.evidence
    return {"counted": ev["counted"], "progress": ev["progress"],
            "rank": dag_rank(loop, ev["keep"]).tolist()}


def check_certificate(rep: Any, path: str | Path) -> dict[str, Any]:
    """The certificate of a ``check`` report of the automaton file ``path``."""
    a: Automaton = rep.automaton
    v: dict[str, Any] = {}
    if rep.blocking_count:
        w = rep.blocking[0]
        v["nonblocking"] = {"holds": False, "witness": list(w.path), "state": w.state}
    else:
        v["nonblocking"] = {"holds": True, "rank": distance_to_marked(a).tolist()}
    if rep.deadlock_count:
        w = rep.deadlocks[0]
        v["deadlock_free"] = {"holds": False, "witness": list(w.path), "state": w.state}
    else:
        v["deadlock_free"] = {"holds": True, "enabled": _first_enabled(a)}
    prog = rep.progress
    from .algorithms.reach import reachable_mask

    reach = reachable_mask(a)
    if prog is None:
        p_states = a.marked_mask.copy()
        p_events: list[str] = []
    else:
        p_states = np.zeros(a.n_states, dtype=bool)
        p_states[[a.state_index(s) for s in prog.states]] = True
        p_events = sorted(prog.events)
    keep = ~np.isin(a.ev, [a.event_index(e) for e in p_events])
    nodes = reach & ~p_states
    progress = {"events": p_events, "states": [a.states[i] for i in np.flatnonzero(
        p_states).tolist()] if prog is not None else None}
    if rep.livelock.found:
        lk = rep.livelock.livelocks[0] if rep.livelock.livelocks else None
        if lk is not None:
            v["no_livelock"] = {
                "holds": False, "progress": progress,
                "lasso": {"prefix": [a.events[e] for e in lk.prefix],
                          "cycle": [a.events[e] for e in lk.cycle.events]},
                "state": a.states[lk.cycle.states[0]]}
        else:  # found, but not enumerated within the budget: the region's witness
            v["no_livelock"] = {"holds": False, "progress": progress, "lasso": None}
    else:
        rank = acyclic_rank(a, keep, nodes)
        assert rank is not None
        v["no_livelock"] = {"holds": True, "progress": progress, "rank": rank.tolist()}
    # the evidence follows the spec file's own order of states (YAML and JSON keep it)
    return {"format": FORMAT, "command": "check", "inputs": {"automaton": file_entry(path)},
            "subject": {"name": a.name, "states": a.n_states,
                        "transitions": a.n_transitions},
            "states": None, "verdicts": v}


def write_certificate(cert: dict[str, Any], path: str | Path) -> None:
    Path(path).write_text(json.dumps(cert, separators=(",", ":")) + "\n", encoding="utf-8")

