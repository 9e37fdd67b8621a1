"""``des-auv simulate``: run a scenario with one behaviour (or a schedule) and write the
trace, as a plugin of the des-auv command line (registered through the
``des_auv.commands`` entry point, so that des_auv never imports sim)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "simulate",
        help="run a scenario with a behaviour and write the trace",
        description="Run SCENARIO (sim/scenarios/*.yaml, or a path) with one behaviour, or "
                    "a schedule 'T:behaviour,…', and write trace.csv, trace.json, "
                    "metrics.json and trace.png to the output folder.",
        epilog="example: des-auv simulate sim/scenarios/paper_two_cubes.yaml "
               "--behaviour 'holding-distance + holding-altitude' --duration 300 -o out/run",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("scenario", help="scenario file, or a name in sim/scenarios/")
    p.add_argument("--behaviour", default="go-to-destination",
                   help="a behaviour, or a schedule such as '0:go-to-destination,60:emergency-yaw'")
    p.add_argument("--duration", type=float, default=1250.0, metavar="S",
                   help="simulated seconds (default 1250)")
    p.add_argument("--mode", choices=("TCLC", "PCLC"), default="TCLC",
                   help="go-to-destination's heading mode (default TCLC)")
    p.add_argument("--seed", type=int, default=0, help="seed for sonar noise and dropouts")
    p.add_argument("-o", "--output", metavar="DIR", help="folder for the trace and plots")
    p.add_argument("--json", action="store_true", help="print the metrics as JSON")
    p.set_defaults(handler=run_command)


def run_command(args: argparse.Namespace) -> int:
    from des_auv.errors import UsageError

    from .behaviours import BEHAVIOURS
    from .run import simulate
    from .scenario import SCENARIO_DIR, load_scenario

    path = Path(args.scenario)
    if not path.exists() and (SCENARIO_DIR / f"{args.scenario}.yaml").exists():
        path = SCENARIO_DIR / f"{args.scenario}.yaml"
    sc = load_scenario(path)
    spec = args.behaviour
    schedule: str | list[tuple[float, str]]
    if ":" in spec:
        schedule = []
        for part in spec.split(","):
            t, _, name = part.partition(":")
            try:
                schedule.append((float(t), name.strip()))
            except ValueError:
                raise UsageError(f"--behaviour: {part!r} is not 'seconds:behaviour'") from None
    else:
        schedule = spec
    for name in ([spec] if isinstance(schedule, str) else [n for _, n in schedule]):
        if name not in BEHAVIOURS:
            raise UsageError(f"--behaviour: unknown behaviour {name!r} (known: "
                             f"{', '.join(BEHAVIOURS)})")
    tr = simulate(sc, schedule, args.duration, seed=args.seed, mode=args.mode)
    clear = min(sc.world.clearance(x, y, z) for x, y, z in
                zip(tr.x[::4], tr.y[::4], tr.depth[::4], strict=True))
    metrics = {
        "scenario": sc.name, "outcome": tr.outcome, "time": float(tr.t[-1]),
        "path_length": float(sum(((tr.x[1:] - tr.x[:-1]) ** 2 + (tr.y[1:] - tr.y[:-1]) ** 2)
                                 ** 0.5)),
        "min_clearance": float(clear), "min_altitude": float(tr.altitude.min()),
        "expected": sc.expect,
    }
    if args.output:
        out = Path(args.output)
        out.mkdir(parents=True, exist_ok=True)
        tr.to_csv(out / "trace.csv")
        tr.to_json(out / "trace.json")
        (out / "metrics.json").write_text(json.dumps(metrics, indent=2) + "\n")
        try:
            tr.plot(out / "trace.png", sc)
        except Exception as exc:  # noqa: BLE001 - plots are optional (matplotlib extra)
            sys.stderr.write(f"note: no plot ({exc})\n")
    if args.json:
        sys.stdout.write(json.dumps(metrics) + "\n")
    else:
        said = {"goal": "reached the goal", "collision": "COLLIDED",
                "time": "time limit reached"}[tr.outcome]
        sys.stdout.write(f"{sc.name}: {said} after {metrics['time']:.1f} s, path "
                         f"{metrics['path_length']:.0f} m, min clearance "
                         f"{metrics['min_clearance']:.1f} m, min altitude "
                         f"{metrics['min_altitude']:.1f} m"
                         + (f"; written to {args.output}/" if args.output else "") + "\n")
    return 1 if tr.outcome == "collision" else 0
