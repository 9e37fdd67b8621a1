#!/usr/bin/env python3
"""An independent checker of des-auv certificates — the Python standard library and
PyYAML only; it imports nothing of the des-auv package (tests/test_checker.py
enforces it).

    python proofs/checker.py CERTIFICATE.json [--root DIR]

It reads the spec files the certificate names (checking their SHA-256), builds the
automaton — or the closed loop Gc ‖ F_φ ‖ detectors — by its own small code below, and
accepts or rejects every verdict, saying why.  Each check is one pass over the states
and transitions with the certificate's evidence:

* nonblocking: rank 0 exactly on marked states; every other state has a transition to a
  state ranked one less (so it reaches a marked state);
* deadlock-free: every unmarked state enables the event the certificate names;
* livelock bounded: the (state, matched length) pairs are closed under every
  transition, hold the initial pair and never the full match of pattern^(k+1);
* interventions bounded / no livelock: the rank never rises along a non-progress
  transition and falls along every counted (or, for ``check``, every) one — so no cycle
  takes one;
* transparent: the (reference state, loop state) pairs are closed under the reference's
  events, each enabled in the loop, until a detector's alarm is pending;
* admissible and reset: decided here, state by state and transition by transition;
* a failing verdict: its witness replayed here reaches a state that fails;
* supcon (``synth``, ``verify --maximal``): plant ‖ spec is built here pair by pair;
  every removed pair is justified by its round — an uncontrollable event the plant
  allows that the spec refuses or that leads to a pair removed in an earlier round, or
  a blocking set: unmarked, and left only towards pairs removed earlier — and the kept
  pairs are closed under the uncontrollable events, ranked towards a marked pair, and
  reachable; so no controllable nonblocking sublanguage reaches a removed pair and the
  kept part is one: the supremal;
* maximal: a failing witness is a string of the kept part the loop (its events outside
  the plant's hidden) refuses; a holding one is decided here, pair set by pair set.

Exit 0: accepted; 1: rejected (the reason on stderr); 2: unreadable input.
"""

from __future__ import annotations

import argparse
import gc
import hashlib
import json
import sys
from collections import deque
from operator import itemgetter
from pathlib import Path
from typing import Any

import yaml

FORMAT = "des-auv-certificate/1"


class Reject(Exception):
    """The certificate does not prove what it claims."""


# --------------------------------------------------------------------------- reading
def _read(path: Path) -> Any:
    text = path.read_text(encoding="utf-8")
    if path.suffix == ".json":
        return json.loads(text)
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return yaml.load(text, Loader=loader)  # noqa: S506 - a safe loader


class Aut:
    """An automaton: states by index, events with controllability, succ[q][e] = q'."""

    def __init__(self, name: str, states: list[str], events: dict[str, bool],
                 trans: list[tuple[str, str, str]], initial: str, marked: set[str],
                 progress: dict[str, list[str]] | None = None) -> None:
        self.name = name
        self.states = states
        self.index = {s: i for i, s in enumerate(states)}
        self.events = events  # name -> controllable
        self.succ: list[dict[str, int]] = [{} for _ in states]
        index, succ = self.index, self.succ
        try:  # name -> index in C loops (map), then one Python pass
            src = list(map(index.__getitem__, map(itemgetter(0), trans)))
            dst = list(map(index.__getitem__, map(itemgetter(2), trans)))
        except KeyError as exc:
            raise Reject(f"{name}: a transition names the unknown state {exc}") from None
        evs = list(map(itemgetter(1), trans))
        unknown = set(evs) - set(events)
        if unknown:
            raise Reject(f"{name}: transition on unknown event {sorted(unknown)[0]!r}")
        for q, e, t in zip(src, evs, dst, strict=True):
            if succ[q].setdefault(e, t) != t:
                raise Reject(f"{name}: nondeterministic at {states[q]} on {e}")
        self.initial = self.index[initial]
        self.marked = [s in marked for s in states]
        self.progress = progress


def read_spec(path: Path) -> Aut:
    d = _read(path)
    raw = d["states"]
    states = raw if all(type(s) is str for s in raw) else \
        [str(s["id"]) if isinstance(s, dict) else str(s) for s in raw]
    events = {}
    for e in d["events"]:
        if isinstance(e, dict):
            events[str(e["id"])] = bool(e.get("controllable", False))
        else:
            events[str(e)] = False
    trans = d.get("transitions") or []
    if trans and not all(type(x) is str for x in trans[0]):  # numbers as names
        trans = [(str(s), str(e), str(t)) for s, e, t in trans]
    prog = d.get("progress")
    progress = None if prog is None else {"events": [str(x) for x in prog.get("events") or []],
                                          "states": [str(x) for x in prog.get("states") or []]}
    return Aut(str(d.get("name") or path.stem), states, events, trans, str(d["initial"]),
               {str(m) for m in d.get("marked") or []}, progress)


def kmp(word: list[str], alphabet: list[str]) -> list[dict[str, int]]:
    """delta[j][a]: the longest prefix of ``word`` that is a suffix of word[:j] + a."""
    delta: list[dict[str, int]] = []
    for j in range(len(word)):
        row = {}
        for a in alphabet:
            s = word[:j] + [a]
            k = min(len(s), len(word))
            while k and s[len(s) - k:] != word[:k]:
                k -= 1
            row[a] = k
        delta.append(row)
    return delta


def matcher(word: list[str], alphabet: list[str], interleaved: list[str]
            ) -> list[dict[str, int]]:
    """delta[j][a] for the word read with ``interleaved`` events allowed between its
    letters: the sets of positions the obvious NFA can be in (each position past 0 waits
    on an interleaved event), named by their largest, which must name one set."""
    if not interleaved:
        return kmp(word, alphabet)
    inter = set(interleaved)
    start = frozenset([0])
    seen: dict[int, frozenset[int]] = {0: start}
    rows: dict[int, dict[str, int]] = {}
    queue = deque([start])
    while queue:
        cur = queue.popleft()
        row: dict[str, int] = {}
        for a in alphabet:
            nxt = frozenset([0] + [j + 1 for j in cur if j < len(word) and word[j] == a]
                            + [j for j in cur if 0 < j < len(word) and a in inter])
            top = max(nxt)
            if top in seen and seen[top] != nxt and top < len(word):
                raise Reject(f"the pattern with interleaved {sorted(inter)} has two ways "
                             f"to have matched {top} events")
            if top not in seen:
                seen[top] = nxt
                if top < len(word):
                    queue.append(nxt)
            row[a] = top
        rows[max(cur)] = row
    return [rows.get(j, {a: 0 for a in alphabet}) for j in range(len(word))]


# --------------------------------------------------------------------------- the loop
class Loop:
    """Gc ‖ F_φ ‖ detectors, built here from the supervisor spec."""

    def __init__(self, sup_path: Path, plant_path: Path | None = None) -> None:
        s = _read(sup_path)
        self.spec = s
        base = sup_path.parent
        # the plant the certificate was made on (by default the supervisor's own)
        self.files = {"supervisor": sup_path, "automaton": base / s["automaton"],
                      "plant": plant_path or base / s["plant"]}
        self.plant = read_spec(self.files["plant"])
        self.F = read_spec(self.files["automaton"])
        tr = s.get("transparent")
        self.reference = None
        if tr:
            self.files["reference"] = base / tr["reference"]
            self.reference = read_spec(self.files["reference"])
        fb = s["feedback"]
        self.feedback = fb
        self.relabel = {e: v["event"] for e, v in fb.items() if "event" in v}
        self.interventions = list(s.get("interventions") or
                                  [e for e, v in fb.items() if "detector" in v])
        internal = [e for e, v in fb.items() if v.get("internal")]
        self.reset = s.get("reset") or (internal[0] if internal else "")
        self.wake = s.get("wake") or ""
        self.components = [self._fphi()]
        outputs: dict[str, list[str]] = {}
        for e, v in fb.items():
            if "detector" in v:
                outputs.setdefault(v["detector"], []).append(e)
        sensed = {v["detector"] for v in fb.values() if "detector" in v and v.get("sensor")}
        self.detectors = s.get("detectors") or {}
        for name, d in self.detectors.items():
            if name not in outputs:
                continue
            if "count" in d:
                self.components.append(self._counter(name, d, outputs[name]))
            else:
                self.components.append(self._detector(name, d, outputs[name][0],
                                                      name in sensed))
        self.parts = [self.plant, *self.components]
        self._compose()

    def loop_event(self, e: str) -> str:
        return self.relabel.get(e, e)

    def _fphi(self) -> Aut:
        F, P = self.F, self.plant
        control = {x: set(v["enable"] if isinstance(v, dict) else v)
                   for x, v in self.spec["control"].items()}
        trans, moving = [], {x: set() for x in F.states}
        for q, row in enumerate(F.succ):
            for e, t in row.items():
                lab = self.relabel.get(e, e)
                trans.append((F.states[q], lab, F.states[t]))
                moving[F.states[q]].add(lab)
        for x in F.states:
            for pe, ctrl in P.events.items():
                if pe not in moving[x] and (not ctrl or pe in control.get(x, set())):
                    trans.append((x, pe, x))
        events = dict(P.events)
        events.update({e: c for e, c in F.events.items() if e not in self.relabel})
        return Aut(F.name, F.states, events, trans, F.states[F.initial],
                   {F.states[i] for i, m in enumerate(F.marked) if m})

    def _detector(self, name: str, d: dict[str, Any], output: str, sensor: bool) -> Aut:
        P = self.plant
        word = [str(x) for x in d["pattern"]] * int(d["bound"])
        L = len(word)
        pe = list(P.events)
        delta = matcher(word, pe, [str(x) for x in d.get("interleaved") or []])
        st = [f"{name}{j}" for j in range(L)]
        alarm, asleep = f"{name}!", f"{name}~"
        trans = []
        for j in range(L):
            for a in pe:
                t = delta[j][a]
                trans.append((st[j], a, alarm if t == L else st[t]))
        trans += [(alarm, a, alarm) for a in pe if not P.events[a]]
        for iv in self.interventions:
            if iv != output:
                trans += [(q, iv, asleep) for q in [*st, alarm, asleep]]
        trans.append((alarm, output, asleep))
        if sensor:
            trans += [(q, output, asleep) for q in st]
        trans += [(asleep, a, st[0] if a == self.wake else asleep) for a in pe]
        events = dict(P.events)
        for e in [*self.interventions, output]:
            events[e] = self.F.events[e]
        return Aut(name, [*st, alarm, asleep], events, trans, st[0], {*st, alarm, asleep})

    def _counter(self, name: str, d: dict[str, Any], outputs: list[str]) -> Aut:
        P, F = self.plant, self.F
        counted = list(dict.fromkeys(self.loop_event(str(e)) for e in d["count"]))
        resets = list(dict.fromkeys(self.loop_event(str(e)) for e in d.get("reset") or []))
        objs = dict(P.events)
        for e in [*counted, *resets]:
            if e not in objs:
                objs[e] = F.events[e]
        for o in outputs:
            objs[o] = F.events[o]
        n = int(d["bound"])
        st = [f"{name}{j}" for j in range(n)]
        alarm, spent = f"{name}!", f"{name}*"
        trans = []
        for j in range(n):
            for e in objs:
                if e in outputs:
                    continue
                if e in counted:
                    trans.append((st[j], e, alarm if j == n - 1 else st[j + 1]))
                elif e in resets:
                    trans.append((st[j], e, st[0]))
                else:
                    trans.append((st[j], e, st[j]))
        trans += [(alarm, e, alarm) for e in objs
                  if e not in outputs and e in P.events and not P.events[e]]
        trans += [(alarm, o, spent) for o in outputs]
        trans += [(spent, e, spent) for e in objs if e not in outputs]
        return Aut(name, [*st, alarm, spent], objs, trans, st[0], {*st, alarm, spent})

    def _compose(self) -> None:
        parts = self.parts
        alphabet: dict[str, bool] = {}
        for p in parts:
            for e, c in p.events.items():
                alphabet.setdefault(e, c)
        owners = {e: [k for k, p in enumerate(parts) if e in p.events] for e in alphabet}
        start = tuple(p.initial for p in parts)
        seen = {start: 0}
        tuples = [start]
        succ: list[dict[str, int]] = []
        todo = deque([start])
        while todo:
            t = todo.popleft()
            row: dict[str, int] = {}
            for e, own in owners.items():
                nxt = list(t)
                for k in own:
                    q = parts[k].succ[t[k]].get(e)
                    if q is None:
                        break
                    nxt[k] = q
                else:
                    nt = tuple(nxt)
                    if nt not in seen:
                        seen[nt] = len(tuples)
                        tuples.append(nt)
                        todo.append(nt)
                    row[e] = seen[nt]
            succ.append(row)
        self.tuples = tuples
        self.names = [".".join(parts[k].states[q] for k, q in enumerate(t)) for t in tuples]
        self.succ = succ
        self.events = alphabet
        self.marked = [all(parts[k].marked[q] for k, q in enumerate(t)) for t in tuples]
        self.initial = 0


# --------------------------------------------------------------------------- checks
def _run(succ: list[dict[str, int]], start: int, word: list[str], what: str) -> int:
    q = start
    for i, e in enumerate(word):
        nxt = succ[q].get(e)
        if nxt is None:
            raise Reject(f"{what}: the witness is not a run: event {i + 1} ({e}) is not "
                         f"enabled")
        q = nxt
    return q


def _coreachable(succ: list[dict[str, int]], marked: list[bool]) -> list[bool]:
    pred: list[list[int]] = [[] for _ in succ]
    for q, row in enumerate(succ):
        for t in row.values():
            pred[t].append(q)
    co = list(marked)
    todo = deque(q for q, m in enumerate(marked) if m)
    while todo:
        q = todo.popleft()
        for p in pred[q]:
            if not co[p]:
                co[p] = True
                todo.append(p)
    return co


def _reachable(succ: list[dict[str, int]], start: int) -> list[bool]:
    seen = [False] * len(succ)
    seen[start] = True
    todo = deque([start])
    while todo:
        q = todo.popleft()
        for t in succ[q].values():
            if not seen[t]:
                seen[t] = True
                todo.append(t)
    return seen


def check_nonblocking(v: dict[str, Any], succ: list[dict[str, int]], marked: list[bool],
                      order: list[int], reach: list[bool], names: list[str],
                      start: int) -> str:
    if v["holds"]:
        rank = v["rank"]
        if len(rank) != len(order):
            raise Reject("nonblocking: one rank per state is needed")
        mine = _mine(order, rank, len(succ))
        for q, row in enumerate(succ):
            r = mine[q]
            # the exact distance to a marked state (-1: none), so every change shows
            ranked = [mine[t] for t in row.values() if mine[t] >= 0]
            want = 0 if marked[q] else (1 + min(ranked) if ranked else -1)
            if r != want:
                raise Reject(f"nonblocking: state {names[q]} has rank {r}, its distance "
                             f"to a marked state is {want}" if want >= 0 or r >= 0 else
                             f"nonblocking: state {names[q]}: rank {r}")
            if r < 0 and reach[q]:
                raise Reject(f"nonblocking: reachable state {names[q]} cannot reach a "
                             f"marked state")
        return "every state reaches a marked state (ranks checked)"
    q = _run(succ, start, v["witness"], "nonblocking")
    if _coreachable(succ, marked)[q]:
        raise Reject(f"nonblocking: the witness reaches {names[q]}, which can reach a "
                     f"marked state")
    if v.get("state") is not None and v["state"] != names[q]:
        raise Reject(f"nonblocking: the witness reaches {names[q]}, not {v['state']}")
    return f"fails, confirmed: {names[q]} cannot reach a marked state"


def check_deadlock(v: dict[str, Any], succ: list[dict[str, int]], marked: list[bool],
                   order: list[int], reach: list[bool], names: list[str], start: int) -> str:
    if v["holds"]:
        en = _mine(order, v["enabled"], len(succ))
        for q, row in enumerate(succ):
            want = min(row) if row else None  # the least enabled event: canonical
            if en[q] != want:
                raise Reject(f"deadlock_free: {names[q]} enables {want!r} first, not "
                             f"{en[q]!r}")
            if want is None and reach[q] and not marked[q]:
                raise Reject(f"deadlock_free: {names[q]} is a deadlock")
        return "every unmarked state enables an event (checked)"
    q = _run(succ, start, v["witness"], "deadlock_free")
    if marked[q] or succ[q]:
        raise Reject(f"deadlock_free: the witness reaches {names[q]}, which is not a "
                     f"deadlock")
    if v.get("state") is not None and v["state"] != names[q]:
        raise Reject(f"deadlock_free: the witness reaches {names[q]}, not {v['state']}")
    return f"fails, confirmed: {names[q]} is a deadlock"


def check_lasso(prefix: list[str], cycle: list[str], succ: list[dict[str, int]],
                start: int, what: str, names: list[str], state: str | None) -> int:
    q = _run(succ, start, prefix, what)
    if not cycle or _run(succ, q, cycle, what) != q:
        raise Reject(f"{what}: the lasso's cycle does not return to where it starts")
    if state is not None and names[q] != state:
        raise Reject(f"{what}: the lasso's cycle starts at {names[q]}, not {state}")
    return q


def _mine(order: list[int], values: list[Any], n: int) -> list[Any]:
    if len(values) == n and (n == 0 or (order[0] == 0 and order[-1] == n - 1
                                        and order == list(range(n)))):
        return values
    out: list[Any] = [None] * n
    for i, q in enumerate(order):
        out[q] = values[i]
    return out


def check_ranked(v: dict[str, Any], succ: list[dict[str, int]], order: list[int],
                 reach: list[bool], names: list[str], progress_events: set[str],
                 counted: set[str] | None, skip_state: list[bool], what: str) -> str:
    """Never rising on non-progress transitions, falling on counted ones (all of them when
    ``counted`` is None)."""
    rank = _mine(order, v["rank"], len(succ))
    for q, row in enumerate(succ):
        if not reach[q] or skip_state[q]:
            continue
        for e, t in row.items():
            if e in progress_events or skip_state[t]:
                continue
            strict = counted is None or e in counted
            if rank[t] > rank[q] or (strict and rank[t] == rank[q]):
                raise Reject(f"{what}: {names[q]} —{e}→ {names[t]} does not "
                             f"{'fall' if strict else 'keep'} in rank "
                             f"({rank[q]} → {rank[t]})")
    return "no non-progress cycle takes " + ("one of " + ", ".join(sorted(counted))
                                             if counted is not None else "a step")


# --------------------------------------------------------------------------- check
def check_automaton_cert(cert: dict[str, Any], root: Path) -> list[str]:
    entry = cert["inputs"]["automaton"]
    path = root / entry["path"]
    _hash(path, entry)
    a = read_spec(path)
    names, succ = a.states, a.succ
    order = _order(cert, a.index)
    reach = _reachable(succ, a.initial)
    out = []
    v = cert["verdicts"]
    out.append("nonblocking: " + check_nonblocking(v["nonblocking"], succ, a.marked, order,
                                                   reach, names, a.initial))
    out.append("deadlock_free: " + check_deadlock(v["deadlock_free"], succ, a.marked,
                                                  order, reach, names, a.initial))
    lv = v["no_livelock"]
    prog = lv["progress"]
    if prog["states"] is None:
        p_states = list(a.marked)
    else:
        p_states = [False] * len(names)
        for s in prog["states"]:
            p_states[a.index[s]] = True
    p_events = set(prog["events"])
    if a.progress is not None and prog["states"] is not None and (
            set(a.progress["events"]) != p_events or
            set(a.progress["states"]) != set(prog["states"])):
        claim = " (progress as the certificate gives it, not as the spec declares it)"
    else:
        claim = ""
    if lv["holds"]:
        out.append("no_livelock: " + _longest(lv, succ, order, reach, names, p_events,
                                              p_states) + claim)
    else:
        if lv["lasso"] is None:
            raise Reject("no_livelock: a failing verdict without its lasso")
        q = check_lasso(lv["lasso"]["prefix"], lv["lasso"]["cycle"], succ, a.initial,
                        "no_livelock", names, lv.get("state"))
        p = q
        for e in lv["lasso"]["cycle"]:
            if e in p_events or p_states[p]:
                raise Reject(f"no_livelock: the cycle makes progress ({e} at {names[p]})")
            p = succ[p][e]
        out.append(f"no_livelock: fails, confirmed: a cycle without progress at {names[q]}"
                   + claim)
    return out


def _longest(v: dict[str, Any], succ: list[dict[str, int]], order: list[int],
             reach: list[bool], names: list[str], p_events: set[str],
             p_states: list[bool]) -> str:
    """The rank is the longest non-progress path from each non-progress state (0
    elsewhere): it falls along every non-progress step, so there is no such cycle."""
    rank = _mine(order, v["rank"], len(succ))
    for q, row in enumerate(succ):
        r = rank[q]
        if not reach[q] or p_states[q]:
            if r != 0:
                raise Reject(f"no_livelock: state {names[q]} has rank {r}, not 0")
            continue
        if p_events:
            nxt = [t for e, t in row.items() if e not in p_events and not p_states[t]]
        else:
            nxt = [t for t in row.values() if not p_states[t]]
        best = -1
        for t in nxt:
            rt = rank[t]
            if rt >= r:
                raise Reject(f"no_livelock: {names[q]} → {names[t]} does not fall in rank "
                             f"({r} → {rt})")
            if rt > best:
                best = rt
        if r != best + 1:
            raise Reject(f"no_livelock: state {names[q]} has rank {r}, its longest "
                         f"non-progress path is {best + 1}")
    return "no cycle without progress (ranks checked)"


def _closed_and_reachable(pairs: set[tuple[int, int]], start: tuple[int, int],
                          succ_of: Any, what: str) -> None:
    """``pairs`` holds ``start``, is closed under ``succ_of`` and holds nothing else:
    exactly the reachable pairs."""
    if start not in pairs:
        raise Reject(f"{what}: the set misses the initial pair")
    seen = {start}
    todo = deque([start])
    while todo:
        p = todo.popleft()
        for n in succ_of(p):
            if n not in pairs:
                raise Reject(f"{what}: the set is not closed at {p} → {n}")
            if n not in seen:
                seen.add(n)
                todo.append(n)
    if len(seen) != len(pairs):
        raise Reject(f"{what}: {len(pairs) - len(seen)} pair(s) of the set are not "
                     f"reachable")


def _order(cert: dict[str, Any], index: dict[str, int]) -> list[int]:
    states = cert["states"]
    if states is None:  # a check certificate: the spec file's own order
        return list(range(len(index)))
    if len(states) == len(index) and states == list(index):  # the same order: the usual
        return list(range(len(states)))
    if len(states) != len(index) or set(states) != set(index):
        extra = [s for s in states if s not in index][:1]
        missing = [s for s in index if s not in set(states)][:1]
        raise Reject("the certificate's states are not the automaton's: "
                     + (f"{extra[0]!r} is not a state" if extra else
                        f"{missing[0]!r} is missing"))
    return [index[s] for s in states]


def _hash(path: Path, entry: dict[str, str]) -> None:
    try:
        got = hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError as exc:
        raise Reject(f"cannot read {path}: {exc.strerror}") from None
    if got != entry["sha256"]:
        raise Reject(f"{path} is not the file the certificate was made for (SHA-256 "
                     f"{got[:12]}…, certificate {entry['sha256'][:12]}…)")


# --------------------------------------------------------------------------- verify
def check_verify_cert(cert: dict[str, Any], root: Path) -> list[str]:
    ins = cert["inputs"]
    sup_path = root / ins["supervisor"]["path"]
    _hash(sup_path, ins["supervisor"])
    plant_path = root / ins["plant"]["path"]
    L = Loop(sup_path, plant_path)
    for key in ("plant", "automaton", "reference"):
        if key in L.files and key != "supervisor":
            if key not in ins:
                raise Reject(f"the certificate does not name the {key} file")
            if Path(L.files[key]).resolve() != (root / ins[key]["path"]).resolve():
                raise Reject(f"the supervisor's {key} is {L.files[key]}, the certificate "
                             f"names {ins[key]['path']}")
            _hash(L.files[key], ins[key])
    names, succ, marked = L.names, L.succ, L.marked
    index = {s: i for i, s in enumerate(names)}
    order = _order(cert, index)
    reach = [True] * len(names)  # built from the initial state: all reachable
    v = cert["verdicts"]
    P = L.plant
    out = []
    # admissible: every uncontrollable event the plant enables, the loop enables
    bad = None
    for q, t in enumerate(L.tuples):
        for e, ctrl in P.events.items():
            if not ctrl and e in P.succ[t[0]] and e not in succ[q]:
                bad = (q, e)
                break
        if bad:
            break
    out.append("admissible: " + _agree(v["admissible"], bad is None, "admissible",
                                       lambda: _admissible_witness(v["admissible"], L)))
    out.append("nonblocking: " + check_nonblocking(v["nonblocking"], succ, marked, order,
                                                   reach, names, 0))
    out.append("deadlock_free: " + check_deadlock(v["deadlock_free"], succ, marked, order,
                                                  reach, names, 0))
    out.append("livelock_bounded: " + _livelock(v["livelock_bounded"], L, order))
    out.append("reset: " + _agree(v["reset"], _reset_violation(L) is None, "reset",
                                  lambda: "fails, confirmed"))
    out.append("interventions_bounded: " + _bounded(v["interventions_bounded"], L, order))
    if "transparent" in v:
        out.append("transparent: " + _transparent(v["transparent"], L))
    if "maximal" in v:
        out.append("maximal: " + _maximal(v["maximal"], L, cert, root))
    known = {"admissible", "nonblocking", "deadlock_free", "livelock_bounded", "reset",
             "interventions_bounded", "transparent", "maximal"}
    unknown = sorted(set(v) - known)
    if unknown:
        raise Reject(f"no way to check the verdict {unknown[0]!r}")
    return out


def _agree(v: dict[str, Any], holds_here: bool, what: str, confirm: Any) -> str:
    if v["holds"] != holds_here:
        raise Reject(f"{what}: the certificate says it {'holds' if v['holds'] else 'fails'}; "
                     f"decided here, it {'holds' if holds_here else 'fails'}")
    return "holds (decided here, state by state)" if holds_here else str(confirm())


def _admissible_witness(v: dict[str, Any], L: Loop) -> str:
    w = v["witness"]
    q = _run(L.succ, 0, w[:-1], "admissible")
    e = w[-1]
    P = L.plant
    if P.events.get(e, True) or e not in P.succ[L.tuples[q][0]] or e in L.succ[q]:
        raise Reject(f"admissible: {e} is not an uncontrollable event refused at "
                     f"{L.names[q]}")
    return f"fails, confirmed: {e} is refused at {L.names[q]}"


def _reset_violation(L: Loop) -> tuple[int, str] | None:
    F = L.F  # F's own event names (F_φ relabels those raised by plant events)
    fk = 1
    reset_states = {q for q, row in enumerate(F.succ) if L.reset in row}
    reset_ev = L.loop_event(L.reset)
    det_parts = [(k, p) for k, p in enumerate(L.parts) if k >= 2]
    counters = {n for n, d in L.detectors.items() if "count" in d}
    for q, row in enumerate(L.succ):
        tq = L.tuples[q]
        for e, t in row.items():
            tt = L.tuples[t]
            if tq[fk] not in reset_states and tt[fk] in reset_states:
                if tt[0] != L.plant.initial:
                    return (q, e)
                for k, p in det_parts:
                    if p.name not in counters and p.states[tt[k]] != f"{p.name}0":
                        return (q, e)
            if e == reset_ev and tt[fk] != F.initial:
                return (q, e)
    return None


def _livelock(v: dict[str, Any], L: Loop, order: list[int]) -> str:
    lv = L.spec["livelock"]
    pattern, bound = [str(x) for x in lv["pattern"]], int(lv["bound"])
    interleaved = [str(x) for x in lv.get("interleaved") or []]
    word = pattern * (bound + 1)
    full = len(word)
    ev = list(L.events)
    delta = matcher(word, ev, interleaved)
    plant_ev, iv = set(L.plant.events), set(L.interventions)

    def step(j: int, a: str) -> int:
        if a not in plant_ev and a not in iv:
            return j  # the supervisor's bookkeeping does not break a repetition
        if a in iv:
            return 0
        return delta[j][a]

    if v["holds"]:
        if v.get("pattern") != pattern or v.get("bound") != bound or \
                (v.get("interleaved") or []) != interleaved:
            raise Reject("livelock_bounded: the certificate's pattern, bound or interleaved "
                         "events are not the spec's")
        inv = {(order[q], j) for q, j in v["invariant"]}
        if len(inv) != len(v["invariant"]):
            raise Reject("livelock_bounded: the invariant lists a pair twice")
        for q, j in inv:
            if j < 0 or j >= full:
                raise Reject(f"livelock_bounded: the invariant holds a full match at "
                             f"{L.names[q]}")

        def nxt(p: tuple[int, int]) -> list[tuple[int, int]]:
            return [(t, step(p[1], a)) for a, t in L.succ[p[0]].items()]

        _closed_and_reachable(inv, (0, 0), nxt, "livelock_bounded")
        return f"no run holds ({' '.join(pattern)})^{bound + 1} without an intervention " \
               f"(invariant of {len(inv)} pairs checked)"
    q, j = 0, 0
    for i, a in enumerate(v["witness"]):
        nq = L.succ[q].get(a)
        if nq is None:
            raise Reject(f"livelock_bounded: witness event {i + 1} ({a}) is not enabled")
        q, j = nq, step(j, a)
        if j == full:
            return f"fails, confirmed: the pattern repeats {bound + 1}× at {L.names[q]}"
    raise Reject("livelock_bounded: the witness does not complete the pattern")


def _progress(L: Loop) -> tuple[set[str], set[str]]:
    s = L.spec.get("interventions_bounded") or {}
    counted = {L.loop_event(str(e)) for e in s.get("count") or L.interventions}
    declared = [str(e) for e in s["progress"]] if "progress" in s else (
        L.plant.progress["events"] if L.plant.progress else [])
    progress = {e for e in declared if e in L.events and e not in L.F.events
                and not L.plant.events.get(e, False)}
    return {e for e in counted if e in L.events}, progress


def _bounded(v: dict[str, Any], L: Loop, order: list[int]) -> str:
    counted, progress = _progress(L)
    if v["holds"]:
        return check_ranked(v, L.succ, order, [True] * len(L.succ), L.names, progress,
                            counted, [False] * len(L.succ), "interventions_bounded")
    lasso = v.get("lasso")
    if not lasso:
        raise Reject("interventions_bounded: a failing verdict without its lasso")
    q = check_lasso(lasso["prefix"], lasso["cycle"], L.succ, 0, "interventions_bounded",
                    L.names, v.get("state"))
    if not any(e in counted for e in lasso["cycle"]):
        raise Reject("interventions_bounded: the cycle takes no counted event")
    if any(e in progress for e in lasso["cycle"]):
        raise Reject("interventions_bounded: the cycle makes progress")
    return f"fails, confirmed: an intervention cycle without progress at {L.names[q]}"


def _taking_over(L: Loop) -> list[bool]:
    alarms = [(k, p.index.get(f"{p.name}!")) for k, p in enumerate(L.parts)
              if k >= 2 and p.name in L.detectors]
    return [any(a is not None and t[k] == a for k, a in alarms) for t in L.tuples]


def _transparent(v: dict[str, Any], L: Loop) -> str:
    R = L.reference or L.plant
    over = _taking_over(L)
    iv = set(L.interventions)
    alone = [e for e in L.events if e not in R.events and e not in iv]
    index = {s: i for i, s in enumerate(L.names)}
    if v["holds"]:
        try:
            pairs = {(R.index[r], index[q]) for r, q in v["pairs"]}
        except KeyError as exc:
            raise Reject(f"transparent: the pairs name an unknown state {exc}") from None
        if len(pairs) != len(v["pairs"]):
            raise Reject("transparent: a pair is listed twice")
        for r, q in pairs:
            if over[q]:
                continue
            for e in R.succ[r]:
                if e not in L.succ[q]:
                    raise Reject(f"transparent: {L.names[q]} refuses {e}, which "
                                 f"{R.name} allows at {R.states[r]}")

        def nxt(p: tuple[int, int]) -> list[tuple[int, int]]:
            r, q = p
            if over[q]:
                return []
            out = [(r2, L.succ[q][e]) for e, r2 in R.succ[r].items()]
            out += [(r, L.succ[q][e]) for e in alone if e in L.succ[q]]
            return out

        _closed_and_reachable(pairs, (R.initial, 0), nxt, "transparent")
        return f"the loop allows every string of {R.name} while idle ({len(pairs)} pairs " \
               f"checked)"
    run, refused = v["loop_run"], v["refused"]
    q, r = 0, R.initial
    for i, e in enumerate(run):
        if over[q]:
            raise Reject("transparent: the witness passes a state where M takes over")
        nq = L.succ[q].get(e)
        if nq is None:
            raise Reject(f"transparent: event {i + 1} ({e}) of the loop's run is not "
                         f"enabled")
        if e in R.events:
            r2 = R.succ[r].get(e)
            if r2 is None:
                raise Reject(f"transparent: {e} is not a step of {R.name}")
            r = r2
        elif e not in alone:
            raise Reject(f"transparent: the run takes the intervention {e}")
        q = nq
    if over[q] or refused not in R.succ[r] or refused in L.succ[q]:
        raise Reject(f"transparent: {refused} is not refused at {L.names[q]} while idle")
    return f"fails, confirmed: {L.names[q]} refuses {refused}"


# --------------------------------------------------------------------------- supcon
def pattern_spec(plant: Aut, pattern: list[str], bound: int,
                 interleaved: list[str] | None = None) -> Aut:
    """Every string without pattern^(bound+1): states c0 … c(L-1), the length matched."""
    if not pattern or bound < 1 or any(e not in plant.events for e in pattern):
        raise Reject(f"the spec's pattern {pattern} or bound {bound} is not one of "
                     f"{plant.name}'s events / at least 1")
    word = pattern * (bound + 1)
    L = len(word)
    names = list(plant.events)
    delta = matcher(word, names, interleaved or [])
    st = [f"c{j}" for j in range(L)]
    trans = [(st[j], a, st[delta[j][a]]) for j in range(L) for a in names
             if delta[j][a] < L]
    return Aut("pattern spec", st, dict(plant.events), trans, "c0", set(st))


def _spec_of(desc: dict[str, Any], plant: Aut, files: dict[str, Any], root: Path,
             key: str) -> Aut:
    if "pattern" in desc:
        return pattern_spec(plant, [str(e) for e in desc["pattern"]], int(desc["bound"]),
                            [str(e) for e in desc.get("interleaved") or []])
    if key not in files:
        raise Reject("the spec is neither a pattern nor a file the certificate names")
    path = root / files[key]["path"]
    _hash(path, files[key])
    spec = read_spec(path)
    extra = sorted(set(spec.events) - set(plant.events))
    if extra:
        raise Reject(f"the spec uses {extra[0]!r}, which the plant does not have")
    return spec


def check_supcon(v: dict[str, Any], P: Aut, S: Aut) -> tuple[str, dict[tuple[int, int], int]]:
    """Check that ``kept`` is supcon(P, S) and ``removed`` why nothing else is; the kept
    pairs and their ranks are returned."""
    def pair(p: str, q: str) -> tuple[int, int]:
        if p not in P.index or q not in S.index:
            raise Reject(f"supcon: ({p}, {q}) is not a state of {P.name} ‖ spec")
        return P.index[p], S.index[q]

    def step(x: tuple[int, int], e: str) -> tuple[int, int] | None:
        """The product's successor; None where the plant does not move; (p', -1) where
        the plant moves and the spec refuses."""
        t = P.succ[x[0]].get(e)
        if t is None:
            return None
        if e not in S.events:
            return t, x[1]
        u = S.succ[x[1]].get(e)
        return (t, -1) if u is None else (t, u)

    def shown(x: tuple[int, int]) -> str:
        return f"({P.states[x[0]]}, {S.states[x[1]]})"

    kept: dict[tuple[int, int], int] = {}
    for p, q, r in v["kept"]:
        x = pair(p, q)
        if x in kept:
            raise Reject(f"supcon: {shown(x)} is kept twice")
        kept[x] = int(r)
    removed: dict[tuple[int, int], tuple[int, str]] = {}
    for p, q, stage, why in v["removed"]:
        x = pair(p, q)
        if x in kept or x in removed:
            raise Reject(f"supcon: {shown(x)} is listed twice")
        removed[x] = (int(stage), str(why))
    marked = {x: P.marked[x[0]] and S.marked[x[1]] for x in [*kept, *removed]}
    for x, (stage, why) in removed.items():
        if why == "blocking":
            if marked[x]:
                raise Reject(f"supcon: {shown(x)} is marked, yet removed as blocking")
            for e in P.succ[x[0]]:
                y = step(x, e)
                if y is None or y[1] < 0:
                    continue
                r = removed.get(y)
                if r is None or not (r[0] < stage or (r[0] == stage and r[1] == "blocking")):
                    raise Reject(f"supcon: {shown(x)}, removed as blocking in round {stage}, "
                                 f"leads by {e} to {shown(y)}, which is not removed before "
                                 f"it or with it")
        else:
            if P.events.get(why, True):
                raise Reject(f"supcon: {shown(x)} is removed for {why!r}, which is not an "
                             f"uncontrollable event of {P.name}")
            y = step(x, why)
            if y is None:
                raise Reject(f"supcon: {shown(x)} is removed for {why}, which {P.name} does "
                             f"not allow there")
            if y[1] >= 0 and not (y in removed and removed[y][0] < stage):
                raise Reject(f"supcon: {shown(x)} is removed for {why}, which leads to "
                             f"{shown(y)}, not removed in an earlier round")
    start = (P.initial, S.initial)
    if v["holds"] != (start in kept):
        where = "removed" if start in removed else "kept" if start in kept else "unlisted"
        raise Reject("supcon: the certificate says the supervisor "
                     f"{'exists' if v['holds'] else 'is empty'}, yet the initial pair is "
                     f"{where}")
    if not v["holds"]:
        if kept:
            raise Reject("supcon: an empty supervisor keeps no state")
        if start not in removed:
            raise Reject("supcon: the initial pair's removal is not justified")
        return (f"fails, confirmed: the initial pair is removed "
                f"({removed[start][1]}, round {removed[start][0]}), every removal "
                f"justified ({len(removed)}): no controllable nonblocking supervisor"), kept
    seen = {start}
    todo = deque([start])
    while todo:
        x = todo.popleft()
        r = kept[x]
        best = None
        for e, ctrl in P.events.items():
            y = step(x, e)
            if y is None:
                continue
            if y[1] < 0 or y not in kept:
                if not ctrl:
                    raise Reject(f"supcon: kept {shown(x)} lets the plant do the "
                                 f"uncontrollable {e} to a state that is not kept")
                if y[1] >= 0 and y not in removed:
                    raise Reject(f"supcon: {shown(y)}, after kept {shown(x)} by {e}, is "
                                 f"neither kept nor removed")
                continue
            best = kept[y] if best is None else min(best, kept[y])
            if y not in seen:
                seen.add(y)
                todo.append(y)
        want = 0 if marked[x] else (-1 if best is None or best < 0 else best + 1)
        if r != want:
            raise Reject(f"supcon: kept {shown(x)} has rank {r}; its distance to a marked "
                         f"kept state is {want}")
    if len(seen) != len(kept):
        extra = next(x for x in kept if x not in seen)
        raise Reject(f"supcon: kept {shown(extra)} is not reachable within the kept states")
    if any(r < 0 for r in kept.values()):
        raise Reject("supcon: a kept state reaches no marked state")
    return (f"holds, checked: {len(kept)} states kept (controllable, nonblocking), "
            f"{len(removed)} removals justified round by round: the supremal"), kept


def _partition(cert: dict[str, Any], P: Aut) -> None:
    for e in cert.get("uncontrollable") or []:
        if e not in P.events:
            raise Reject(f"{P.name} has no event {e!r} to make uncontrollable")
        P.events[e] = False


def check_synth_cert(cert: dict[str, Any], root: Path) -> list[str]:
    ins = cert["inputs"]
    path = root / ins["plant"]["path"]
    _hash(path, ins["plant"])
    P = read_spec(path)
    _partition(cert, P)
    S = _spec_of(cert["spec"], P, ins, root, "spec")
    msg, kept = check_supcon(cert["verdicts"]["supervisor_exists"], P, S)
    if len(kept) != cert["subject"]["states"]:
        raise Reject(f"the supervisor has {len(kept)} states here, the certificate says "
                     f"{cert['subject']['states']}")
    return ["supervisor_exists: " + msg]


def _maximal(v: dict[str, Any], L: Loop, cert: dict[str, Any], root: Path) -> str:
    """Does the loop, seen on the plant's events, allow all supcon(plant, spec) allows?"""
    P = L.plant
    S = _spec_of(v["spec"], P, cert["inputs"], root, "maximal")
    msg, kept = check_supcon(v["supcon"], P, S)
    hidden = [e for e in L.events if e not in P.events]

    def closure(qs: set[int]) -> frozenset[int]:
        out, todo = set(qs), list(qs)
        while todo:
            q = todo.pop()
            for e in hidden:
                t = L.succ[q].get(e)
                if t is not None and t not in out:
                    out.add(t)
                    todo.append(t)
        return frozenset(out)

    def after(qs: frozenset[int], e: str) -> frozenset[int]:
        return closure({L.succ[q][e] for q in qs if e in L.succ[q]})

    def sup_step(x: tuple[int, int], e: str) -> tuple[int, int] | None:
        t = P.succ[x[0]].get(e)
        if t is None:
            return None
        u = S.succ[x[1]].get(e) if e in S.events else x[1]
        return None if u is None or (t, u) not in kept else (t, u)

    if not kept:
        if v["holds"]:
            return "holds, checked: supcon is empty, so the loop allows all it allows"
        raise Reject("maximal: supcon is empty, so nothing it allows can be refused")
    start = (P.initial, S.initial)
    if not v["holds"]:
        w = [str(e) for e in v["witness"]]
        if not w:
            raise Reject("maximal: a failing verdict needs a witness string")
        x: tuple[int, int] | None = start
        qs = closure({L.initial})
        for i, e in enumerate(w):
            x = sup_step(x, e) if x is not None else None
            if x is None:
                raise Reject(f"maximal: supcon does not allow the witness (event {i + 1}, "
                             f"{e})")
            qs = after(qs, e)
            if not qs and i < len(w) - 1:
                raise Reject(f"maximal: the loop refuses the witness before its last event "
                             f"(at event {i + 1}, {e})")
        if qs:
            raise Reject(f"maximal: the loop allows the witness {' '.join(w)}")
        return (f"fails, confirmed: supcon allows {' '.join(w)}, the loop refuses "
                f"{w[-1]} (supcon {msg.split(': ', 1)[1]})")
    seen = {(start, closure({L.initial}))}
    todo = deque(seen)
    while todo:
        x, qs = todo.popleft()
        for e in P.events:
            y = sup_step(x, e)
            if y is None:
                continue
            nq = after(qs, e)
            if not nq:
                raise Reject(f"maximal: the certificate says it holds; here supcon allows "
                             f"{e} at ({P.states[y[0]]}, …) and the loop refuses it")
            if (y, nq) not in seen:
                seen.add((y, nq))
                todo.append((y, nq))
    return f"holds, checked: {len(seen)} (supcon state, loop states) pairs ({msg})"


# --------------------------------------------------------------------------- main
def check_certificate(cert: dict[str, Any], root: Path) -> list[str]:
    """The checker's findings, one line per verdict; raises Reject."""
    if cert.get("format") != FORMAT:
        raise Reject(f"not a certificate of format {FORMAT}")
    try:
        if cert["command"] == "check":
            return check_automaton_cert(cert, root)
        if cert["command"] == "verify":
            return check_verify_cert(cert, root)
        if cert["command"] == "synth":
            return check_synth_cert(cert, root)
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        raise Reject(f"malformed certificate or spec ({type(exc).__name__}: {exc})") from None
    raise Reject(f"unknown command {cert['command']!r}")


def main(argv: list[str] | None = None) -> int:
    # Millions of small lists (a spec's transitions) make the cyclic collector run again
    # and again while nothing cyclic is made: a short-lived checker goes without it
    # (reading a million-state spec: 0.6 s instead of 2.5 s).
    gc.disable()
    ap = argparse.ArgumentParser(description="Check a des-auv certificate independently.")
    ap.add_argument("certificate")
    ap.add_argument("--root", default=".", help="the folder the spec paths start from")
    ap.add_argument("-q", "--quiet", action="store_true")
    a = ap.parse_args(argv)
    try:
        cert = json.loads(Path(a.certificate).read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        sys.stderr.write(f"error: {a.certificate}: {exc}\n")
        return 2
    try:
        lines = check_certificate(cert, Path(a.root))
    except Reject as exc:
        sys.stderr.write(f"REJECTED {a.certificate}: {exc}\n")
        return 1
    if not a.quiet:
        sys.stdout.write(f"ACCEPTED {a.certificate} ({cert['subject']['name']}, "
                         f"{cert['subject']['states']} states)\n")
        sys.stdout.writelines(f"  {line}\n" for line in lines)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
