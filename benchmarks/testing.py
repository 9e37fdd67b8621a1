"""des_auv.testing at the scale of the paper's closed loop: strings a second that
``runs(aut)`` draws on M/Gc (987 states, 3,278 transitions), and what ``model_test``
costs against the Python model and the generated C code.

    python benchmarks/testing.py        # writes benchmarks/results/testing.json

Strings a second are counted three ways, each the median of 5 runs:

- ``in lists``: ``st.lists(runs(loop), min_size=500, max_size=500)`` — the strategy's own
  draw rate, many strings inside one example (``st.lists``, ``st.data()`` loops);
- ``data.draw``: one ``data.draw(runs(loop))`` after another inside ``@given(st.data())``;
- ``one per example``: ``@given(runs(loop))``, one string per test case — bounded by
  Hypothesis's own cost per example, which the same loop over ``st.binary()`` (no
  automaton at all) measures beside it.
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

from environment import environment, line  # noqa: E402
from hypothesis import HealthCheck, Phase, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import des_auv  # noqa: E402
from des_auv.codegen import compiler, loop_for  # noqa: E402
from des_auv.resources import packaged_spec  # noqa: E402
from des_auv.testing import AutomatonAdapter, CompiledAdapter, model_test, runs  # noqa: E402

RUNS = 5
FAST = settings(database=None, deadline=None, phases=[Phase.generate],
                suppress_health_check=list(HealthCheck))


def _rate(strategy: st.SearchStrategy[Any], how: str) -> float:
    """Strings a second drawn from ``strategy`` the way ``how`` names."""
    count = [0]
    if how == "in lists":
        @settings(FAST, max_examples=40)
        @given(st.lists(strategy, min_size=500, max_size=500))
        def test(xs: list[Any]) -> None:
            count[0] += len(xs)
    elif how == "data.draw":
        @settings(FAST, max_examples=40)
        @given(st.data())
        def test(data: st.DataObject) -> None:
            for _ in range(250):
                data.draw(strategy)
                count[0] += 1
    else:
        @settings(FAST, max_examples=10_000)
        @given(strategy)
        def test(x: Any) -> None:
            count[0] += 1
    t0 = time.perf_counter()
    test()
    return count[0] / (time.perf_counter() - t0)


def _median_rate(strategy: st.SearchStrategy[Any], how: str) -> int:
    return round(statistics.median(_rate(strategy, how) for _ in range(RUNS)))


def main() -> int:
    Gc = des_auv.load_packaged("Gc")
    M = des_auv.load_supervisor(packaged_spec("M"))
    loop = loop_for(Gc, M)
    env = environment()
    print(line(env))
    import hypothesis

    out: dict[str, Any] = {"environment": env, "hypothesis": hypothesis.__version__,
                           "automaton": {"name": loop.name, "states": loop.n_states,
                                         "transitions": loop.n_transitions},
                           "strings_per_second": {}, "model_test": {}}
    strategy = runs(loop, max_len=20)
    sample = [strategy.example() for _ in range(200)]  # warm: the walker is built once
    out["mean_length"] = round(statistics.mean(len(r) for r in sample), 1)
    for how in ("in lists", "data.draw", "one per example"):
        rate = _median_rate(strategy, how)
        out["strings_per_second"][how] = rate
        print(f"runs({loop.name}, max_len=20), {how}: {rate:,} strings/s")
    floor = _median_rate(st.binary(max_size=20), "one per example")
    out["strings_per_second"]["one per example, st.binary() alone"] = floor
    print(f"st.binary(max_size=20), one per example (Hypothesis's floor): {floor:,} /s")

    adapters = {"python model": lambda: AutomatonAdapter(loop)}
    if compiler() is not None:
        adapters["generated C"] = lambda: CompiledAdapter.build(Gc, M, prefix="bench_mbt")
    for name, make in adapters.items():
        out["model_test"][name] = _time_model_test(loop, make(), name)
    (HERE / "results" / "testing.json").write_text(json.dumps(out, indent=1) + "\n")
    return 0


def _time_model_test(loop: des_auv.Automaton, adapter: Any, name: str) -> dict[str, Any]:
    """Median seconds of model_test in all and of its cover search alone."""
    whole, cover = [], []
    for _ in range(RUNS):
        t0 = time.perf_counter()
        res = model_test(loop, adapter, max_examples=100, steps=50)
        whole.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        model_test(loop, adapter, max_examples=0)
        cover.append(time.perf_counter() - t0)
    figures = {"seconds": round(statistics.median(whole), 2),
               "cover_search_seconds": round(statistics.median(cover), 2),
               "events_fired": res.events_fired,
               "transitions_covered": res.transitions_covered, "pairs": res.pairs}
    print(f"model_test({loop.name}, {name}): {figures['seconds']} s in all, cover search "
          f"{figures['cover_search_seconds']} s; {res.events_fired:,} events, "
          f"{res.transitions_covered:,} transitions")
    return figures


if __name__ == "__main__":
    raise SystemExit(main())
