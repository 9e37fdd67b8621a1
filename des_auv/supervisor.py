"""The supervisor M = (F, φ) as data, its history detectors, and the closed loop M/Gc.

Xu & Feng (2009), §IV, Fig. 7: F is an automaton driven by *event feedback* from the
controlled automaton Gc; φ maps each state of F to a control pattern γ — the
controllable events of Gc it enables.  The paper leaves open what raises each σm and
how F knows "the cycle has repeated"; a supervisor spec (``specs/M.yaml``) declares it:

* ``control``: φ, per state of F, the controllable events of Gc it enables
  (uncontrollable events are never disabled);
* ``feedback``: for each event of F, what raises it — a Gc event (F then moves in the
  same step as Gc, so the loop shows the Gc event), a history detector's alarm, or F
  itself (``internal``);
* ``detectors``: history the state of Gc does not hold, each generated from an event
  pattern and a bound k — a Knuth–Morris–Pratt matcher of pattern^k
  (:mod:`des_auv.algorithms.patterns`).  A detector counts while M is idle; at the k-th
  repetition it raises its alarm and, until F takes it, M enables no controllable event
  (the alarm is urgent).  Any intervention puts every detector to sleep; the plant's
  ``wake`` event (the new path, Σ01) wakes them with their history cleared;
* ``livelock``: the property to verify — no run holds pattern^(k+1) without an
  intervention.

The closed loop is the synchronous composition Gc ‖ F_φ ‖ D1 ‖ D2 …, where F_φ is F with
its event-triggered transitions relabelled by their Gc events and, at each state x,
self-loops on the uncontrollable events and on φ(x).  It is an ordinary Automaton.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .algorithms.compose import component_states, parallel
from .algorithms.patterns import kmp_delta
from .automaton import Automaton, Event, State
from .errors import DesError
from .io.located import Checker, LocatedMap, line_of, load_located, read_text
from .limits import MAX_PATTERN_WORD, MAX_YAML_BYTES

__all__ = ["Detector", "Feedback", "SupervisorSpec", "load_supervisor", "detector_automaton",
           "closed_loop", "supervised_plant", "disabled_events"]


@dataclass(frozen=True)
class Detector:
    name: str
    pattern: tuple[str, ...]
    bound: int
    reason: str = ""


@dataclass(frozen=True)
class Feedback:
    kind: str  # "event", "detector", "sensor" or "internal"
    source: str = ""  # the Gc event, the detector or the sensor condition's name
    reason: str = ""
    sensor: str = ""  # a detector's alternative: a sensor condition that raises it too


@dataclass
class SupervisorSpec:
    name: str
    automaton: Automaton  # F
    control: dict[str, frozenset[str]]  # φ
    feedback: dict[str, Feedback]
    detectors: dict[str, Detector]
    livelock_pattern: tuple[str, ...]
    livelock_bound: int
    interventions: tuple[str, ...]
    reset_event: str
    wake_event: str
    plant_path: Path | None = None
    path: Path | None = None
    reasons: dict[str, str] = field(default_factory=dict)
    lines: dict[str, int] = field(default_factory=dict)

    def where(self, key: str) -> str:
        if self.path is None:
            return ""
        line = self.lines.get(key)
        return f"{self.path}:{line}: " if line else f"{self.path}: "


# --------------------------------------------------------------------------- loading
_TOP = ("name", "description", "plant", "automaton", "control", "feedback", "detectors",
        "livelock", "interventions", "reset", "wake")
FEEDBACK_KINDS = ("event", "detector", "internal", "sensor")


def _control(ck: Checker, doc: LocatedMap, F: Automaton, lines: dict[str, int],
             reasons: dict[str, str]) -> dict[str, frozenset[str]]:
    """φ: per state of F, the controllable events it enables (every state needs one)."""
    cmap = ck.mapping(doc, "control", "control")
    control: dict[str, frozenset[str]] = {}
    for x, v in cmap.items():
        if not F.has_state(x):
            raise ck.fail(cmap, f"control names {x!r}, which is not a state of {F.name}", x)
        if isinstance(v, LocatedMap):
            ck.keys(v, ("enable", "reason"), ("enable",), f"control of {x}")
            control[x] = frozenset(ck.names(v, "enable", f"control.{x}.enable"))
            if "reason" in v:
                reasons[f"control.{x}"] = ck.string(v, "reason", f"control.{x}.reason")
        else:
            control[x] = frozenset(ck.names(cmap, x, f"control.{x}"))
        lines[f"control.{x}"] = line_of(cmap, x) or cmap.line
    for x in F.states:
        if x not in control:
            raise ck.fail(cmap.line, f"control has no entry for state {x!r} of {F.name}")
    return control


def _feedback(ck: Checker, doc: LocatedMap, F: Automaton, lines: dict[str, int]
              ) -> dict[str, Feedback]:
    """What raises each event of F: a plant event, a detector (maybe with a sensor), a
    sensor, or F itself."""
    fmap = ck.mapping(doc, "feedback", "feedback")
    feedback: dict[str, Feedback] = {}
    for ev, v in fmap.items():
        if ev not in F.events:
            raise ck.fail(fmap, f"feedback names {ev!r}, which is not an event of {F.name}", ev)
        v = ck.mapping(fmap, ev, f"feedback.{ev}", (*FEEDBACK_KINDS, "reason"))
        kinds = [k for k in ("event", "detector", "internal") if k in v]
        also = ck.string(v, "sensor", f"feedback.{ev}.sensor") if "sensor" in v else ""
        if not kinds and also:
            kinds = ["sensor"]
        elif also and kinds != ["detector"]:
            raise ck.fail(fmap, f"feedback of {ev}: a sensor may only accompany a detector", ev)
        if len(kinds) != 1:
            raise ck.fail(fmap, f"feedback of {ev} needs exactly one of event, detector, "
                                f"sensor, internal", ev)
        kind = kinds[0]
        src = "" if kind == "internal" else also if kind == "sensor" else \
            ck.string(v, kind, f"feedback.{ev}.{kind}")
        reason = ck.string(v, "reason", f"feedback.{ev}.reason") if "reason" in v else ""
        feedback[ev] = Feedback(kind, src, reason, also if kind == "detector" else "")
        lines[f"feedback.{ev}"] = line_of(fmap, ev) or fmap.line
    for ev in F.events:
        if ev not in feedback:
            raise ck.fail(fmap.line, f"feedback does not say what raises {ev!r}")
    return feedback


def _pattern_bound(ck: Checker, m: LocatedMap, what: str) -> tuple[tuple[str, ...], int]:
    ck.keys(m, ("pattern", "bound", "reason"), ("pattern", "bound"), what)
    pattern = tuple(ck.names(m, "pattern", f"{what}: pattern"))
    if not pattern:
        raise ck.fail(m, f"{what}: the pattern is empty", "pattern")
    bound = ck.integer(m, "bound", f"{what}: bound", lo=1)
    if len(pattern) * (bound + 1) > MAX_PATTERN_WORD:
        raise ck.fail(m, f"{what}: a pattern of {len(pattern)} events repeated {bound} times "
                         f"is longer than the limit of {MAX_PATTERN_WORD:,} events", "bound")
    return pattern, bound


def _detectors(ck: Checker, doc: LocatedMap, lines: dict[str, int]) -> dict[str, Detector]:
    out: dict[str, Detector] = {}
    if "detectors" not in doc:
        return out
    dmap = ck.mapping(doc, "detectors", "detectors")
    for dn, v in dmap.items():
        v = ck.mapping(dmap, dn, f"detector {dn}")
        pattern, bound = _pattern_bound(ck, v, f"detector {dn}")
        reason = ck.string(v, "reason", f"detector {dn} reason") if "reason" in v else ""
        out[dn] = Detector(dn, pattern, bound, reason)
        lines[f"detectors.{dn}"] = line_of(dmap, dn) or dmap.line
    return out


def load_supervisor(path: str | Path) -> SupervisorSpec:
    """Read a supervisor spec (YAML); ``automaton`` and ``plant`` are paths relative to it
    (a bare name such as ``M`` is the packaged spec)."""
    from .io import load
    from .resources import resolve_input

    p = Path(resolve_input(str(path)))
    text = read_text(p, MAX_YAML_BYTES)
    doc = load_located(text, str(p), "the supervisor spec", _TOP,
                       ("automaton", "control", "feedback", "livelock"))
    ck = Checker(str(p))
    F = load(p.parent / ck.string(doc, "automaton", "automaton"))
    lines: dict[str, int] = {k: doc.lines[k] for k in doc}
    reasons: dict[str, str] = {}
    control = _control(ck, doc, F, lines, reasons)
    feedback = _feedback(ck, doc, F, lines)
    detectors = _detectors(ck, doc, lines)
    for ev, fb in feedback.items():
        if fb.kind == "detector" and fb.source not in detectors:
            raise ck.fail(lines[f"feedback.{ev}"], f"feedback of {ev} names unknown detector "
                                                   f"{fb.source!r}")
    lv = ck.mapping(doc, "livelock", "livelock")
    pattern, bound = _pattern_bound(ck, lv, "livelock")
    interventions = (tuple(ck.names(doc, "interventions", "interventions"))
                     if "interventions" in doc else
                     tuple(e for e, fb in feedback.items() if fb.kind == "detector"))
    for e in interventions:
        if e not in F.events:
            raise ck.fail(doc, f"intervention {e!r} is not an event of {F.name}",
                          "interventions")
    internal = [e for e, fb in feedback.items() if fb.kind == "internal"]
    reset = ck.string(doc, "reset", "reset") if "reset" in doc else (
        internal[0] if internal else "")
    if reset and reset not in F.events:
        raise ck.fail(doc, f"reset event {reset!r} is not an event of {F.name}", "reset")
    wake = ck.string(doc, "wake", "wake") if "wake" in doc else ""
    plant_path = p.parent / ck.string(doc, "plant", "plant") if "plant" in doc else None
    return SupervisorSpec(
        name=ck.string(doc, "name", "name") if "name" in doc else p.stem, automaton=F,
        control=control, feedback=feedback, detectors=detectors, livelock_pattern=pattern,
        livelock_bound=bound, interventions=interventions, reset_event=reset,
        wake_event=wake, plant_path=plant_path, path=p, reasons=reasons, lines=lines,
    )


# --------------------------------------------------------------------------- building
def _check_against(plant: Automaton, sup: SupervisorSpec) -> None:
    F = sup.automaton
    for x, evs in sup.control.items():
        for e in evs:
            if e not in plant.events:
                raise DesError(f"{sup.where('control.' + x)}control of {x} enables {e!r}, "
                               f"which is not an event of {plant.name}")
            if not plant.event(e).controllable:
                raise DesError(f"{sup.where('control.' + x)}control of {x} lists {e!r}, which "
                               f"is uncontrollable in {plant.name}: it is never disabled")
    for ev, fb in sup.feedback.items():
        if fb.kind == "event":
            if fb.source not in plant.events:
                raise DesError(f"{sup.where('feedback.' + ev)}feedback of {ev} names "
                               f"{fb.source!r}, which is not an event of {plant.name}")
            for s, e, _ in F.transitions:
                if e == ev and plant.event(fb.source).controllable and \
                        fb.source not in sup.control[s]:
                    raise DesError(f"{sup.where('feedback.' + ev)}{ev} is raised by "
                                   f"{fb.source} in state {s}, but control of {s} does not "
                                   f"enable {fb.source}")
    for d in sup.detectors.values():
        for e in d.pattern:
            if e not in plant.events:
                raise DesError(f"{sup.where('detectors.' + d.name)}detector {d.name}: "
                               f"pattern event {e!r} is not an event of {plant.name}")
    if sup.wake_event and sup.wake_event not in plant.events:
        raise DesError(f"{sup.where('wake')}wake event {sup.wake_event!r} is not an event of "
                       f"{plant.name}")
    for e in sup.livelock_pattern:
        if e not in plant.events:
            raise DesError(f"{sup.where('livelock')}livelock pattern event {e!r} is not an "
                           f"event of {plant.name}")


def detector_automaton(plant: Automaton, det: Detector, output: Event,
                       interventions: list[Event], wake: str | None,
                       sensor: bool = False) -> Automaton:
    """The history detector: counts pattern^bound in the plant's events while awake.

    States ``{name}0 … {name}{L-1}`` (matched so far), ``{name}!`` (alarm: raise
    ``output``; only uncontrollable plant events meanwhile) and ``{name}~`` (asleep after
    an intervention, until the plant event ``wake`` clears and restarts it).  Every state
    is marked: a detector observes, it does not decide what is finished.  With a
    ``sensor`` alternative the output may also come from any awake state (the sensor
    condition is not a function of the history, so the model lets it occur at any time).
    """
    word = list(det.pattern) * det.bound
    L = len(word)
    pe = plant.events
    delta = kmp_delta(word, pe)
    st = [f"{det.name}{j}" for j in range(L)]
    alarm, asleep = f"{det.name}!", f"{det.name}~"
    trans: list[tuple[str, str, str]] = []
    for j in range(L):
        for a in pe:
            t = delta[j][a]
            trans.append((st[j], a, alarm if t == L else st[t]))
    trans.extend((alarm, a, alarm) for a in pe if not plant.event(a).controllable)
    # Another detector's alarm (an intervention) puts this one to sleep; its own output
    # can only come from its alarm.
    for iv in interventions:
        if iv.name == output.name:
            continue
        trans.extend((s, iv.name, asleep) for s in [*st, alarm, asleep])
    trans.append((alarm, output.name, asleep))
    if sensor:
        trans.extend((s, output.name, asleep) for s in st)
    trans.extend((asleep, a, st[0] if a == wake else asleep) for a in pe)
    events = list(plant.event_objects) + list({e.name: e for e in
                                               [*interventions, output]}.values())
    return Automaton([*st, alarm, asleep], events, trans, st[0], [*st, alarm, asleep],
                     name=det.name)


def supervised_plant(plant: Automaton, sup: SupervisorSpec) -> Automaton:
    """F_φ: F with event-triggered transitions relabelled by their plant events and, in
    each state x, self-loops on the plant's uncontrollable events and on φ(x)."""
    F = sup.automaton
    relabel = {e: fb.source for e, fb in sup.feedback.items() if fb.kind == "event"}
    trans: list[tuple[str, str, str]] = []
    moving: dict[str, set[str]] = {x: set() for x in F.states}
    for s, e, d in F.transitions:
        label = relabel.get(e, e)
        trans.append((s, label, d))
        moving[s].add(label)
    for x in F.states:
        for pe in plant.event_objects:
            if pe.name in moving[x]:
                continue
            if not pe.controllable or pe.name in sup.control[x]:
                trans.append((x, pe.name, x))
    events = list(plant.event_objects) + [e for e in F.event_objects if e.name not in relabel]
    states = [State(x, lb) for x, lb in zip(F.states, F.state_labels, strict=True)]
    return Automaton(states, events, trans, F.initial, sorted(F.marked),
                     name=F.name, meta={"relabelled": relabel})


def closed_loop(plant: Automaton, supervisor: SupervisorSpec) -> Automaton:
    """M/Gc: Gc ‖ F_φ ‖ detectors, an ordinary Automaton (reachable part).

    State names join the components: ``S4.X1.trap3.wander0``.

    >>> from des_auv import load
    >>> loop = closed_loop(load("Gc"), load_supervisor("M"))
    >>> loop.n_states, loop.initial
    (77, 'S1.X1.trap0.wander0')
    """
    _check_against(plant, supervisor)
    F = supervisor.automaton
    fphi = supervised_plant(plant, supervisor)
    interventions = [F.event(e) for e in supervisor.interventions]
    wake = supervisor.wake_event or None
    outputs = {fb.source: F.event(e) for e, fb in supervisor.feedback.items()
               if fb.kind == "detector"}
    sensed = {fb.source for fb in supervisor.feedback.values()
              if fb.kind == "detector" and fb.sensor}
    dets = [detector_automaton(plant, d, outputs[d.name], interventions, wake,
                               sensor=d.name in sensed)
            for d in supervisor.detectors.values() if d.name in outputs]
    loop = parallel(plant, fphi, *dets, name=f"{supervisor.name}/{plant.name}")
    return loop


def disabled_events(plant: Automaton, loop: Automaton) -> dict[int, list[int]]:
    """For each closed-loop state, the plant events its plant state allows and the loop
    does not: what the supervisor disables there (plant event indices)."""
    _, digits = component_states(loop)
    out: dict[int, list[int]] = {}
    lev = {e: i for i, e in enumerate(loop.events)}
    for q in range(loop.n_states):
        g = int(digits[q, 0])
        here = {loop.events[e] for e, _ in loop.successors(q)}
        off = [e for e, _ in plant.successors(g) if plant.events[e] in lev
               and plant.events[e] not in here]
        if off:
            out[q] = off
    return out
