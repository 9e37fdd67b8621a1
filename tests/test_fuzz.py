"""No input may produce exit 3, a traceback, more than 10 s or more than 1 GB: every file
of the corpus (tests/data/fuzz/: the reference examples and one file per class of bad
input seen so far) through every command of its kind, then Hypothesis-driven mutations of
the corpus through random commands (tests/fuzzing.py runs the cases)."""

from __future__ import annotations

import json
import random

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests import fuzzing

FILES = fuzzing.corpus()
NAMES = sorted(n for n in FILES if n not in fuzzing.SIDE_FILES)


def _report(bad: list[fuzzing.Outcome]) -> str:
    return "\n".join(f"{o.case} {' '.join(o.argv)}: {o.problem}\n    {o.stderr[-300:]}"
                     for o in bad)


PINNED = json.loads(fuzzing.PINNED.read_text(encoding="utf-8"))


@pytest.mark.parametrize("name", NAMES)
def test_every_corpus_file_through_every_command(name):
    cases = list(fuzzing.cases_for(name, FILES[name], FILES))
    outcomes = fuzzing.run_cases(cases, workers=2)
    bad = [o for o in outcomes if not o.ok]
    assert not bad, _report(bad)
    if name in fuzzing.crafted():  # its exit code and message, pinned command by command
        want = PINNED.get(name)
        assert want is not None, f"{name} is not pinned: python tests/fuzzing.py --pin"
        got = {" ".join(o.argv): [o.rc, o.said] for o in outcomes}
        assert got == want


def test_every_crafted_file_is_pinned_and_every_bad_one_names_itself():
    assert sorted(PINNED) == fuzzing.crafted()
    for name, runs in PINNED.items():
        for command, (rc, said) in runs.items():
            assert rc in (0, 1, 2), (name, command)
            # a refusal is one line naming the culprit: the file (or the output it was
            # meant for; and the flag, where a flag does not fit the file)
            assert (rc == 2) == bool(said), (name, command, said)
            if said:
                assert said.startswith("error: ") and "{dir}/" in said, (name, command, said)


@settings(max_examples=120, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(name=st.sampled_from(NAMES), seed=st.integers(0, 2**32 - 1),
       edits=st.integers(1, 4), which=st.integers(0, 1000))
def test_mutated_corpus_through_random_commands(name, seed, edits, which):
    rng = random.Random(seed)
    data = FILES[name]
    for _ in range(edits):
        data = fuzzing.mutate(data, rng)
    commands = fuzzing.KIND_COMMANDS[fuzzing.kind_of(name)]
    argv = commands[which % len(commands)]
    if argv[0] == "simulate":  # keep each example short: the scene loader is the target
        argv = [*argv[:2], "--duration", "5", *argv[4:]]
    outcome = fuzzing.run_case(fuzzing.Case(name, data, list(argv),
                                            {k: FILES[k] for k in fuzzing.SIDE_FILES}))
    assert outcome.ok, _report([outcome])
