"""``des-auv simulate`` and ``des-auv scenarios``: the simulator's commands, plugins of
the des-auv command line (registered through the ``des_auv.commands`` entry point, so
that des_auv never imports sim).

Exit codes are des-auv's (:class:`des_auv.shell.Exit`, docs/conventions.md): 0 the run
met the scene's expected outcome, 1 it missed it (or collided), 2 bad input or usage,
3 internal error (a campaign run that raised), 130 interrupted.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import sys
import time
import warnings
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from des_auv import shell

RAW = argparse.RawDescriptionHelpFormatter
MAX_DURATION = 86_400.0  # simulated seconds: a day (a trace of 10 Hz rows stays in memory)
MAX_JOBS = 256  # worker processes
MAX_RUNS = 1_000_000  # scenes a campaign samples
BACKENDS = ("python", "c")  # sim.supervision.closed_loop.BACKENDS (not imported: it is heavy)
VEHICLE_MODELS = ("reduced", "remus6dof")  # sim.control.loop.VEHICLE_MODELS
SONAR_MODELS = ("ray", "beam")  # sim.experiment.scenario.SONAR_MODELS


def _model_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--vehicle-model", choices=VEHICLE_MODELS, metavar="MODEL",
                   help="the vehicle: reduced (the fast kinematic model) or remus6dof (the "
                        "6-DOF REMUS 100); default: the scene's, else reduced")
    p.add_argument("--sonar-model", choices=SONAR_MODELS, metavar="MODEL",
                   help="the sonars: ray (nearest return of ideal rays) or beam (beam "
                        "patterns, threshold, incidence loss); default: the scene's, else ray")


def _with_models(sc: Any, args: argparse.Namespace) -> Any:
    """The scene with the models the command line chose."""
    from .experiment.scenario import with_models

    return with_models(sc, getattr(args, "vehicle_model", None),
                       getattr(args, "sonar_model", None))


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "simulate",
        help="run a scenario in closed loop (Gc under M, or G alone) and write the results",
        description="Run SCENARIO (a file, or a name in sim/scenarios/) in closed loop: by "
                    "default Gc under the supervisor M (specs/Gc.yaml, specs/M.yaml); with "
                    "--no-supervisor G alone (specs/G.yaml); with --behaviour one behaviour "
                    "or a schedule 'T:behaviour,…'.  Writes trace.csv, trace.json, "
                    "events.csv, plans.json, metrics.json, the scene (scene.yaml) and the "
                    "figures (track, states, motion, grid, view3d .png) to the output "
                    "folder.  Exit 1 when the run misses the scene's expected outcome.",
        epilog="example: des-auv simulate paper_semi_closed -o out/semi\n"
               "example: des-auv simulate paper_semi_closed --no-supervisor -o out/semi_G\n"
               "example: des-auv simulate sim/scenarios/cube_ahead.yaml --seed 3 --json",
        formatter_class=RAW,
    )
    p.add_argument("scenario", help="scenario file, or a name in sim/scenarios/")
    p.add_argument("--no-supervisor", action="store_true",
                   help="run G alone (the paper's automaton without M)")
    p.add_argument("--behaviour", metavar="NAME",
                   help="run one behaviour, or a schedule '0:go-to-destination,60:…', "
                        "instead of the automata")
    p.add_argument("--duration", type=shell.finite(0, MAX_DURATION, low_open=True),
                   metavar="S",
                   help="simulated seconds (default: the scene's duration)")
    p.add_argument("--heading-mode", "--mode", dest="mode", choices=("TCLC", "PCLC"),
                   default="TCLC", action=shell.DeprecatedAlias, old="--mode",
                   help="go-to-destination's heading mode (default TCLC)")
    p.add_argument("--seed", type=shell.seed(), default=0,
                   help="seed for sonar noise and dropouts (added to the scene's seed:)")
    p.add_argument("-o", "--output", metavar="DIR", help="folder for the results and figures")
    p.add_argument("--no-figures", action="store_true", help="write no figures")
    p.add_argument("--json", action="store_true", help="print the metrics as JSON")
    p.add_argument("--backend", choices=BACKENDS, default="python",
                   help="what steps the automaton: its Python tables, or the C code des-auv "
                        "codegen generates, compiled and loaded (the same run)")
    _model_options(p)
    p.set_defaults(handler=run_command)


def register_scenarios(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "scenarios",
        help="list the scenario library, or run it as a suite in parallel",
        description="The scenario library (sim/scenarios/).  'list' shows the scenes and "
                    "what each expects; 'run' runs scenes (Gc under M, and G alone where a "
                    "scene expects something of it) in worker processes with a progress "
                    "bar, prints a results table and exits 1 when a scene misses its "
                    "expected outcome.",
        epilog="example: des-auv scenarios list\n"
               "example: des-auv scenarios run --all -j 2\n"
               "example: des-auv scenarios run u_trap box_canyon --json",
        formatter_class=RAW,
    )
    ss = p.add_subparsers(dest="action", metavar="ACTION")
    ss.required = True
    ls = ss.add_parser("list", help="the scenes and their expected outcomes")
    ls.add_argument("--json", action="store_true")
    ls.set_defaults(handler=list_command)
    r = ss.add_parser("run", help="run scenes and check their expected outcomes",
                      epilog="example: des-auv scenarios run --all -j 2 -o out/suite",
                      formatter_class=RAW)
    r.add_argument("names", nargs="*", metavar="NAME", help="scene names or files")
    r.add_argument("--all", action="store_true", help="every scene of the library")
    r.add_argument("-j", "--jobs", type=shell.count(MAX_JOBS), default=2, metavar="N",
                   help="worker processes (default 2)")
    r.add_argument("--seed", type=shell.seed(), default=0)
    r.add_argument("-o", "--output", metavar="DIR",
                   help="also write the results table (results.md) and JSON there")
    r.add_argument("--json", action="store_true", help="print the results as JSON")
    _model_options(r)
    r.set_defaults(handler=suite_command)


def _said(outcome: str) -> str:
    return {"goal": "reached the goal", "collision": "COLLIDED",
            "time": "time limit reached",
            "surfaced": "ended the episode at the surface (surface and report)"}.get(
                outcome, outcome)


def _keep_scene(scenario: str, out: Path) -> None:
    """The scene beside its run (scene.yaml): des-auv report draws the track over it."""
    from .experiment.scenario import find_scenario

    (out / "scene.yaml").write_bytes(find_scenario(scenario).read_bytes())


def run_command(args: argparse.Namespace) -> int:
    from des_auv.errors import UsageError

    from .experiment.scenario import find_scenario, load_scenario

    sc = _with_models(load_scenario(find_scenario(args.scenario)), args)
    duration = args.duration if args.duration is not None else sc.duration
    if duration <= 0:
        raise UsageError("--duration must be positive")
    if args.output is not None:
        shell.output_dir(args.output)
    if args.behaviour:
        return _behaviour_run(args, sc, duration)
    from .experiment.metrics import check_expectation, run_metrics
    from .output.files import json_safe, write_run
    from .supervision.closed_loop import run_closed_loop

    supervised = not args.no_supervisor
    t0 = time.perf_counter()
    run = run_closed_loop(sc, duration, supervised=supervised, seed=args.seed + sc.seed,
                          mode=args.mode,
                          backend=args.backend)
    wall = time.perf_counter() - t0
    m = run_metrics(run, sc)
    kind = "supervised" if supervised else "unsupervised"
    exp = sc.expect.get(kind, {})
    missed = check_expectation(m, exp, run.trace.state, run.event_string())
    m.update(expected=exp, missed=missed, wall_time=round(wall, 3),
             speed_up=round(float(run.trace.t[-1]) / wall, 1) if wall > 0 else None)
    if args.output:
        write_run(run, sc, m, Path(args.output), figures=not args.no_figures)
        _keep_scene(args.scenario, Path(args.output))
    if args.json:
        sys.stdout.write(json.dumps(json_safe(m)) + "\n")
    else:
        who = "Gc under M" if supervised else "G alone"
        ev = run.event_string()
        shown = " ".join(ev[:24]) + (" …" if len(ev) > 24 else "")
        sys.stdout.write(
            f"{sc.name} ({who}): {_said(run.trace.outcome)} after {m['time']:.1f} s — "
            f"path {m['path_length']:.0f} m, min clearance {m['min_clearance']:.1f} m, "
            f"min altitude {m['min_altitude']:.1f} m, {m['state_changes']} state changes, "
            f"{m['interventions']} interventions, trapped {m['time_trapped']:.0f} s\n"
            f"  events: {shown or '(none)'}\n")
        for p in run.plans:
            path = p["path"] or []
            shown_pts = [*path[:-1:max(1, len(path) // 5)], *path[-1:]]
            pts = " → ".join(f"({x:.0f}, {y:.0f})" for x, y in shown_pts)
            sys.stdout.write(f"  planned at t = {p['time']:.1f} s: {pts or 'no path'}\n")
        if exp:
            sys.stdout.write("  expected outcome: " + ("met" if not missed else
                                                       "MISSED — " + "; ".join(missed))
                             + "\n")
        known = sc.known_failure.get(kind)
        if known:
            from .experiment.metrics import worse_than_known

            worse = worse_than_known(m, known) if missed else []
            sys.stdout.write(f"  known failure of this scene: {known}"
                             + ("" if missed else " — but it met its expectation now")
                             + (" — and it does WORSE: " + "; ".join(worse) if worse else "")
                             + "\n")
        if args.output:
            sys.stdout.write(f"  written to {args.output}/\n")
    return shell.verdict(not missed and run.trace.outcome != "collision")


def _behaviour_run(args: argparse.Namespace, sc: Any, duration: float) -> int:
    from des_auv.errors import UsageError

    from .control.behaviours import BEHAVIOURS
    from .control.loop import simulate

    spec = args.behaviour
    schedule: str | list[tuple[float, str]]
    if ":" in spec:
        schedule = []
        for part in spec.split(","):
            t, _, name = part.partition(":")
            try:
                at = float(t)
            except ValueError:
                raise UsageError(f"--behaviour: {part!r} is not 'seconds:behaviour'") from None
            if not math.isfinite(at) or at < 0:
                raise UsageError(f"--behaviour: {part!r}: the time must be a finite number "
                                 f"of seconds, 0 or more")
            schedule.append((at, name.strip()))
    else:
        schedule = spec
    for name in ([spec] if isinstance(schedule, str) else [n for _, n in schedule]):
        if name not in BEHAVIOURS:
            raise UsageError(f"--behaviour: unknown behaviour {name!r} (known: "
                             f"{', '.join(BEHAVIOURS)})")
    tr = simulate(sc, schedule, duration, seed=args.seed + sc.seed, mode=args.mode)
    from .experiment.metrics import clearances

    clear = float(clearances(sc, tr.x[::4], tr.y[::4], tr.depth[::4]).min())
    metrics = {
        "scenario": sc.name, "behaviour": spec, "outcome": tr.outcome,
        "time": float(tr.t[-1]),
        "path_length": float(sum(((tr.x[1:] - tr.x[:-1]) ** 2 + (tr.y[1:] - tr.y[:-1]) ** 2)
                                 ** 0.5)),
        "min_clearance": float(clear), "min_altitude": float(tr.altitude.min()),
    }
    if args.output:
        from .output.files import json_safe

        out = Path(args.output)
        tr.to_csv(out / "trace.csv")
        tr.to_json(out / "trace.json")
        (out / "metrics.json").write_text(json.dumps(json_safe(metrics), indent=2) + "\n")
        _keep_scene(args.scenario, out)
        if not args.no_figures:
            from .output.figures import plot_trace

            try:
                plot_trace(tr, out / "trace.png", sc)
            except Exception as exc:  # noqa: BLE001 - plots are optional (matplotlib extra)
                sys.stderr.write(f"note: no plot ({exc})\n")
    if args.json:
        from .output.files import json_safe

        sys.stdout.write(json.dumps(json_safe(metrics)) + "\n")
    else:
        sys.stdout.write(f"{sc.name} ({spec}): {_said(tr.outcome)} after "
                         f"{metrics['time']:.1f} s, path {metrics['path_length']:.0f} m, min "
                         f"clearance {metrics['min_clearance']:.1f} m, min altitude "
                         f"{metrics['min_altitude']:.1f} m"
                         + (f"; written to {args.output}/" if args.output else "") + "\n")
    return shell.verdict(tr.outcome != "collision")


def list_command(args: argparse.Namespace) -> int:
    from .experiment.scenario import SCENARIO_DIR, load_scenario, scenario_names

    rows: list[dict[str, Any]] = []
    for n in scenario_names():
        sc = load_scenario(SCENARIO_DIR / f"{n}.yaml")
        rows.append({"name": n, "description": sc.description, "duration": sc.duration,
                     "expect": sc.expect})
    if args.json:
        sys.stdout.write(json.dumps(rows) + "\n")
        return 0
    w = max(len(r["name"]) for r in rows)
    for r in rows:
        runs = " + G alone" if "unsupervised" in r["expect"] else ""
        sys.stdout.write(f"{r['name'].ljust(w)}  {r['description']} "
                         f"[{r['duration']:.0f} s, Gc+M{runs}]\n")
    where = SCENARIO_DIR  # outside the working folder: the absolute path
    with contextlib.suppress(ValueError):
        where = SCENARIO_DIR.relative_to(Path.cwd())
    sys.stdout.write(f"{len(rows)} scenarios in {where}/\n")
    return 0


def suite_command(args: argparse.Namespace) -> int:
    from des_auv.errors import UsageError

    from .experiment.scenario import find_scenario, scenario_names
    from .experiment.suite import results_table, run_suite
    from .output.files import json_safe

    if args.all and args.names:
        raise UsageError("scenarios run: give --all or names, not both")
    names = scenario_names() if args.all else list(args.names)
    if not names:
        raise UsageError("scenarios run: name the scenes to run, or --all")
    for n in names:
        find_scenario(n)  # unknown names fail before any work starts
    if args.output is not None:
        shell.output_dir(args.output)
    t0 = time.perf_counter()
    res = run_suite(names, jobs=args.jobs, seed=args.seed,
                    progress=None if args.json else sys.stderr,
                    vehicle_model=args.vehicle_model, sonar_model=args.sonar_model)
    wall = time.perf_counter() - t0
    failed = [r for r in res if not r.ok]
    data = {"wall_time": round(wall, 2), "runs": len(res), "missed": len(failed),
            "results": [json_safe(r.as_dict()) for r in res]}
    table = results_table(res)
    known = sum(1 for r in res if r.ok and r.known_failure)
    summary = (f"{sum(1 for r in res if r.met)}/{len(res)} runs met their expected outcome"
               f", {known} known failure{'s' if known != 1 else ''}, {len(failed)} "
               f"unexpected ({len(names)} scenes, {wall:.1f} s with {args.jobs} worker"
               f"{'s' if args.jobs != 1 else ''})")
    if args.output:
        out = Path(args.output)
        (out / "results.md").write_text(table + "\n\n" + summary + "\n", encoding="utf-8")
        (out / "results.json").write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    if args.json:
        sys.stdout.write(json.dumps(data) + "\n")
    else:
        sys.stdout.write(table + "\n" + summary + "\n")
    return shell.verdict(not failed)


class _LegacyCampaignForms(argparse._SubParsersAction):  # type: ignore[type-arg]
    """``campaign``'s actions, with the forms of the release before ``run``/``resume``
    still read for one release, with a warning: ``campaign FILE…`` is ``campaign run
    FILE…``.  (argparse checks an action's name against ``choices`` before it calls the
    action, so the choices answer yes to any name and the call sorts them out.)"""

    class _AnyName(Mapping[str, Any]):
        """The actions, as argparse's ``choices``: every name is one (see above)."""

        def __init__(self, actions: dict[str, Any]) -> None:
            self.actions = actions

        def __contains__(self, key: object) -> bool:
            return True

        def __getitem__(self, key: str) -> Any:
            return self.actions[key]

        def __iter__(self) -> Iterator[str]:
            return iter(self.actions)

        def __len__(self) -> int:
            return len(self.actions)

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.choices = self._AnyName(self._name_parser_map)  # type: ignore[assignment]

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: Any, option_string: str | None = None) -> None:
        if values and values[0] not in self._name_parser_map:
            if values[0].startswith("-") or not values[0]:
                parser.error(f"unknown action {values[0]!r} (run, resume or report)")
            warnings.warn(f"'des-auv campaign {values[0]} …' is deprecated: say "
                          f"'des-auv campaign run {values[0]} …'", DeprecationWarning,
                          stacklevel=2)
            values = ["run", *values]
        super().__call__(parser, namespace, values, option_string)


def _run_options(p: argparse.ArgumentParser) -> None:
    """The options of running a campaign, started or resumed."""
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler (tcp://HOST:PORT) instead of a "
                        "LocalCluster")
    p.add_argument("--workers", type=shell.count(MAX_JOBS), metavar="N",
                   help="LocalCluster worker processes (default: one per core)")
    p.add_argument("--no-report", action="store_true", help="write no report at the end")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--backend", choices=BACKENDS, default="python",
                   help="what steps the automata: their Python tables, or the generated C "
                        "code (the same rows)")


def register_campaign(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "campaign",
        help="run sampled scenes of scene families on a Dask cluster: run, resume, report",
        description="'campaign run FILE…' runs the first N scenes sampled from FAMILY "
                    "files (sim/families/*.yaml) or a campaign file that weighs several "
                    "(sim/families/standard.yaml), each in every mode, on "
                    "dask.distributed: a LocalCluster of one worker per core, or "
                    "--scheduler.  One row per run goes to DIR/rows.jsonl as it finishes "
                    "(rows.parquet and rows.csv at the end), the failing runs' traces to "
                    "DIR/traces/, the report to DIR/report/.  'campaign resume DIR' "
                    "finishes a campaign stopped midway; 'campaign report DIR' writes and "
                    "prints its statistics.  Exit 0 when every run finished (whatever its "
                    "outcome: a campaign measures rates), 2 bad input, 3 when a run raised "
                    "(an 'error' row: a bug), 130 interrupted.",
        epilog="example: des-auv campaign run sim/families/standard.yaml --runs 1000 "
               "-o out/std\n"
               "example: des-auv campaign run sim/families/u_trap.yaml --runs 50 --modes "
               "supervised,G\n"
               "example: des-auv campaign resume out/std\n"
               "example: des-auv campaign report out/std",
        formatter_class=RAW,
    )
    # the form of the release before: 'campaign --resume DIR' (deprecated)
    p.add_argument("--resume", metavar="DIR", help=argparse.SUPPRESS)
    p.add_argument("--scheduler", dest="legacy_scheduler", help=argparse.SUPPRESS)
    p.add_argument("--workers", dest="legacy_workers", type=shell.count(MAX_JOBS),
                   help=argparse.SUPPRESS)
    p.add_argument("--no-report", dest="legacy_no_report", action="store_true",
                   help=argparse.SUPPRESS)
    p.add_argument("--quiet", dest="legacy_quiet", action="store_true",
                   help=argparse.SUPPRESS)
    ss = p.add_subparsers(dest="action", metavar="ACTION", action=_LegacyCampaignForms)
    r = ss.add_parser("run", help="sample scenes from families and run them",
                      epilog="example: des-auv campaign run sim/families/standard.yaml "
                             "--runs 1000 -o out/std", formatter_class=RAW)
    r.add_argument("inputs", nargs="+", metavar="FILE", help="family or campaign files")
    r.add_argument("--runs", type=shell.count(MAX_RUNS), metavar="N",
                   help="scenes to sample (default 20)")
    r.add_argument("--seed", type=shell.seed(),
                   help="sampling seed (default: the campaign's, or 0)")
    r.add_argument("--modes", metavar="M[:SHARE],…",
                   help="supervised and/or G, each on a share of the scenes "
                        "(e.g. supervised,G:0.2; default: the campaign's, or supervised)")
    r.add_argument("-o", "--output", metavar="DIR",
                   help="campaign folder (default out/campaign/NAME)")
    _model_options(r)
    _run_options(r)
    r.set_defaults(handler=campaign_run)
    m = ss.add_parser("resume", help="finish a campaign stopped midway, as it was started",
                      epilog="example: des-auv campaign resume out/std", formatter_class=RAW)
    m.add_argument("folder", metavar="DIR", help="the campaign folder")
    _run_options(m)
    m.set_defaults(handler=campaign_resume)
    t = ss.add_parser("report", help="write and print a campaign's statistics",
                      epilog="example: des-auv campaign report out/std", formatter_class=RAW)
    t.add_argument("folder", metavar="DIR", help="the campaign folder")
    t.add_argument("-o", "--output", metavar="DIR",
                   help="the report's folder (default DIR/report)")
    t.set_defaults(handler=campaign_report)
    p.set_defaults(handler=_campaign_without_action)


def _modes_arg(text: str) -> dict[str, float]:
    from des_auv.errors import UsageError

    from .experiment.campaign import MODES

    out: dict[str, float] = {}
    for part in filter(None, (s.strip() for s in text.split(","))):
        name, _, share = part.partition(":")
        if name not in MODES:
            raise UsageError(f"--modes: unknown mode {name!r} (known: {', '.join(MODES)})")
        try:
            v = float(share) if share else 1.0
        except ValueError:
            raise UsageError(f"--modes: share {share!r} of {name} is not a number") from None
        if not 0 < v <= 1:
            raise UsageError(f"--modes: share of {name} must be in (0, 1], not {share}")
        out[name] = v
    if not out:
        raise UsageError("--modes: name supervised and/or G")
    return out


def _campaign_without_action(args: argparse.Namespace) -> int:
    from des_auv.errors import UsageError

    if args.resume:  # the form of the release before
        warnings.warn("'des-auv campaign --resume DIR' is deprecated: say 'des-auv "
                      "campaign resume DIR'", DeprecationWarning, stacklevel=1)
        args.folder = args.resume
        for name in ("scheduler", "workers", "no_report", "quiet"):
            setattr(args, name, getattr(args, f"legacy_{name}"))
        args.backend = "python"
        return campaign_resume(args)
    raise UsageError("campaign: say what to do — run FILE…, resume DIR or report DIR "
                     "(des-auv campaign --help)")


def campaign_report(args: argparse.Namespace) -> int:
    from .experiment.report import build_report

    shell.output_dir(args.output)
    sys.stdout.write(build_report(args.folder, args.output))
    return shell.Exit.OK


def campaign_run(args: argparse.Namespace) -> int:
    from .experiment.campaign import load_campaign, with_settings

    if args.resume:
        from des_auv.errors import UsageError

        raise UsageError("campaign run starts a campaign; to finish one: campaign resume DIR")
    camp = load_campaign(args.inputs)
    runs = 20 if args.runs is None else args.runs  # (argparse: 1 or more)
    if args.seed is not None:
        camp.seed = args.seed
    if args.modes:
        camp.modes = _modes_arg(args.modes)
    camp = with_settings(camp, {k: v for k, v in (("vehicle_model", args.vehicle_model),
                                                  ("sonar_model", args.sonar_model)) if v})
    folder = Path(args.output or f"out/campaign/{camp.name}")
    shell.output_dir(str(folder))
    return _run(args, camp, runs, folder, resume=False)


def campaign_resume(args: argparse.Namespace) -> int:
    from .experiment.campaign import load_resume

    camp, runs = load_resume(args.folder)
    return _run(args, camp, runs, Path(args.folder), resume=True)


def _run(args: argparse.Namespace, camp: Any, runs: int, folder: Path, *,
         resume: bool) -> int:
    from .experiment.campaign import run_campaign, summary_counts
    from .experiment.report import build_report

    t0 = time.perf_counter()
    try:
        rows = run_campaign(camp, runs, folder, scheduler=args.scheduler,
                            workers=args.workers, resume=resume,
                            progress=None if args.quiet else sys.stderr,
                            backend=args.backend)
    except KeyboardInterrupt:
        sys.stderr.write(f"\ninterrupted: the finished runs are in {folder}/rows.jsonl; "
                         f"des-auv campaign resume {folder} finishes it\n")
        return shell.Exit.INTERRUPTED
    wall = time.perf_counter() - t0
    errors = [r for r in rows if r["outcome"] == "error"]
    for mode, counts in summary_counts(rows).items():
        sys.stdout.write(f"{'Gc+M' if mode == 'supervised' else 'G alone'}: "
                         + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())) + "\n")
    sys.stdout.write(f"{len(rows)} runs in {folder}/ ({wall:.0f} s this session)\n")
    if not args.no_report:
        build_report(folder)
        sys.stdout.write(f"report: {folder}/report/report.md\n")
    for r in errors[:5]:
        sys.stderr.write(f"error in run {r['key']}: {r.get('error')}\n")
    if errors:
        sys.stderr.write(f"internal error: {len(errors)} run{'s' if len(errors) > 1 else ''}"
                         f" raised (the 'error' rows of {folder}/rows.jsonl; please report "
                         f"them)\n")
    return shell.Exit.INTERNAL if errors else shell.Exit.OK


# ----------------------------------------------------------------------------- report
def register_report(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "report",
        help="one self-contained HTML page of models, verdicts, proofs, campaigns and runs",
        description="Write one HTML file (inline SVG, CSS and script; it makes no network "
                    "request) that shows each MODEL drawn, searchable, with its check "
                    "verdicts and each failing property's witness stepped through the "
                    "diagram; with --supervisor, verify's verdicts on the closed loop (the "
                    "first MODEL it supervises is the plant, and its automaton F is drawn "
                    "too); with --certificates, each certificate of des-auv prove and what "
                    "the independent checker says of it now; with --campaign, the rates per "
                    "family with Wilson intervals and the failing runs' tracks; with --run, "
                    "a des-auv simulate folder with a time slider.",
        epilog="example: des-auv report specs/G.yaml specs/Gc.yaml --supervisor specs/M.yaml "
               "--run out/semi -o out/report.html\n"
               "example: des-auv report --campaign out/standard -o out/campaign.html",
        formatter_class=RAW,
    )
    p.add_argument("models", nargs="*", metavar="MODEL",
                   help="automata to draw and check (a file of several — a Waters module, "
                        "CIF — gives each; FILE#NAME one)")
    p.add_argument("--supervisor", metavar="SUP",
                   help="a supervisor spec: verify it on the first MODEL it supervises")
    p.add_argument("--certificates", metavar="DIR",
                   help="a folder of des-auv prove's certificates")
    p.add_argument("--campaign", metavar="DIR", help="a des-auv campaign run folder")
    p.add_argument("--run", metavar="DIR", action="append", default=[],
                   help="a des-auv simulate output folder (repeat for several)")
    p.add_argument("--title", default="des-auv report", help="the page's title")
    p.add_argument("-o", "--output", required=True, metavar="FILE",
                   help="the HTML file to write")
    p.set_defaults(handler=report_command)


def report_command(args: argparse.Namespace) -> int:
    from des_auv import cli as des_cli
    from des_auv.errors import DesError, UsageError
    from des_auv.outputs import write_text
    from des_auv.webreport import (
        Page,
        certificates_section,
        model_section,
        render_page,
        verify_section,
    )

    from .output.webreport import campaign_section, run_section

    if not (args.models or args.campaign or args.run or args.certificates):
        raise UsageError("report: nothing to show: give MODEL files, --campaign, --run or "
                         "--certificates")
    if args.supervisor and not args.models:
        raise UsageError("report --supervisor needs the MODEL it supervises")
    shell.output_file(args.output)
    models = [model for m in args.models for model in des_cli.load_models(m)]
    page = Page(args.title)
    sup_plant = None
    if args.supervisor:
        sup = des_cli.load_supervisor(args.supervisor)
        errors = []
        for i, (aut, src) in enumerate(models):
            try:
                verify_sec = verify_section(aut, src, sup, args.supervisor, f"m{i}")
                sup_plant = i
                break
            except DesError as exc:
                errors.append(f"{src}: {exc}")
        if sup_plant is None:
            raise UsageError(f"--supervisor {args.supervisor} supervises none of the models: "
                             + "; ".join(errors))
        models.append((sup.automaton, f"{args.supervisor} (its automaton F)"))
    if models:
        page.sections.append(model_section(models))
    if sup_plant is not None:
        page.sections.append(verify_sec)
    if args.certificates:
        page.sections.append(certificates_section(Path(args.certificates)))
    if args.campaign:
        page.sections.append(campaign_section(Path(args.campaign)))
    if args.run:
        page.sections.append(run_section([Path(r) for r in args.run]))
    text = render_page(page)
    write_text(args.output, text)
    sys.stdout.write(f"report: {args.output} ({len(text.encode()) / 1e6:.2f} MB; "
                     f"{', '.join(s.title.lower() for s in page.sections)})\n")
    return int(shell.Exit.OK)
