"""Bulk reading of large YAML and JSON (des_auv.io.bulk) gives what the located loader
gives: the same values, the same types and the same lines — on generated documents in
the layouts des-auv writes and people write, with the tricky scalars (booleans in three
spellings, null, integers, quoted text, words YAML reads as something else)."""

from __future__ import annotations

import json

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import des_auv
from des_auv.io import bulk, located
from des_auv.io.located import LocatedList, LocatedMap, load_located


@pytest.fixture(autouse=True)
def _bulk_everything(monkeypatch):
    monkeypatch.setattr(bulk, "_MIN_SECTION", 0)
    monkeypatch.setattr(located, "BULK_MIN_CHARS", 0)


def slow(text: str):
    return located._load_node_by_node(text, "d.yaml")


def same(a, b, where="doc", lines=True) -> None:
    assert type(a) is type(b), (where, a, b)
    if isinstance(a, (LocatedMap, LocatedList)):
        if lines:
            assert a.line == b.line, (where, a.line, b.line)
            assert list(a.lines) == list(b.lines) if isinstance(a, LocatedList) \
                else a.lines == b.lines, (where, a.lines, b.lines)
        assert len(a) == len(b), where
        keys = list(a) if isinstance(a, LocatedMap) else range(len(a))
        if isinstance(a, LocatedMap):
            assert list(a) == list(b), where
        for k in keys:
            same(a[k], b[k], f"{where}[{k!r}]", lines)
    else:
        assert a == b, (where, a, b)


WORDS = st.sampled_from(["a", "s0", "x.y", "a-b", "_q", "true", "True", "TRUE", "yes", "No",
                         "on", "OFF", "null", "Null", "y", "n", "e", "inf", "nan", "E1"])
SCALARS = st.one_of(
    WORDS, st.integers(-10**17, 10**17).map(str), st.sampled_from(["0", "01", "-0", "1.5",
                                                                   "1e5", "0x1F", "~", ".5"]),
    st.text(st.sampled_from("ab #:,[]{}'-"), min_size=0, max_size=4).map(lambda t: f'"{t}"'),
    st.text(st.sampled_from('ab #:,[]{}"-'), min_size=0, max_size=4).map(lambda t: f"'{t}'"),
)


@st.composite
def yaml_docs(draw) -> str:
    lines = []
    for key in draw(st.lists(st.sampled_from(["states", "events", "transitions", "marked",
                                              "name", "meta", "z"]), min_size=1,
                             max_size=5, unique=True)):
        kind = draw(st.sampled_from(["block", "flow", "scalar"]))
        if kind == "scalar":
            lines.append(f"{key}: {draw(SCALARS)}")
            continue
        items = draw(st.lists(st.one_of(
            SCALARS,
            st.lists(SCALARS, max_size=4).map(lambda xs: "[" + ", ".join(xs) + "]"),
            st.lists(st.tuples(st.sampled_from(["id", "controllable", "label"]), SCALARS),
                     max_size=3).map(lambda kv: "{" + ", ".join(f"{k}: {v}" for k, v in kv)
                                     + "}")), max_size=6))
        if kind == "flow":
            flat = [x for x in items if not x.startswith(("[", "{"))]
            lines.append(f"{key}: [" + ", ".join(flat) + "]")
            continue
        lines.append(f"{key}:")
        indent = draw(st.sampled_from(["", "  ", "    "]))
        for x in items:
            lines.append(f"{indent}- {x}")
            if draw(st.integers(0, 20)) == 0:
                lines.append(draw(st.sampled_from(["", "# note", f"{indent}  - nested"])))
    return "\n".join(lines) + draw(st.sampled_from(["\n", "", "\n\n"]))


def _both(text: str):
    try:
        want = slow(text)
    except des_auv.SpecError as exc:
        want = exc
    try:
        got = load_located(text, "d.yaml")
    except des_auv.SpecError as exc:
        got = exc
    return want, got


@settings(max_examples=400, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(text=yaml_docs())
def test_bulk_yaml_is_the_located_loader(text):
    want, got = _both(text)
    if isinstance(want, Exception):
        assert isinstance(got, Exception) and str(got) == str(want)
    else:
        same(got, want)


@st.composite
def json_docs(draw):
    data = {}
    for key in draw(st.lists(st.sampled_from(["states", "events", "transitions", "marked",
                                              "name", "initial"]), min_size=1, max_size=5,
                             unique=True)):
        scalar = st.one_of(st.text(max_size=3), st.integers(-10**20, 10**20), st.booleans(),
                           st.none(), st.floats(allow_nan=False, allow_infinity=False))
        data[key] = draw(st.one_of(scalar, st.lists(st.one_of(
            scalar, st.lists(scalar, max_size=3),
            st.dictionaries(st.sampled_from(["id", "controllable"]), scalar, max_size=2)),
            max_size=5)))
    return data


@settings(max_examples=300, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(data=json_docs(), layout=st.sampled_from(["ours", "indent2", "compact"]))
def test_bulk_json_is_the_located_loader(data, layout):
    from des_auv.io.spec import _json_text

    text = {"ours": _json_text(data), "indent2": json.dumps(data, indent=2),
            "compact": json.dumps(data)}[layout]
    want, got = _both(text)
    if isinstance(want, Exception):
        assert isinstance(got, Exception) and str(got) == str(want)
        return
    # Lines are exact in the layouts written one item a line (des-auv's) or on one line.
    same(got, want, lines=layout != "indent2")


def test_a_header_inside_a_multiline_string_is_not_a_section():
    text = 'description: "start\nstates:\n- a\n- b\nend"\nstates: [x]\n'
    want, got = _both(text)
    same(got, want)


def test_large_spec_errors_name_the_line(tmp_path):
    n = 50_000
    rows = [f"- [s{i}, a, s{(i + 1) % n}]" for i in range(n)]
    rows[31_000] = "- [s31000, zz, s31001]"
    text = ("name: ring\nstates:\n" + "\n".join(f"- s{i}" for i in range(n)) +
            "\nevents:\n- {id: a, controllable: true}\ntransitions:\n" + "\n".join(rows) +
            "\ninitial: s0\nmarked: [s0]\n")
    p = tmp_path / "ring.yaml"
    p.write_text(text)
    with pytest.raises(des_auv.SpecError) as ei:
        des_auv.load(p)
    line = text.splitlines().index("- [s31000, zz, s31001]") + 1
    assert str(ei.value) == f"{p}:{line}: transition uses unknown event 'zz'"


@pytest.mark.parametrize("fmt", ["yaml", "json"])
def test_large_round_trip(tmp_path, fmt):
    import numpy as np

    n = 20_000
    a = des_auv.Automaton.from_arrays(
        [f"s{i}" for i in range(n)], [des_auv.Event("a", controllable=True),
                                      des_auv.Event("true"), des_auv.Event("1")],
        np.arange(n), np.arange(n) % 3, (np.arange(n) + 1) % n, [0], [0, 5], name="ring")
    p = tmp_path / f"ring.{fmt}"
    des_auv.save(a, p)
    assert des_auv.load(p) == a
