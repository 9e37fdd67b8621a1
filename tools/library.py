"""Maintain the scene library (sim/scenarios/): family instances, and known failures —
the one tool that writes scene files (tests/test_library_tool.py).  The hand-designed
scenes (the paper's, open_water … reduced_sonar_range) are edited by hand; this tool
rewrites only the fam_*/reg_* scenes it generates, and only the known_failure marks of
the others — never an expectation.

    python tools/library.py families [--seed 100] [--per-family 1] [--more u_trap=2,…]
        write sim/scenarios/fam_<family>_<i>.yaml (clean) and fam_<family>_<i>_noisy.yaml
        for every family in sim/families/ — each with its expectation for Gc under M
        and for G alone (below) and the vehicle's safety radius declared — and the
        regression scenes reg_<family>_<seed>_<index>.yaml (REGRESSIONS: family scenes
        a campaign once failed under M) and reg_<campaign>_<family>_<index>.yaml
        (CAMPAIGN_REGRESSIONS: scenes of a campaign file's families, with its settings —
        the 6-DOF vehicle, beam sonars, currents — that it failed under M;
        SETTINGS_REGRESSIONS: the same for a campaign run with settings on its command
        line, reg_<campaign>_6dof_<family>_<index>.yaml for --vehicle-model remus6dof);
    python tools/library.py mark [-j 2]
        run the whole library and, for every run that misses its expectation, write
        ``known_failure: {run: {reason, outcome, min_clearance}}`` into the scene — the
        reason (what it missed) and the failure it shows: its outcome and its measured
        clearance (rounded down, with 5 cm to spare), so that a marked run that does
        worse fails the suite; a mark whose run now meets its expectation is removed.
        Expectations are never touched: a failing run stays in the library, marked,
        until it is fixed.

Expectations by family (what each run is *meant* to do):

* Gc under M reaches the goal in every family;
* G alone livelocks on (Σ12 Σ24 Σ41) in a U-trap (the paper's Fig. 6 in many sizes) and
  never arrives — three rounds at least, read through the hand-overs Σ24/Σ42 between
  emergency-yaw and holding-distance that a rotated U brings (specs/M.yaml reads the
  cycle the same way); in a maze it is only expected to stay safe (a reactive G has no way to
  solve a maze); everywhere else it is expected to reach the goal;
* every run keeps the vehicle's declared safety radius and depth envelope
  (sim.experiment.metrics.check_expectation enforces both on every run).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from des_auv import shell  # noqa: E402

SCENES = ROOT / "sim" / "scenarios"  # (the tests point it at a copy)
MARGIN = 0.05  # metres a marked run's measured bound is kept below what it measured
NOISE = {"noise": 5.0, "dropout": 0.1, "beam_width": 6.0}
SAFETY_RADIUS = 10.0
# read through the hand-overs Σ24/Σ42, as M's trap detector and verify's livelock do
LIVELOCK = {"pattern": ["s12", "s24", "s41"], "at_least": 3, "interleaved": ["s24", "s42"]}
DURATION = {"u_trap": 5000, "maze": 7000}


def unsupervised_expectation(family: str) -> dict[str, Any]:
    if family == "u_trap":
        return {"outcome": "time", "repeats": dict(LIVELOCK)}
    if family == "maze":
        return {"outcome": "safe"}
    return {"outcome": "goal"}


def _flow(data: Any) -> str:
    if isinstance(data, str):
        return json.dumps(data, ensure_ascii=False)  # a JSON string is a YAML scalar
    text = yaml.safe_dump(data, default_flow_style=True, sort_keys=False, width=200)
    return text.strip().removesuffix("...").strip()


def _write(path: Path, doc: dict[str, Any], comment: str) -> None:
    """A scene file in the library's hand-written style: one line per obstacle."""
    lines = [f"# {comment}"]
    for key in ("name", "description", "family", "bounds", "seabed"):
        if key in doc:
            lines.append(f"{key}: {_flow(doc[key])}")
    lines.append("obstacles:")
    lines += [f"  - {_flow(ob)}" for ob in doc["obstacles"]] or ["  []"]
    for key in ("start", "goal", "current", "sonar", "vehicle", "duration", "seed"):
        if key in doc:
            lines.append(f"{key}: {_flow(doc[key])}")
    lines.append("expect:")
    for run, exp in doc["expect"].items():
        lines.append(f"  {run}: {_flow(exp)}")
    if doc.get("known_failure"):
        lines.append("known_failure:")
        for run, mark in doc["known_failure"].items():
            lines.append(f"  {run}: {_flow(mark)}")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def _marks(path: Path) -> dict[str, Any]:
    """The known_failure marks a scene file holds now (kept when it is rewritten)."""
    if not path.exists():
        return {}
    doc = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    return dict(doc.get("known_failure") or {})


# Scenes of the families that a campaign once failed under M, kept as regression scenes
# (clean, as sampled): (family, seed, index, what went wrong)
REGRESSIONS = [
    ("u_trap", 2026, 70, "M handed its path over by the clock still facing the wall, "
     "six times, and surfaced"),
    ("u_trap", 2026, 109, "M's turn onto its path round an arm's end was cut short by "
     "backing, until the budget of six was spent"),
]


# Scenes of a campaign's families (with the campaign's settings: the vehicle and sonar
# models, the water) that it failed under M: (campaign file, family entry, index, what
# went wrong) — the 6-DOF campaign's failures (docs/campaigns.md, "The 6-DOF vehicle");
# and of a campaign run with settings on its command line (--vehicle-model,
# --sonar-model): (those settings, campaign file, family entry, index, what went wrong)
SIX = "sim/families/standard_6dof.yaml"
ON_6DOF = {"vehicle_model": "remus6dof", "sonar_model": "beam"}
CAMPAIGN_REGRESSIONS: list[tuple[str, str, int, str]] = [
    (SIX, "u_trap_noisy", 14, "S9 astern: the hull's heading swung and its stern met the "
     "arm beside it, in a current; passes since S9's astern_swing_deg"),
    (SIX, "u_trap_noisy", 57, "S9 astern in a current: the stern met a wall it never saw; "
     "passes since S9's astern_swing_deg"),
    (SIX, "u_trap_noisy", 103, "no path (Σ0f), then S9 astern into the U's corner; passes "
     "since S9's astern_swing_deg"),
    (SIX, "wall_noisy", 52, "S9 at the wall's end, swinging into it: the swing went "
     "uncounted while the map, not the forward sonar, kept it astern; passes since it "
     "counts"),
    (SIX, "clutter_noisy", 51, "S9 past a pillar, 1 cm from it; passes since the swing "
     "counts across S9's reasons to back"),
    (SIX, "clutter_noisy", 46, "S9 from a pillar dead ahead, then, swung, a turn away the "
     "shortest way across it, 8 m off; passes since the turn goes the side chosen"),
    (SIX, "corridor", 30, "M planned nine times in a row (σm12 after each hand-over): a "
     "loop of M in a clean corridor; passes since Y_v|v| = −1.31e2"),
    (SIX, "cubes", 93, "S9, swung astern (the hull spins astern since Y_v|v| = "
     "−1.31e2), then a 225° turn away ahead the side chosen at the episode's start, its "
     "bow past a cube 9.4 m off; passes since the side is chosen at the swing"),
]
SETTINGS_REGRESSIONS: list[tuple[dict[str, str], str, str, int, str]] = [
    (ON_6DOF, "sim/families/stretched.yaml", "clutter_stretched", 28, "S9 swung astern to "
     "port, then turned away to starboard, the side chosen at the episode's start, back "
     "across the pillar it had backed from, 8.4 m off; passes since the side is chosen "
     "at the swing"),
]


def _campaign_scene(campaign_file: str, entry_name: str, i: int, why: str,
                    settings: dict[str, str] | None = None) -> str:
    """Write scene ``i`` of a campaign's family entry (its seed, its settings — and
    ``settings``, as a campaign run's command line sets them) as a regression scene, the
    family's expectations and the marks it holds kept."""
    from sim.experiment.campaign import load_campaign, with_settings
    from sim.experiment.families import sample_scene

    camp = with_settings(load_campaign([ROOT / campaign_file]), settings or {})
    entry = next(e for e in camp.entries if e.name == entry_name)
    fam = entry.family()
    d, params = sample_scene(fam, camp.seed, i)
    suffix = "_6dof" if (settings or {}).get("vehicle_model") == "remus6dof" else ""
    name = f"reg_{camp.name}{suffix}_{entry_name}_{i}"
    d.pop("expect", None)
    d["vehicle"] = {**d.get("vehicle", {}), "safety_radius": SAFETY_RADIUS}
    if fam.template in DURATION:
        d["duration"] = DURATION[fam.template]
    d["expect"] = {"supervised": {"outcome": "goal"},
                   "unsupervised": unsupervised_expectation(fam.template)}
    d["name"] = name
    d["seed"] = i  # the campaign ran sample i with noise seed i
    d["family"] = {"name": entry_name, "seed": camp.seed, "index": i}
    d["description"] = f"{fam.description}: " + ", ".join(
        f"{k} {v}" for k, v in params.items())
    d["known_failure"] = _marks(SCENES / f"{name}.yaml")
    ran = "".join(f" --{k.replace('_', '-')} {v}" for k, v in (settings or {}).items())
    _write(SCENES / f"{name}.yaml", d,
           f"Generated by tools/library.py from {campaign_file}{ran} (family {entry_name}, "
           f"seed {camp.seed}, index {i}): a regression scene, failed under M ({why}); "
           f"the expectations are the family's.")
    return name


def _family_scene(fam_name: str, seed: int, i: int, name: str, noisy: bool,
                  comment: str) -> None:
    from sim.experiment.families import FAMILY_DIR, load_family, sample_scene

    fam = load_family(FAMILY_DIR / f"{fam_name}.yaml")
    d, params = sample_scene(fam, seed, i)
    d.pop("expect", None)
    d["vehicle"] = {"safety_radius": SAFETY_RADIUS}
    if fam_name in DURATION:
        d["duration"] = DURATION[fam_name]
    d["expect"] = {"supervised": {"outcome": "goal"},
                   "unsupervised": unsupervised_expectation(fam_name)}
    shown = ", ".join(f"{k} {v}" for k, v in params.items())
    d["name"] = name
    d["family"] = {"name": fam_name, "seed": seed, "index": i}
    d["description"] = (f"{fam.description} ({shown})"
                        + ("; sonar σ 5 m, 10 % dropouts, 6° beam" if noisy else ""))
    if noisy:
        d["sonar"] = dict(NOISE)
    d["known_failure"] = _marks(SCENES / f"{name}.yaml")
    _write(SCENES / f"{name}.yaml", d, comment)


def families(seed: int, per_family: int, more: dict[str, int]) -> int:
    from sim.experiment.families import family_names

    n = 0
    for fam_name in family_names():
        for i in range(more.get(fam_name, per_family)):
            for noisy in (False, True):
                _family_scene(fam_name, seed, i,
                              f"fam_{fam_name}_{i}" + ("_noisy" if noisy else ""), noisy,
                              f"Generated by tools/library.py from sim/families/"
                              f"{fam_name}.yaml (seed {seed}, index {i}); the expectations "
                              f"are the family's.")
                n += 1
    for fam_name, rseed, i, why in REGRESSIONS:
        _family_scene(fam_name, rseed, i, f"reg_{fam_name}_{rseed}_{i}", False,
                      f"Generated by tools/library.py from sim/families/{fam_name}.yaml "
                      f"(seed {rseed}, index {i}): a regression scene, once failed under M "
                      f"({why}); the expectations are the family's.")
        n += 1
    for camp_file, entry_name, i, why in CAMPAIGN_REGRESSIONS:
        _campaign_scene(camp_file, entry_name, i, why)
        n += 1
    for settings, camp_file, entry_name, i, why in SETTINGS_REGRESSIONS:
        _campaign_scene(camp_file, entry_name, i, why, settings)
        n += 1
    print(f"wrote {n} scenes")
    return 0


def _set_known(path: Path, run: str, mark: dict[str, Any] | None) -> None:
    """Add, replace or remove one ``known_failure`` entry, leaving the rest of the file
    as it is (its comments, its expectations, its layout)."""
    text = path.read_text(encoding="utf-8").rstrip("\n").split("\n")
    start = next((k for k, ln in enumerate(text) if ln.startswith("known_failure:")), None)
    entries: dict[str, Any] = {}
    if start is not None:
        end = start + 1
        while end < len(text) and text[end].startswith("  "):
            end += 1
        entries = dict(yaml.safe_load("\n".join(text[start:end]))["known_failure"] or {})
        del text[start:end]
    if mark is None:
        entries.pop(run, None)
    else:
        entries[run] = mark
    if entries:
        text.append("known_failure:")
        text += [f"  {k}: {_flow(v)}" for k, v in sorted(entries.items(), reverse=True)]
    path.write_text("\n".join(text) + "\n", encoding="utf-8")


def known_mark(supervised: bool, missed: list[str], metrics: dict[str, Any]) -> dict[str, Any]:
    """The mark of a run that missed its expectation: why, and the failure it shows —
    its outcome and its measured clearance (and altitude, when that is what it missed),
    rounded down with MARGIN to spare — so that a run doing worse fails."""
    who = "Gc under M" if supervised else "G alone"
    mark: dict[str, Any] = {"reason": f"{who}: " + "; ".join(missed),
                            "outcome": metrics["outcome"]}

    def floor(v: float) -> float:
        return max(0.0, math.floor((float(v) - MARGIN) * 10) / 10)

    mark["min_clearance"] = floor(metrics["min_clearance"])
    if any("altitude" in m for m in missed):
        mark["min_altitude"] = floor(metrics["min_altitude"])
    return mark


def mark(jobs: int) -> int:
    from sim.experiment.scenario import load_scenario
    from sim.experiment.suite import run_suite

    paths = {load_scenario(p).name: p for p in sorted(SCENES.glob("*.yaml"))}
    res = run_suite([str(p) for p in paths.values()], jobs=jobs, progress=sys.stderr)
    changed = 0
    for r in res:
        run = "supervised" if r.supervised else "unsupervised"
        path = paths[r.scenario]
        if r.error:
            print(f"{r.scenario} ({run}): ERROR {r.error}")
            continue
        old = load_scenario(path).known_failure.get(run)
        if not r.met:
            new = known_mark(r.supervised, r.missed, r.metrics)
            if old is None or {"reason": old.reason, **old.bounds()} != new:
                _set_known(path, run, new)
                changed += 1
        elif old is not None:
            _set_known(path, run, None)
            changed += 1
    print(f"{changed} known_failure marks changed")
    return 0


def main_args(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    f = sub.add_parser("families")
    f.add_argument("--seed", type=shell.seed(), default=100)
    f.add_argument("--per-family", type=shell.count(100), default=1)
    f.add_argument("--more", default="u_trap=2,cubes=2,clutter=2",
                   help="families with more instances: name=count,…")
    m = sub.add_parser("mark")
    m.add_argument("-j", type=shell.count(256), default=2)
    a = ap.parse_args(argv)
    if a.cmd == "families":
        more = {k: int(v) for k, v in (kv.split("=") for kv in a.more.split(",") if kv)}
        return families(a.seed, a.per_family, more)
    return mark(a.j)


if __name__ == "__main__":
    raise SystemExit(main_args())
