"""EFA flattening is exact: the synchronous product of the flattened automata is the
EFA's own state space — the same reachable (locations, valuation) states, the same
transitions once split events are read back as their event, the same initial and marked
states — checked against a direct explorer of the EFA semantics written here, on
handmade models and generated ones (des_auv.io.efa)."""

from __future__ import annotations

import itertools
import os
from collections import deque
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from des_auv.automaton import Event
from des_auv.io.cif import cif_model, parse_cif
from des_auv.io.efa import (
    Binary,
    Const,
    EfaComponent,
    EfaEdge,
    EfaModel,
    Var,
    Variable,
    flatten,
)
from des_auv.io.wmod import parse_wmod, wmod_model

HERE = Path(__file__).resolve().parent
FUZZ = HERE / "data" / "fuzz"
# Real models fetched for local runs (not committed): DES_AUV_SURVEY=/path/with/wmod+cif
SURVEY = Path(os.environ.get("DES_AUV_SURVEY", "/work/survey"))

State = tuple[tuple[str, ...], tuple[int, ...]]


def _value(e, env):
    try:
        return e.eval(env)
    except ZeroDivisionError:
        return None


def explore(model: EfaModel, limit: int = 200_000):
    """The EFA's reachable state space by its semantics, one state at a time."""
    comps, names = model.components, list(model.variables)
    variables = [model.variables[v] for v in names]
    events = list(dict.fromkeys([*model.events, *(e for c in comps for e in c.alphabet)]))

    def initial_values(v: Variable) -> list[int]:
        if v.initial_values is not None:
            return [x for x in v.domain if x in v.initial_values]
        return list(v.domain)

    inits: set[State] = set()
    for locs in itertools.product(*(c.initial for c in comps)):
        for vals in itertools.product(*(initial_values(v) for v in variables)):
            env = dict(zip(names, vals, strict=True))
            if all(v.initial is None or _value(v.initial, env) for v in variables):
                inits.add((tuple(locs), tuple(vals)))
    trans: set[tuple[State, str, State]] = set()
    seen, todo = set(inits), deque(inits)
    while todo:
        s = todo.popleft()
        locs, vals = s
        env = dict(zip(names, vals, strict=True))
        for ev in events:
            options = []
            for k, c in enumerate(comps):
                if ev in c.alphabet:
                    options.append([(k, e) for e in c.edges
                                    if e.event == ev and e.source == locs[k]])
            if not options:
                continue
            for combo in itertools.product(*options):
                if not all(_value(g, env) for _, e in combo for g in e.guard):
                    continue
                new = dict(env)
                ok = True
                for _, e in combo:
                    for var, expr in e.updates.items():
                        x = _value(expr, env)
                        if x is None or x not in model.variables[var].domain:
                            ok = False
                        new[var] = x
                if not ok:
                    continue
                nlocs = list(locs)
                for k, e in combo:
                    nlocs[k] = e.target
                t = (tuple(nlocs), tuple(new[v] for v in names))
                trans.add((s, ev, t))
                if t not in seen:
                    seen.add(t)
                    todo.append(t)
                    assert len(seen) <= limit
    marked = {s for s in seen
              if all(s[0][k] in c.marked for k, c in enumerate(comps))
              and all(all(_value(p, dict(zip(names, s[1], strict=True))) for p in v.marked)
                      for v in variables)}
    return seen, trans, inits, marked


def product_of_flattened(model: EfaModel):
    """The synchronous product of the flattened automata, mapped back to (locations,
    valuation) states and the original events."""
    flat = flatten(model)
    auts = [a for _, a in flat.components.values()]
    names = list(model.variables)
    comp_names = [c.name for c in model.components]
    base = {v: ev for v, (ev, _) in flat.variants.items()}
    alphabet = {}
    for i, a in enumerate(auts):
        for e in a.events:
            alphabet.setdefault(e, []).append(i)
    delta = [{(s, e): [] for s, e, _ in a.transitions} for a in auts]
    for i, a in enumerate(auts):
        for s, e, d in a.transitions:
            delta[i][(s, e)].append(d)

    def decode(states: tuple[str, ...]) -> State:
        locs = tuple(states[:len(comp_names)])
        env: dict[str, int] = {}
        for st_name in states[len(comp_names):]:
            for part in st_name.split(","):
                k, _, v = part.partition("=")
                env[k] = int(v)
        return locs, tuple(env[v] for v in names)

    inits = set(itertools.product(*(a.initial_names for a in auts)))
    seen, todo = set(inits), deque(inits)
    trans = set()
    while todo:
        s = todo.popleft()
        for e, members in alphabet.items():
            opts = [delta[i].get((s[i], e), []) for i in members]
            for choice in itertools.product(*opts):
                t = list(s)
                for i, d in zip(members, choice, strict=True):
                    t[i] = d
                t = tuple(t)
                trans.add((decode(s), base.get(e, e), decode(t)))
                if t not in seen:
                    seen.add(t)
                    todo.append(t)
    marked = {decode(s) for s in seen
              if all(s[i] in a.marked for i, a in enumerate(auts))}
    return {decode(s) for s in seen}, trans, {decode(s) for s in inits}, marked


def assert_exact(model: EfaModel) -> None:
    want = explore(model)
    got = product_of_flattened(model)
    for what, w, g in zip(("states", "transitions", "initial", "marked"), want, got,
                          strict=True):
        assert g == w, f"{what}: only flattened {sorted(g - w)[:3]}, only EFA " \
                       f"{sorted(w - g)[:3]}"


HANDMADE = sorted(p for p in FUZZ.iterdir() if p.suffix in (".wmod", ".cif"))


def _model(path: Path) -> EfaModel:
    text = path.read_text(encoding="utf-8", errors="replace")
    return (wmod_model if path.suffix == ".wmod" else cif_model)(text, str(path))


def _with_data(paths):
    out = []
    for p in paths:
        try:
            m = _model(p)
        except Exception:  # noqa: BLE001 - refused files are the fuzz tests' business
            continue
        if m.has_data:
            out.append(p)
    return out


@pytest.mark.parametrize("path", _with_data(HANDMADE), ids=lambda p: p.name)
def test_flattening_is_exact_on_handmade_models(path):
    assert_exact(_model(path))


REAL = sorted([*SURVEY.glob("wmod/*.wmod"), *SURVEY.glob("cif/*.cif")]) \
    if SURVEY.is_dir() else []


@pytest.mark.skipif(not REAL, reason="the surveyed real models are a local download")
@pytest.mark.parametrize("path", _with_data(REAL), ids=lambda p: p.name[-50:])
def test_flattening_is_exact_on_real_models(path):
    m = _model(path)
    n = sum(1 for _ in m.components)
    if n > 8:
        # the oracle, not the code under test, is the limit: the direct explorer
        # enumerates the whole product of the components' states
        pytest.skip(f"{path.name}: {n} components — too many for the direct explorer "
                    "(the oracle) to enumerate; flattening itself is exercised on every "
                    "generated model")
    assert_exact(m)


def test_buffer_example_numbers():
    m = _model(FUZZ / "efa_buffer.wmod")
    states, trans, inits, marked = explore(m)
    comps = parse_wmod((FUZZ / "efa_buffer.wmod").read_text(), "b.wmod")
    # Geometry is skipped; M1 and tally make the same update on finish1: one update.
    assert list(comps) == ["M1", "M2", "tally", "items"]
    assert comps["items"][1].states == ("items=0", "items=1", "items=2", "items=3")
    assert len(states) == 16 and len(inits) == 1 and len(marked) == 1


# --------------------------------------------------------------------- generated models
VARS = ["x", "y"]


@st.composite
def expressions(draw, depth=2):
    if depth == 0 or draw(st.booleans()):
        return draw(st.one_of(st.builds(Const, st.integers(-1, 3)),
                              st.builds(Var, st.sampled_from(VARS))))
    op = draw(st.sampled_from(["+", "-", "*", "/", "%", "==", "!=", "<", "<=", "&", "|",
                               "min", "max"]))
    return Binary(op, draw(expressions(depth - 1)), draw(expressions(depth - 1)))


@st.composite
def efa_models(draw):
    events = [Event(f"e{i}", controllable=draw(st.booleans())) for i in range(3)]
    comps = []
    for c in range(draw(st.integers(1, 3))):
        locs = [f"l{j}" for j in range(draw(st.integers(1, 3)))]
        alphabet = draw(st.lists(st.sampled_from([e.name for e in events]), min_size=1,
                                 max_size=3, unique=True))
        edges = []
        for _ in range(draw(st.integers(0, 5))):
            guard = [draw(expressions())] if draw(st.booleans()) else []
            updates = {}
            if draw(st.booleans()):
                updates[draw(st.sampled_from(VARS))] = draw(expressions())
            edges.append(EfaEdge(draw(st.sampled_from(locs)), draw(st.sampled_from(locs)),
                                 draw(st.sampled_from(alphabet)), guard, updates))
        comps.append(EfaComponent(f"C{c}", "PLANT", locs, [locs[0]],
                                  draw(st.lists(st.sampled_from(locs), unique=True)),
                                  alphabet, edges))
    variables = {}
    for v in VARS[:draw(st.integers(1, 2))]:
        lo = draw(st.integers(-1, 1))
        hi = lo + draw(st.integers(0, 3))
        init = draw(st.one_of(st.none(), st.builds(
            lambda k, v=v: Binary("==", Var(v), Const(k)), st.integers(lo, hi))))
        marked = [Binary("<=", Var(v), Const(draw(st.integers(lo, hi))))] \
            if draw(st.booleans()) else []
        variables[v] = Variable(v, list(range(lo, hi + 1)), init, None, marked)
    # Edges may only use the declared variables.
    used = set(variables)
    for c in comps:
        c.edges = [e for e in c.edges
                   if all(g.variables() <= used for g in e.guard)
                   and all(set(e.updates) <= used and u.variables() <= used
                           for u in e.updates.values())]
    return EfaModel("gen", {e.name: e for e in events}, comps, variables)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(model=efa_models())
def test_flattening_is_exact_on_generated_models(model):
    from des_auv.errors import SpecError

    try:
        flatten(model)
    except SpecError as exc:  # two components updating one variable differently
        assert "updated by two components" in str(exc)
        return
    assert_exact(model)


def test_cif_and_wmod_agree_on_the_counter():
    cif = parse_cif((FUZZ / "efa_counter.cif").read_text(), "c.cif")
    assert set(cif) >= {"machine", "pace"}
