"""Regenerate docs/simulator.md's fuzzy-controller section and its control-surface
figures from specs/fuzzy/*.yaml: `python docs/build_simulator_md.py`."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from sim.control.fuzzy import load_controllers  # noqa: E402

HEAD = """# The simulator

The compact simulator lives in `sim/` (it depends on `des_auv`, never the reverse): the
vehicle (`sim/vehicle.py`), the world and its ray casting (`sim/world.py`), the five
sonars (`sim/sonar.py`), scenes as data (`sim/scenario.py`, `sim/scenarios/`), the fuzzy
engine with the paper's six controllers (`sim/fuzzy.py`, `specs/fuzzy/`), the five
behaviours and the combinations of S6, S7, S8 (`sim/behaviours.py`), and a run loop
(`sim/run.py`) that runs one behaviour or a fixed schedule of behaviours at the paper's
0.5 s control step and returns a `Trace` (time series of pose, speed, sonar ranges,
danger levels, commands and the active behaviour; `.to_csv()`, `.to_json()`, `.plot()`
through `sim/plotting.py`).  In closed loop (`sim/closed_loop.py`) the declared automata
choose each step's behaviour: G alone, or Gc under the supervisor M, executed as the
verified closed loop M/Gc — see the sections on guards, the runtime and the results
below, and [cli.md](cli.md) for `des-auv simulate` and `des-auv scenarios`.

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

    from sim.supervision.closed_loop import SupervisorParams
    from sim.supervision.guards import GUARDS, SENSORS, GuardParams

    gp = GuardParams()
    why = {
        "forward_detect": "a new obstacle ahead: room to yaw away at the 20 m turning radius",
        "forward_clear": "20 m of hysteresis against chattering at the edge",
        "side_detect": "35 m abeam along the 30° side beams",
        "side_clear": "hysteresis for the side beams",
        "down_detect": "forward-down (−30°): something ahead-below within 30 m of depth",
        "down_clear": "hysteresis",
        "bottom_detect": "the downward sonar: the bottom within twice the safety altitude",
        "bottom_clear": "hysteresis",
        "forward_close": "while following a contour, holding-distance turns concave bends by "
                         "its side beam; only this close ahead is a new obstacle (Σ42)",
        "low_margin": "a face above the vehicle returns on F at R_FD·cos 30°; a low obstacle "
                      "leaves F this much longer",
        "fd_pitch_deg": "the forward-down sonar's depression",
        "pass_distance": "the side beams look 30° ahead and lose a convex corner ~52 m before "
                         "the vehicle is past it",
        "on_course_deg": "a contour followed round to the course back to the path no longer "
                         "stands in the way (else S4 circles an obstacle for ever)",
        "too_close_forward": "the supervisor's \"too close\": room to stop and back off",
        "too_close_side": "10 m abeam along a side beam",
    }
    lines = ["\n## Events from sensors (`sim/guards.py`)\n\n"
             "Every event of G and Gc has a guard — a named predicate on the sonar ranges, "
             "the pose and the history — keyed by its id; `tests/sim/test_runtime.py` and "
             "`tests/sim/test_closed_loop.py` fail if an event of G, Gc or the closed loop "
             "has none or a guard names no event.  Thresholds are parameters "
             "(`GuardParams`); with a reduced sonar range a *clear* threshold becomes \"no "
             "echo\" and a *sees* threshold keeps its ratio to R_max, so hysteresis "
             "remains:\n\n"
             "| parameter | value | why |\n|---|---|---|\n"]
    lines += [f"| {f.name} | {getattr(gp, f.name):g} | {why.get(f.name, '')} |\n"
              for f in fields(gp)]
    lines.append("\n| event | guard |\n|---|---|\n")
    lines += [f"| {e} | {desc} |\n" for e, (_, desc) in GUARDS.items()]
    lines += ["\nSensor conditions a supervisor spec may name in its feedback:\n\n"
              "| sensor | condition |\n|---|---|\n"]
    lines += [f"| {n} | {desc} |\n" for n, (_, desc) in SENSORS.items()]
    sp = SupervisorParams()
    lines.append(
        "\n## The runtime automata and the supervisor (`sim/runtime.py`, "
        "`sim/closed_loop.py`)\n\n"
        "The simulator loads the specs and starts in their initial state.  Each 0.5 s "
        "control step the runtime fires **at most one** event whose guard holds, by a "
        "documented priority — uncontrollable events first (a new detection must not "
        "wait), then controllable ones, each group in the spec's order — and runs the "
        "behaviour named by the current state's label (`S4` → holding-distance).\n\n"
        "* **Without a supervisor** it executes G (`specs/G.yaml`).\n"
        "* **With the supervisor** it executes the closed loop M/Gc itself — "
        "`des_auv.closed_loop(Gc, M)`, the composition Gc ‖ F_φ ‖ trap ‖ wander that "
        "`des-auv verify` proves (admissible, nonblocking, deadlock-free, livelock "
        "bounded, reset).  So F's state, the control pattern φ(x) and the history "
        "detectors at runtime *are* the verified automata: same patterns, same k.  F's "
        "state tells the guards what M orders (X2 → emergency reverse, X3 → planning); a "
        "detector in its alarm state raises σm12/σm13; σm12 is raised also by the "
        "`too_close` sensor (declared in `specs/M.yaml` and in the verified model: the "
        "detector may raise its alarm at any time while awake).\n"
        "* **Runtime verification**: after every run the log is replayed on the executed "
        "automaton (M/Gc or G) and, for supervised runs, its projection on Gc; a step the "
        "specs do not allow stops with `RuntimeVerificationError` naming the time, the "
        "state and the event.\n\n"
        "The supervisor's actions (`SupervisorParams`):\n\n"
        "| parameter | value | meaning |\n|---|---|---|\n"
        f"| planning_time | {sp.planning_time:g} s | time in S0 (slow ahead) before the new "
        "path is handed over (Σ01) |\n"
        f"| reverse_distance | {sp.reverse_distance:g} m | S9 backs off this far astern, "
        "then Σ90 hands over to planning |\n"
        f"| reverse_time | {sp.reverse_time:g} s | S9 ends after this in any case |\n"
        f"| cell | {sp.cell:g} m | cells of the online occupancy grid |\n"
        f"| safety | {sp.safety:g} m | planned paths keep this far from every return "
        "(half of it if no path exists otherwise) |\n"
        f"| min_radius | {sp.min_radius:g} m | the vehicle's minimum turning radius, for "
        "smoothing |\n\n"
        "*Emergency reverse* (S9) is ordered when the vehicle **wanders** in front of an "
        "obstacle — the history Σ24 Σ42 three times in a row (S2 ↔ S4 without getting "
        "past) — or comes **too close** to one.  *Real-time path planning* (S0) is "
        "ordered after the trap Σ12 Σ24 Σ41 has repeated k = 2 times, or after a reverse; "
        "the new path (the paper's C M N B) replaces the desired path; Σ01 wakes the "
        "detectors with their history cleared and F resets (σm41).\n")
    lines.append("\n### The real-time planner (`sim/planner.py`)\n\n"
                 "For S0 (Fig. 15): an online occupancy grid (10 m cells) marks every cell "
                 "a horizontal sonar return hits, every step of the run; planning inflates "
                 "the marked cells by the safety distance, runs A* on the 8-connected grid "
                 "(octile heuristic, no squeezing between diagonal cells; checked against "
                 "networkx's `astar_path` on random grids), shortcuts the cell path by line "
                 "of sight, and replaces every corner by an arc of the minimum turning "
                 "radius, dropping corners too tight for one.  Unknown cells count as "
                 "free, so a plan made before the area is explored may run into an unseen "
                 "wall; the detectors then catch the vehicle again and it plans anew with "
                 "what it has seen (deep_u_goal_behind, double_u).\n")
    return "".join(lines)


def results_section() -> str:
    """The library's results (this runs every scene: about 30 s on two cores)."""
    from sim.experiment.scenario import scenario_names
    from sim.experiment.suite import results_table, run_suite

    res = run_suite(scenario_names(), jobs=2, progress=None)
    met = sum(r.ok for r in res)
    return ("\n## Results of the scenario library\n\n"
            f"`des-auv scenarios run --all -j 2` — {len(scenario_names())} scenes, "
            f"{len(res)} runs, {met} met their expected outcome.  *path ratio* is the "
            "length flown over the length of the planner's path on the true map; *min "
            "clear* the horizontal clearance to any obstacle; *min alt* the distance to "
            "whatever lies below; *changes* the state changes of Gc (or G); *interv.* the "
            "supervisor's interventions (σm12, σm13); *trapped* the time inside runs of "
            "Σ12 Σ24 Σ41 repeated at least twice.  Each scene's expected outcome is in "
            "its file (`expect:`); `tools/make_library.py` writes all but the paper's two.\n\n"
            + results_table(res) + "\n")


PAPER_RUNS = [("paper_two_cubes", True, "two_cubes"),
              ("paper_semi_closed", False, "semi_closed_G"),
              ("paper_semi_closed", True, "semi_closed")]


def paper_section() -> str:
    from sim.experiment.scenario import SCENARIO_DIR, load_scenario
    from sim.output.figures import write_figures
    from sim.supervision.closed_loop import run_closed_loop

    out = ["\n## The paper's two results in closed loop\n\n"
           "Confirmed by `tests/sim/test_closed_loop.py`; `make demo` writes these figures "
           "(and the traces, logs and metrics) to `out/sim/`.\n"]
    figdir = ROOT / "docs" / "figures"
    for scene, sup, tag in PAPER_RUNS:
        sc = load_scenario(SCENARIO_DIR / f"{scene}.yaml")
        run = run_closed_loop(sc, sc.duration, supervised=sup)
        which = ("track", "states", "motion", "view3d") if scene == "paper_two_cubes" else (
            ("track", "grid") if sup else ("track",))
        write_figures(run, sc, figdir, which, prefix=f"{tag}_")
        ev = " ".join(run.event_string())
        who = "Gc under M" if sup else "G alone"
        out.append(f"\n### {scene}, {who}: {run.trace.outcome} at {run.trace.t[-1]:.0f} s"
                   f"\n\nEvents: `{ev}`\n\n")
        out += [f"![{scene} {w}](figures/{tag}_{w}.png)\n" for w in which]
    return "".join(out)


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
    out.append(paper_section())
    out.append(results_section())
    (ROOT / "docs" / "simulator.md").write_text("".join(out))
    print("wrote docs/simulator.md and docs/figures/*.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
