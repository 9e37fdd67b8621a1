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
* ``detectors``: history the state of Gc does not hold.  A *pattern* detector is
  generated from an event pattern and a bound k — a Knuth–Morris–Pratt matcher of
  pattern^k (:mod:`des_auv.algorithms.patterns`; with ``interleaved: [events]`` the
  pattern is read with those events allowed between its own, the matcher of
  Σ* w1 I* w2 … I* wL); it counts while M is idle; at the k-th
  repetition it raises its alarm and, until F takes it, M enables no controllable event
  (the alarm is urgent).  Any intervention puts every pattern detector to sleep; the
  plant's ``wake`` event (the new path, Σ01) wakes them with their history cleared.  A
  *counter* (``count: [events]``, ``reset: [events]``, ``bound: n``) counts its events
  until a reset event clears it; the n-th raises its alarm (urgent too), which F takes
  with whichever of its events names the counter in that state — M's intervention budget;
* ``livelock``: the property to verify — no run holds pattern^(k+1) without an
  intervention (read through its ``interleaved`` events, when it names some);
* ``interventions_bounded`` (``count``, ``progress``): no cycle of the loop takes one of
  the counted events without a progress event — the supervisor cannot intervene for
  ever.

The closed loop is the synchronous composition Gc ‖ F_φ ‖ D1 ‖ D2 …, where F_φ is F with
its event-triggered transitions relabelled by their Gc events and, at each state x,
self-loops on the uncontrollable events and on φ(x).  It is an ordinary Automaton.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .algorithms.compose import component_states, parallel
from .algorithms.patterns import interleaved_delta, kmp_delta
from .automaton import Automaton, Event, State
from .errors import DesError
from .io.located import Checker, LocatedMap, line_of, load_located, read_text
from .limits import MAX_PATTERN_WORD, MAX_YAML_BYTES

__all__ = ["Detector", "Feedback", "SupervisorSpec", "load_supervisor", "detector_automaton",
           "counter_automaton", "closed_loop", "supervised_plant", "disabled_events",
           "loop_event"]


@dataclass(frozen=True)
class Detector:
    name: str
    pattern: tuple[str, ...]  # a pattern detector's pattern (empty for a counter)
    bound: int
    reason: str = ""
    count: tuple[str, ...] = ()  # a counter's counted events
    reset: tuple[str, ...] = ()  # ... and the events that clear it
    interleaved: tuple[str, ...] = ()  # events that may come between a pattern's own

    @property
    def is_counter(self) -> bool:
        return bool(self.count)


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
    bounded_count: tuple[str, ...] = ()  # interventions_bounded: what counts, …
    bounded_progress: tuple[str, ...] | None = None  # … and what is progress (None: the plant's)
    transparent_reference: Path | None = None  # what Gc may do while M is idle (None: Gc)
    automaton_path: Path | None = None  # F's file
    plant_path: Path | None = None
    path: Path | None = None
    reasons: dict[str, str] = field(default_factory=dict)
    lines: dict[str, int] = field(default_factory=dict)
    livelock_interleaved: tuple[str, ...] = ()  # the livelock's pattern read through these

    def where(self, key: str) -> str:
        if self.path is None:
            return ""
        line = self.lines.get(key)
        return f"{self.path}:{line}: " if line else f"{self.path}: "


# --------------------------------------------------------------------------- loading
_TOP = ("name", "description", "plant", "automaton", "control", "feedback", "detectors",
        "livelock", "interventions", "reset", "wake", "interventions_bounded",
        "transparent")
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
    ck.keys(m, ("pattern", "bound", "interleaved", "reason"), ("pattern", "bound"), what)
    pattern = tuple(ck.names(m, "pattern", f"{what}: pattern"))
    if not pattern:
        raise ck.fail(m, f"{what}: the pattern is empty", "pattern")
    bound = ck.integer(m, "bound", f"{what}: bound", lo=1)
    if len(pattern) * (bound + 1) > MAX_PATTERN_WORD:
        raise ck.fail(m, f"{what}: a pattern of {len(pattern)} events repeated {bound} times "
                         f"is longer than the limit of {MAX_PATTERN_WORD:,} events", "bound")
    return pattern, bound


def _interleaved(ck: Checker, m: LocatedMap, what: str, pattern: tuple[str, ...],
                 repeats: int) -> tuple[str, ...]:
    """``interleaved``: events that may come between the pattern's own without breaking
    a repetition (the matcher of :func:`des_auv.algorithms.patterns.interleaved_delta`)."""
    if "interleaved" not in m:
        return ()
    got = tuple(ck.names(m, "interleaved", f"{what}: interleaved"))
    try:
        interleaved_delta(list(pattern) * repeats, sorted({*pattern, *got}), got)
    except DesError as exc:
        raise ck.fail(m, f"{what}: {exc}", "interleaved") from None
    return got


def _detectors(ck: Checker, doc: LocatedMap, lines: dict[str, int]) -> dict[str, Detector]:
    out: dict[str, Detector] = {}
    if "detectors" not in doc:
        return out
    dmap = ck.mapping(doc, "detectors", "detectors")
    for dn, v in dmap.items():
        v = ck.mapping(dmap, dn, f"detector {dn}")
        reason = ck.string(v, "reason", f"detector {dn} reason") if "reason" in v else ""
        if "count" in v:
            ck.keys(v, ("count", "reset", "bound", "reason"), ("count", "bound"),
                    f"counter {dn}")
            count = tuple(ck.names(v, "count", f"counter {dn}: count"))
            if not count:
                raise ck.fail(v, f"counter {dn}: nothing to count", "count")
            reset = tuple(ck.names(v, "reset", f"counter {dn}: reset")) if "reset" in v else ()
            bound = ck.integer(v, "bound", f"counter {dn}: bound", lo=1, hi=MAX_PATTERN_WORD)
            out[dn] = Detector(dn, (), bound, reason, count, reset)
        else:
            pattern, bound = _pattern_bound(ck, v, f"detector {dn}")
            out[dn] = Detector(dn, pattern, bound, reason,
                               interleaved=_interleaved(ck, v, f"detector {dn}", pattern,
                                                        bound))
        lines[f"detectors.{dn}"] = line_of(dmap, dn) or dmap.line
    return out


def load_supervisor(path: str | Path) -> SupervisorSpec:
    """Read a supervisor spec (YAML); ``automaton`` and ``plant`` are paths relative to it.
    The packaged M is ``load_supervisor(packaged_spec("M"))`` (a bare name still reads it
    for one release, with a PackagedFallbackWarning)."""
    from .io import load
    from .resources import resolve_with_warning

    p = Path(resolve_with_warning(str(path), "load_supervisor"))
    text = read_text(p, MAX_YAML_BYTES)
    doc = load_located(text, str(p), "the supervisor spec", _TOP,
                       ("automaton", "control", "feedback", "livelock"))
    ck = Checker(str(p))
    f_path = p.parent / ck.string(doc, "automaton", "automaton")
    F = load(f_path)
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
    lv_interleaved = _interleaved(ck, lv, "livelock", pattern, bound + 1)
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
    b_count, b_progress = interventions, None
    if "interventions_bounded" in doc:
        ib = ck.mapping(doc, "interventions_bounded", "interventions_bounded",
                        ("count", "progress", "reason"), ("count",))
        b_count = tuple(ck.names(ib, "count", "interventions_bounded: count"))
        if "progress" in ib:
            b_progress = tuple(ck.names(ib, "progress", "interventions_bounded: progress"))
        if "reason" in ib:
            reasons["interventions_bounded"] = ck.string(ib, "reason",
                                                         "interventions_bounded: reason")
    reference = None
    if "transparent" in doc:
        tr = ck.mapping(doc, "transparent", "transparent", ("reference", "reason"),
                        ("reference",))
        # read when verified (the closed loop alone does not need it)
        reference = p.parent / ck.string(tr, "reference", "transparent: reference")
        lines["transparent"] = line_of(tr, "reference") or tr.line
        if "reason" in tr:
            reasons["transparent"] = ck.string(tr, "reason", "transparent: reason")
    return SupervisorSpec(
        name=ck.string(doc, "name", "name") if "name" in doc else p.stem, automaton=F,
        control=control, feedback=feedback, detectors=detectors, livelock_pattern=pattern,
        livelock_bound=bound, interventions=interventions, reset_event=reset,
        wake_event=wake, bounded_count=b_count, bounded_progress=b_progress,
        plant_path=plant_path, path=p, reasons=reasons, lines=lines,
        transparent_reference=reference, automaton_path=f_path,
        livelock_interleaved=lv_interleaved,
    )


# --------------------------------------------------------------------------- building
def _check_against(plant: Automaton, sup: SupervisorSpec) -> None:
    F = sup.automaton
    for x, evs in sup.control.items():
        for e in sorted(evs):  # (a set: the first culprit named the same every run)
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
        for e in (*d.pattern, *d.interleaved):
            if e not in plant.events:
                what = "pattern" if e in d.pattern else "interleaved"
                raise DesError(f"{sup.where('detectors.' + d.name)}detector {d.name}: "
                               f"{what} event {e!r} is not an event of {plant.name}")
        parts: tuple[tuple[str, tuple[str, ...]], ...] = (("count", d.count),
                                                          ("reset", d.reset))
        for what, named in parts:
            for e in named:
                if e not in plant.events and e not in F.events:
                    raise DesError(f"{sup.where('detectors.' + d.name)}counter {d.name}: "
                                   f"{what} event {e!r} is not an event of {plant.name} or "
                                   f"{F.name}")
    for e in sup.bounded_count + (sup.bounded_progress or ()):
        if e not in plant.events and e not in F.events:
            raise DesError(f"{sup.where('interventions_bounded')}interventions_bounded: "
                           f"{e!r} is not an event of {plant.name} or {F.name}")
    if sup.wake_event and sup.wake_event not in plant.events:
        raise DesError(f"{sup.where('wake')}wake event {sup.wake_event!r} is not an event of "
                       f"{plant.name}")
    for e in (*sup.livelock_pattern, *sup.livelock_interleaved):
        if e not in plant.events:
            what = "pattern" if e in sup.livelock_pattern else "interleaved"
            raise DesError(f"{sup.where('livelock')}livelock {what} event {e!r} is not an "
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
    delta = kmp_delta(word, pe, det.interleaved)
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


def loop_event(sup: SupervisorSpec, e: str) -> str:
    """The name an event of F or of the plant has in the closed loop: an F event raised
    by a plant event is that plant event there (F moves with it)."""
    fb = sup.feedback.get(e)
    return fb.source if fb is not None and fb.kind == "event" else e


def counter_automaton(plant: Automaton, sup: SupervisorSpec, det: Detector,
                      outputs: list[Event]) -> Automaton:
    """A counter: ``{name}0 … {name}{n-1}`` counted so far, ``{name}!`` (alarm: raise one
    of ``outputs``; only uncontrollable plant events meanwhile) and ``{name}*`` (spent,
    for good).  Counted events move it up, reset events clear it; every state is marked
    (a counter observes, it does not decide what is finished)."""
    counted = list(dict.fromkeys(loop_event(sup, e) for e in det.count))
    resets = list(dict.fromkeys(loop_event(sup, e) for e in det.reset))
    F = sup.automaton
    objs = {e.name: e for e in plant.event_objects}
    for e in [*counted, *resets]:
        if e not in objs:
            objs[e] = F.event(e)
    for o in outputs:
        objs[o.name] = o
    n = det.bound
    st = [f"{det.name}{j}" for j in range(n)]
    alarm, spent = f"{det.name}!", f"{det.name}*"
    trans: list[tuple[str, str, str]] = []
    outs = {o.name for o in outputs}
    for j in range(n):
        for e in objs:
            if e in outs:
                continue
            if e in counted:
                trans.append((st[j], e, alarm if j == n - 1 else st[j + 1]))
            elif e in resets:
                trans.append((st[j], e, st[0]))
            else:
                trans.append((st[j], e, st[j]))
    trans.extend((alarm, e, alarm) for e, ev in objs.items()
                 if e not in outs and e in plant.events and not ev.controllable)
    trans.extend((alarm, o, spent) for o in outs)
    trans.extend((spent, e, spent) for e in objs if e not in outs)
    return Automaton([*st, alarm, spent], list(objs.values()), trans, st[0],
                     [*st, alarm, spent], name=det.name)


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

    State names join the components: ``S4.X1.trap3.wander0.budget0``.

    >>> from des_auv import load_packaged as load
    >>> from des_auv.resources import packaged_spec
    >>> loop = closed_loop(load("Gc"), load_supervisor(packaged_spec("M")))
    >>> loop.n_states, loop.initial
    (987, 'S1.X1.trap0.wander0.budget0')
    """
    _check_against(plant, supervisor)
    F = supervisor.automaton
    fphi = supervised_plant(plant, supervisor)
    interventions = [F.event(e) for e in supervisor.interventions]
    wake = supervisor.wake_event or None
    outputs: dict[str, list[Event]] = {}
    for e, fb in supervisor.feedback.items():
        if fb.kind == "detector":
            outputs.setdefault(fb.source, []).append(F.event(e))
    sensed = {fb.source for fb in supervisor.feedback.values()
              if fb.kind == "detector" and fb.sensor}
    dets = []
    for d in supervisor.detectors.values():
        if d.name not in outputs:
            continue
        if d.is_counter:
            dets.append(counter_automaton(plant, supervisor, d, outputs[d.name]))
        else:
            if len(outputs[d.name]) > 1:
                raise DesError(f"{supervisor.where('detectors.' + d.name)}detector {d.name} "
                               f"raises one event of {F.name}, not "
                               f"{', '.join(o.name for o in outputs[d.name])}")
            dets.append(detector_automaton(plant, d, outputs[d.name][0], interventions, wake,
                                           sensor=d.name in sensed))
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
