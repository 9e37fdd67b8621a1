"""Regenerate docs/simulator.md's fuzzy-controller section and its control-surface
figures from specs/fuzzy/*.yaml: `python docs/build_simulator_md.py`."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from sim.fuzzy import load_controllers  # noqa: E402

HEAD = """# The simulator

The compact simulator lives in `sim/` (it depends on `des_auv`, never the reverse): the
vehicle (`sim/vehicle.py`), the world and its ray casting (`sim/world.py`), the five
sonars (`sim/sonar.py`), scenes as data (`sim/scenario.py`, `sim/scenarios/`), the fuzzy
engine with the paper's six controllers (`sim/fuzzy.py`, `specs/fuzzy/`), the five
behaviours and the combinations of S6, S7, S8 (`sim/behaviours.py`), and a run loop
(`sim/run.py`) that runs one behaviour or a fixed schedule of behaviours at the paper's
0.5 s control step and returns a `Trace` (time series of pose, speed, sonar ranges,
danger levels, commands and the active behaviour; `.to_csv()`, `.to_json()`, `.plot()`
through `sim/plotting.py`).  Running the declared automata and the supervisor — the
closed loop — is issue 6.

## The vehicle (`sim/vehicle.py`)

An under-actuated torpedo AUV of the REMUS class, reduced to what the paper needs: one
thruster, rudder and stern planes, so it controls speed, yaw rate and pitch only — it
moves along its own axis (plus the current), cannot hover, sway, heave or pivot.
First-order responses with limits, 3-D kinematics, explicit Euler at 0.05 s.

| parameter | default | source / reason |
|---|---|---|
| top speed | 2.5 m/s | REMUS 100 specification (about 5 knots) |
| nominal speed | 2.0 m/s | the paper's Fig. 13 (speed ≈ 2 m/s) |
| emergency reverse | −0.5 m/s | slow astern thrust for S9; a torpedo AUV backs off slowly |
| minimum turning radius (full rudder) | 20 m | a parameter: published REMUS models disagree (6–22 m); 20 m is the conservative end |
| fin limits | ±15° | usual REMUS fin travel |
| speed time constant | 2.5 s | issue 5's guidance (≈ 2.5 s) |
| yaw-rate and pitch time constants | 2.5 s | issue 5's guidance (2–3 s) |
| pitch limit | ±25° | issue 5; the paper's Fig. 13 plots pitch within ±20° |
| heading autopilot | 1.5° of rudder per degree of heading error | saturates at 10° of error: full rudder in a real turn |
| depth autopilot | 2° of pitch per metre of depth error | saturates at 12.5 m of error |

The steady turn at full rudder has exactly the minimum radius: the commanded yaw rate is
(δ/δmax)·u/R_min, and the yaw rate is also clamped to |u|/R_min so a slowing vehicle never
turns tighter (tested: `tests/sim/test_world_sonar_vehicle.py`).

## The world and the sonars (`sim/world.py`, `sim/sonar.py`)

x east, y north, z depth.  Obstacles stand on the seabed up to a `top` depth: boxes (the
paper's cubes), vertical cylinders, walls (thin rectangles along a segment) and extruded
polygons (U-shapes, corridors); seabeds are flat, sloped (a plane) or a heightmap
(bilinear).  Ranges are exact ray casts: ray–segment intersection for each side face with
the depth checked against the top, the ray–plane intersection for the top face, the
quadratic for cylinders, the plane for flat and sloped seabeds, and marching plus
bisection for heightmaps.

The five sonars — So1 forward-left (30° to port), So2 forward, So3 forward-right (30° to
starboard), So4 forward-down (30° below the bow), So5 downward — have R_max = 100 m
(Fig. 12 plots 0–100 m; So5's R_max5 is a parameter, 100 m by default).  A beam width is
sampled by its axis and four rays on its edge, the nearest echo reported; Gaussian noise
and dropouts (read as R_max) come from an explicit seed.  Danger levels are
e = k·(R_max − R) with k = 6/R_max, on [0, 6].

## The behaviours (`sim/behaviours.py`)

Each maps the perception (ranges, dangers, pose, the mission) to a desired heading, depth
and speed for the autopilot; memory (the TCLC integral, derivatives of the holding
errors, the side being followed) lives in a `Memory` the run loop owns.

| behaviour | heading | depth |
|---|---|---|
| go-to-destination | PCLC: the bearing to the goal; TCLC: that bearing − (Kp·Di + Ki∫Di + Kd·Di'), Di the signed cross-track distance to S→T (positive to starboard), limited to ±60° | the mission depth |
| emergency-yaw | current heading + 10°·H2(H1(eFL, eFR), eCF) | unchanged |
| emergency-ascend | unchanged | current depth − 6 m·(V2(V1(eFD, eCF), eCD) − 1/3) |
| holding-distance | current heading ± 8°·HD(eD, ecD), towards the side obstacle (the side chosen by emergency-yaw, or the sonar seeing more) | unchanged |
| holding-altitude | as go-to-destination | a rise 4 m·(HA(eA, ecA) − 1/3) when low; otherwise the mission depth, but never nearer the bottom than the safety altitude |
| S6 holding-distance + emergency-ascend | holding-distance | emergency-ascend |
| S7 holding-altitude + emergency-ascend | go-to-destination | the larger rise of the two |
| S8 holding-distance + holding-altitude | holding-distance | holding-altitude |
| S9 emergency reverse (Gc) | unchanged, astern at −0.5 m/s | unchanged |
| S0 real-time path planning (Gc) | unchanged, slow ahead at 1 m/s | unchanged |

The desired path may have several legs (a planned path does): go-to-destination follows
the current leg and moves to the next within 25 m of its end or once past it.

Choices and why: the side distance is the side sonar's range × sin 30° (the
perpendicular distance to a wall parallel to the track); safety distance 30 m and safety
altitude 20 m keep well inside the sonars' 100 m; TCLC gains Kp = 0.01 rad/m,
Ki = 0.0002 rad/(m·s), Kd = 0.05 rad/(m/s) converge from 80 m off the path without
overshoot beyond a metre.  When the side sonar loses the contour (a convex corner), the
vehicle holds its heading over the sonar's look-ahead (the last side distance / tan 30°)
and then turns back gently (a fixed error of 1.5 units, not full rudder): without that
it cut a corner to 5 m; with it, the clearance stays within 26–35 m round two corners.
With only the forward sonar seeing an obstacle, emergency-yaw cannot know its side and
turns to starboard by convention.

What the tests prove (`tests/sim/test_behaviours.py`): PCLC reaches the goal from eight
start headings; TCLC converges from 80 m off onto the path (within 1 m); holding-distance
keeps 30 m ± 5 along a straight wall and 30 m ± 10 round two corners; holding-altitude
keeps 20 m ± 10 over a 15° slope rising 160 m; emergency-yaw turns away from an obstacle
offset to either side; emergency-ascend is 10 m above a seabed step's top before it
reaches it; the same seed gives an identical trace.  The run loop reaches 1,500–2,400×
real time (performance.md).

"""
HEAD += """## The fuzzy engine (`sim/fuzzy.py`)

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


def guards_section() -> str:
    from dataclasses import fields

    from sim.guards import GUARDS, GuardParams

    gp = GuardParams()
    lines = ["\n## Events from sensors and the runtime automaton (groundwork of issue 6)\n\n"
             "Every event of G and Gc has a guard (`sim/guards.py`), keyed by its id; "
             "`tests/sim/test_runtime.py` fails if a spec event has none or a guard names "
             "no event.  The runtime (`sim/runtime.py`) fires at most one event per "
             "control step — uncontrollable events first, then controllable ones, each "
             "in the spec's order — runs the behaviour named by the current state's "
             "label, and every event log is replayed on the spec "
             "(`sim/closed_loop.py`).  Two thresholds per sonar give hysteresis:\n\n"
             "| threshold | metres |\n|---|---|\n"]
    lines += [f"| {f.name} | {getattr(gp, f.name):g} |\n" for f in fields(gp)]
    lines.append("\n| event | guard |\n|---|---|\n")
    lines += [f"| {e} | {desc} |\n" for e, (_, desc) in GUARDS.items()]
    lines.append("\n### The real-time planner (`sim/planner.py`)\n\n"
                 "For S0 (Fig. 15): an online occupancy grid (10 m cells) marks every cell "
                 "a horizontal sonar return hits; planning inflates the marked cells by "
                 "the safety distance, runs A* on the 8-connected grid (octile heuristic, "
                 "no squeezing between diagonal cells; checked against networkx's "
                 "`astar_path` on random grids), shortcuts the cell path by line of "
                 "sight, and replaces every corner by an arc of the minimum turning "
                 "radius, dropping corners too tight for one.  On the semi-closed area, "
                 "from inside the U to B beyond its bottom, the planned path leaves "
                 "through the open side and keeps more than 15 m from every wall.\n")
    lines.append("\nWith these guards, G alone on the two-cube scene of §5.1 reaches the "
                 "goal but goes round the tall cube through S1 → S2 → S4 → S1 four times "
                 "and comes within 6 m of it; tuning the guards and the behaviours so "
                 "that the trace follows the paper's S2, S4, S6 is issue 6's work.  In the semi-closed "
                 "area of Fig. 6, G alone never reaches B (4,000 s simulated): its log "
                 "settles into the cycle Σ12 Σ24 Σ42 Σ24 Σ41 — the paper's endless cycle "
                 "through S1, S2, S4 with one S2 ↔ S4 hand-back inside it "
                 "(`tests/sim/test_runtime.py`).\n")
    return "".join(lines)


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
    out.append(guards_section())
    (ROOT / "docs" / "simulator.md").write_text("".join(out))
    print("wrote docs/simulator.md and docs/figures/fuzzy_*.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
