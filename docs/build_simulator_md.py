"""Regenerate docs/simulator.md's fuzzy-controller section and its control-surface
figures from specs/fuzzy/*.yaml: `python docs/build_simulator_md.py`."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from sim.fuzzy import load_controllers  # noqa: E402

HEAD = """# The simulator

Issue 5 builds the compact simulator in `sim/`; so far its fuzzy engine and the paper's
six fuzzy controllers exist.  The vehicle, the world, the five sonars, the behaviours and
the run loop are still to come (the remaining parts of issue 5).

## The fuzzy engine (`sim/fuzzy.py`)

Mamdani inference — min for AND and for implication, max for aggregation, centroid
defuzzification — on triangular and trapezoidal sets, evaluated in batches with numpy.
The centroid is the exact centroid of the aggregated membership sampled on the output
universe (step 0.05) and joined by straight lines, which is what scikit-fuzzy computes:
on random inputs our outputs equal scikit-fuzzy's `ControlSystemSimulation` to within
1e-12 (`tests/sim/test_fuzzy.py`, tolerance 1e-3), and one evaluation takes 50–90 µs
against 8–32 ms for scikit-fuzzy (130–560× faster; 1,000–7,000× in batches; figures in
performance.md).  Inputs are clipped to their universe.  When no rule fires the output
is the controller's declared `default` (0).

Membership functions are those of the paper's Fig. 4 as read in paper-model.md §2:
danger levels eCF, eFL, eFR, eFD, eCD on [0, 6] with ZE PS PM PB at 0, 2, 4, 6; yaw
commands dH1, dH2 on [−6, 6] with NB NM NS ZE PS PM PB at −6 … 6; rises dD1, dD2 on
[0, 5] with ZE PSS PS PSM PM PB at 0 … 5 — all triangular, evenly spaced, shoulders at
the ends.  The rule bases are not in the paper; ours are declared in `specs/fuzzy/`,
each with its reasoning in the file, and shown below.  One property of the centroid to
keep in mind: on a rise-only universe [0, 5] the ZE set alone defuzzifies to 1/3, not 0,
so the least a rise command can say is 1/3 of a unit — the behaviours (to come) will
subtract that floor.
"""


def table(c) -> str:  # type: ignore[no-untyped-def]
    a, b = c.inputs
    head = f"| {a.name} \\\\ {b.name} | " + " | ".join(s.name for s in b.sets) + " |"
    sep = "|---" * (len(b.sets) + 1) + "|"
    cell = {r.antecedent: c.output.sets[r.consequent].name for r in c.rules}
    rows = [f"| **{sa.name}** | " + " | ".join(cell[(i, j)] for j in range(len(b.sets)))
            + " |" for i, sa in enumerate(a.sets)]
    return "\n".join([head, sep, *rows])


def main() -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = [HEAD]
    for name, c in load_controllers().items():
        a, b = c.inputs
        out.append(f"\n### {name}: {a.name}, {b.name} → {c.output.name}\n\n"
                   f"{c.description}.  Rules (output set for each pair of input sets):\n\n"
                   f"{table(c)}\n")
        if c.notes:
            out.append("\nScaling to physical units: " + ", ".join(
                f"{k} × {v}" for k, v in c.notes.items()) + ".\n")
        A, B, Z = c.surface(61)
        fig = plt.figure(figsize=(5, 3.6))
        ax = fig.add_subplot(projection="3d")
        ax.plot_surface(A, B, Z, cmap="viridis", linewidth=0, antialiased=True)
        ax.set_xlabel(a.name)
        ax.set_ylabel(b.name)
        ax.set_zlabel(c.output.name)
        ax.set_title(f"{name} control surface")
        fig.tight_layout()
        fig.savefig(ROOT / "docs" / "figures" / f"fuzzy_{name}.png", dpi=90)
        plt.close(fig)
        out.append(f"\n![{name} control surface](figures/fuzzy_{name}.png)\n")
    (ROOT / "docs" / "simulator.md").write_text("".join(out))
    print("wrote docs/simulator.md and docs/figures/fuzzy_*.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
