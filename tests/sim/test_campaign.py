"""Campaigns on dask.distributed: the plan, one real LocalCluster campaign, the same rows
through --scheduler, resume after the client is interrupted or killed, a worker killed
midway, runs that raise, and the errors of campaign files."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("distributed", reason="campaigns need the 'campaign' extra (make installs it)")

from des_auv.cli import main  # noqa: E402
from des_auv.errors import DesError  # noqa: E402
from sim.experiment.campaign import (  # noqa: E402
    OUTCOMES,
    Campaign,
    Entry,
    Job,
    load_campaign,
    read_rows,
    run_campaign,
    run_job,
)
from sim.experiment.families import FAMILY_DIR  # noqa: E402

DATA = Path(__file__).resolve().parent.parent / "data" / "families"
FAMS = [str(DATA / "short_cubes.yaml"), str(DATA / "short_u.yaml")]
ROOT = Path(__file__).resolve().parent.parent.parent
DES = [sys.executable, "-m", "des_auv"]
# what may differ between two runs of the same campaign: the machine's timing
VOLATILE = ("wall_time",)


def _same(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k not in VOLATILE} for r in rows]


# --------------------------------------------------------------------------- the plan
def test_scenes_keep_weights_and_every_prefix():
    camp = load_campaign([str(FAMILY_DIR / "standard.yaml")])
    long = list(camp.scenes(400))
    short = list(camp.scenes(40))
    assert [(o, e.name, j) for o, e, j in short] == [(o, e.name, j) for o, e, j in long[:40]]
    total = sum(e.weight for e in camp.entries)
    for e in camp.entries:
        got = sum(1 for _, x, _ in long if x.name == e.name)
        assert abs(got - 400 * e.weight / total) <= 1, (e.name, got)
    # a family's samples are numbered 0, 1, 2 … in campaign order
    for e in camp.entries:
        js = [j for _, x, j in long if x.name == e.name]
        assert js == list(range(len(js)))


def test_standard_campaign_is_at_least_a_thousand_scenes_over_every_family():
    camp = load_campaign([str(FAMILY_DIR / "standard.yaml")])
    templates = {e.family().template for e in camp.entries}
    from sim.experiment.families import BUILDERS

    assert templates == set(BUILDERS)
    jobs = camp.jobs(1000)
    assert sum(1 for j in jobs if j.mode == "supervised") == 1000
    assert {j.mode for j in jobs} == {"supervised", "G"}
    assert any(e.overrides.get("noise") for e in camp.entries)  # noisy variants


def _span(spec: Any) -> tuple[float, float]:
    if isinstance(spec, dict):
        (_, arg), = spec.items()
        return float(min(arg)), float(max(arg))
    if isinstance(spec, list):  # a size range, as [lo, hi]
        return float(spec[0]), float(spec[1])
    return float(spec), float(spec)


def test_stretched_campaign_goes_past_every_family_range_it_names():
    from sim.experiment.families import family_names, parse_family

    camp = load_campaign([str(FAMILY_DIR / "stretched.yaml")])
    assert {e.family().template for e in camp.entries} == {"u_trap", "wall", "cubes",
                                                          "clutter", "maze"}
    for e in camp.entries:
        declared = parse_family(e.family_text, e.family_path).parameters
        wider = [k for k, v in e.overrides.items()
                 if _span(v)[0] < _span(declared[k])[0] or _span(v)[1] > _span(declared[k])[1]]
        assert wider, e.name
    # campaign files beside the families are not families
    assert "stretched" not in family_names() and "standard" not in family_names()
    assert "u_trap" in family_names()


def test_mode_shares_pick_every_kth_sample():
    camp = load_campaign(FAMS)
    camp.modes = {"supervised": 1.0, "G": 0.5}
    jobs = camp.jobs(8)
    g = [j for j in jobs if j.mode == "G"]
    assert all(j.index % 2 == 0 for j in g) and len(g) == 4
    assert len({j.key for j in jobs}) == len(jobs)


@pytest.mark.parametrize("body, line, words", [
    ("campaign: c\nfamilies:\n  - {family: nowhere}\n", 3, "no family 'nowhere'"),
    ("campaign: c\nfamilies:\n  - {family: u_trap, weight: -1}\n", 3, "weight"),
    ("campaign: c\nfamilies:\n  - {family: u_trap, colour: red}\n", 3, "unknown key"),
    ("campaign: c\nmodes: [supervised, H]\nfamilies:\n  - {family: u_trap}\n", 2,
     "unknown mode 'H'"),
    ("campaign: c\nfamilies:\n  - family: u_trap\n    set: {depth: {uniform: [9, 1]}}\n", 4,
     "empty"),
    ("campaign: c\nfamilies:\n  - {family: u_trap}\n  - {family: u_trap}\n", 4,
     "named 'u_trap'"),
    ("campaign: c\nfamilies: []\n", 2, "at least one family"),
    ("campaign: c\nfamilies:\n  - family: cubes\n    set: {count: many}\n", 4,
     "do not fit"),
])
def test_campaign_file_errors_name_file_and_line(tmp_path, capsys, body, line, words):
    f = tmp_path / "c.yaml"
    f.write_text(body)
    assert main(["campaign", "run", str(f), "--runs", "1", "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert f"{f}:{line}:" in err and words in err, err
    assert "Traceback" not in err


def test_usage_errors(tmp_path, capsys):
    assert main(["campaign", "run", FAMS[0], "--runs", "0", "-o", str(tmp_path / "a")]) == 2
    assert main(["campaign", "run", FAMS[0], "--modes", "G:2", "-o", str(tmp_path / "b")]) == 2
    assert main(["campaign", "resume", str(tmp_path)]) == 2
    assert main(["campaign", "report", str(tmp_path)]) == 2
    assert main(["campaign"]) == 2
    err = capsys.readouterr().err
    assert "no campaign.json" in err and "Traceback" not in err


def test_a_run_that_raises_is_an_error_row():
    good = load_campaign([FAMS[0]]).entries[0]
    bad = Entry("broken", good.family_text, good.family_path, 1.0, {"count": "many"})
    row = run_job(Job(bad, 0, 0, "supervised", 8, 0))
    assert row["outcome"] == "error" and "many" in row["error"]


# --------------------------------------------------------------------------- on Dask
@pytest.fixture(scope="module")
def local_run(tmp_path_factory):
    """A 20-run campaign (10 scenes, Gc+M and G alone) on a real LocalCluster."""
    out = tmp_path_factory.mktemp("campaign") / "local"
    r = subprocess.run([*DES, "campaign", "run", *FAMS, "--runs", "10", "--modes",
                        "supervised,G", "--seed", "4", "-o", str(out), "--workers", "2"],
                       capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert r.returncode == 0, r.stderr
    return out, r


def test_local_cluster_campaign_writes_every_row_once(local_run):
    out, r = local_run
    rows = read_rows(out)
    assert len(rows) == 20 and len({x["key"] for x in rows}) == 20
    assert {x["outcome"] for x in rows} <= set(OUTCOMES)
    assert all(x["outcome"] != "error" for x in rows)
    lines = (out / "rows.jsonl").read_text().splitlines()
    assert len(lines) == 20  # appended once each
    import pyarrow.parquet as pq

    table = pq.read_table(out / "rows.parquet").to_pylist()
    assert [t["key"] for t in table] == [x["key"] for x in rows]
    assert table[0]["mode"] == rows[0]["mode"] and "p_depth" in table[0]
    csv_lines = (out / "rows.csv").read_text().splitlines()
    assert len(csv_lines) == 21 and csv_lines[0].startswith("key,scene,family")
    # G alone livelocks in the small U; its traces are kept, the paper's cycle in them
    g_u = [x for x in rows if x["family"] == "short_u" and x["mode"] == "G"]
    assert g_u and all(x["failure"] == "livelock of G" for x in g_u)
    for x in g_u:
        d = out / "traces" / x["key"].replace("/", "_")
        assert (d / "track.csv").exists() and (d / "scene.yaml").exists()
        assert "s12 s24 s41" in x["events"]
    sup = [x for x in rows if x["mode"] == "supervised"]
    assert all(x["outcome"] == "goal" and x["safe"] for x in sup)
    assert "runs/s" in r.stderr and "ETA" in r.stderr  # the progress bar
    assert "report:" in r.stdout and (out / "report" / "report.md").exists()


def test_report_rates_intervals_figures_gallery(local_run, tmp_path):
    out, _ = local_run
    assert main(["campaign", "report", str(out), "-o", str(tmp_path / "rep")]) == 0
    md = (tmp_path / "rep" / "report.md").read_text()
    assert "| short_u | G alone | 5 | 0.0 % [0.0, 43.4]" in md  # Wilson, 0 of 5
    assert "| short_u | Gc+M | 5 | 100.0 % [56.6, 100.0]" in md
    assert "livelock of G" in md and "paper's cycle" in md
    for png in ("success_vs_depth.png", "gallery.png"):
        assert (tmp_path / "rep" / png).stat().st_size > 5000


def test_the_old_forms_warn_and_still_work(local_run, capsys):
    out, _ = local_run
    assert main(["campaign", "--resume", str(out), "--quiet", "--no-report"]) == 0
    err = capsys.readouterr().err
    assert "warning: 'des-auv campaign --resume DIR' is deprecated: say 'des-auv campaign " \
        "resume DIR'" in err
    assert main(["campaign", FAMS[0], "--runs", "0"]) == 2
    err = capsys.readouterr().err
    assert f"warning: 'des-auv campaign {FAMS[0]} …' is deprecated: say 'des-auv campaign " \
        f"run {FAMS[0]} …'" in err


def test_a_run_that_raised_is_exit_3_naming_it(local_run, tmp_path, capsys, monkeypatch):
    """A campaign measures rates: a missed run is data (exit 0), a run that raised is a
    bug (exit 3, its row named)."""
    import sim.experiment.campaign as campaign

    rows = read_rows(local_run[0])
    broken = {**rows[0], "outcome": "error", "error": "ValueError: boom"}
    monkeypatch.setattr(campaign, "run_campaign", lambda *a, **k: [broken, *rows[1:]])
    out = tmp_path / "c"
    assert main(["campaign", "run", FAMS[0], "--runs", "1", "-o", str(out), "--quiet",
                 "--no-report"]) == 3
    err = capsys.readouterr().err
    assert f"error in run {broken['key']}: ValueError: boom" in err
    assert "internal error: 1 run raised" in err


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_scheduler_gives_the_same_rows(local_run, tmp_path):
    out, _ = local_run
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    bin_dir = Path(sys.executable).parent
    sched = subprocess.Popen([str(bin_dir / "dask"), "scheduler", "--host", "127.0.0.1",
                              "--port", str(port), "--no-dashboard"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    worker = subprocess.Popen([str(bin_dir / "dask"), "worker", addr, "--nthreads", "1",
                               "--nworkers", "2", "--no-dashboard"], cwd=ROOT,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        r = subprocess.run([*DES, "campaign", "run", *FAMS, "--runs", "10", "--modes",
                            "supervised,G", "--seed", "4", "-o", str(tmp_path / "remote"),
                            "--scheduler", addr, "--no-report"],
                           capture_output=True, text=True, cwd=ROOT, timeout=600)
        assert r.returncode == 0, r.stderr
    finally:
        worker.terminate()
        sched.terminate()
        worker.wait(30)
        sched.wait(30)
    assert _same(read_rows(tmp_path / "remote")) == _same(read_rows(out))


def test_unreachable_scheduler_is_a_usage_error(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("DES_AUV_SCHEDULER_TIMEOUT", "2s")
    addr = f"tcp://127.0.0.1:{_free_port()}"
    assert main(["campaign", "run", FAMS[0], "--runs", "1", "-o", str(tmp_path / "x"),
                 "--scheduler", addr, "--quiet"]) == 2
    assert "cannot reach" in capsys.readouterr().err


def _start(out: Path) -> subprocess.Popen[str]:
    return subprocess.Popen([*DES, "campaign", "run", *FAMS, "--runs", "10", "--modes",
                             "supervised,G", "--seed", "4", "-o", str(out), "--workers", "2",
                             "--no-report"], cwd=ROOT, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)


def _wait_rows(out: Path, n: int, proc: subprocess.Popen[str], timeout: float = 300) -> None:
    t0 = time.time()
    while time.time() - t0 < timeout:
        p = out / "rows.jsonl"
        if p.exists() and len(p.read_text().splitlines()) >= n:
            return
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.2)
    raise AssertionError("no rows in time")


def test_ctrl_c_then_resume(local_run, tmp_path):
    out = tmp_path / "c"
    proc = _start(out)
    _wait_rows(out, 3, proc)
    os.killpg(proc.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole group
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert f"des-auv campaign resume {out} finishes it" in err
    before = (out / "rows.jsonl").read_text().splitlines()
    assert 3 <= len(before) < 20
    assert main(["campaign", "resume", str(out), "--quiet", "--no-report"]) == 0
    after = (out / "rows.jsonl").read_text().splitlines()
    assert after[:len(before)] == before  # finished rows are kept as they were
    assert _same(read_rows(out)) == _same(read_rows(local_run[0]))


def test_client_killed_then_resume(local_run, tmp_path):
    out = tmp_path / "k"
    proc = _start(out)
    _wait_rows(out, 4, proc)
    os.killpg(proc.pid, signal.SIGKILL)  # the client and its cluster, as a power cut
    proc.wait(60)
    with (out / "rows.jsonl").open("a") as f:
        f.write('{"key": "short_cubes/4/0/supervised", "outc')  # torn mid-write
    done = len(read_rows(out))
    assert done >= 4
    assert main(["campaign", "resume", str(out), "--quiet", "--no-report"]) == 0
    rows = read_rows(out)
    assert len(rows) == 20 and len({r["key"] for r in rows}) == 20
    assert len((out / "rows.jsonl").read_text().splitlines()) == 20  # nothing twice
    assert _same(rows) == _same(read_rows(local_run[0]))


def test_a_worker_killed_midway_loses_nothing(local_run, tmp_path):
    psutil = pytest.importorskip("psutil")
    out = tmp_path / "w"
    proc = _start(out)
    _wait_rows(out, 2, proc)
    me = psutil.Process(proc.pid)
    # the workers are the processes the nannies (in the client's process) spawned
    workers = [c for c in me.children(recursive=True)
               if "spawn_main" in " ".join(c.cmdline())]
    assert workers, "no worker process found"
    workers[0].kill()
    _, err = proc.communicate(timeout=600)
    assert proc.returncode == 0, err
    rows = read_rows(out)
    assert len(rows) == 20 and all(r["outcome"] != "error" for r in rows)
    assert len((out / "rows.jsonl").read_text().splitlines()) == 20
    assert _same(rows) == _same(read_rows(local_run[0]))


def test_error_rows_do_not_stop_the_campaign(tmp_path):
    good = load_campaign([FAMS[0]]).entries[0]
    bad = Entry("broken", good.family_text, good.family_path, 1.0, {"count": "many"})
    camp = Campaign("mixed", [good, bad], seed=1)
    rows = run_campaign(camp, 4, tmp_path / "m", workers=1, progress=None)
    assert [r["outcome"] == "error" for r in rows] == [False, True, False, True]
    assert all("many" in r["error"] for r in rows if r["outcome"] == "error")
    assert (tmp_path / "m" / "rows.parquet").exists()


def test_a_folder_holding_a_campaign_is_not_overwritten(local_run, capsys):
    out, _ = local_run
    assert main(["campaign", "run", *FAMS, "--runs", "2", "-o", str(out), "--quiet"]) == 2
    assert f"des-auv campaign resume {out} finishes it" in capsys.readouterr().err


def test_resume_refuses_a_foreign_manifest(tmp_path, capsys):
    (tmp_path / "campaign.json").write_text(json.dumps({"format": 99}))
    assert main(["campaign", "resume", str(tmp_path)]) == 2
    assert "format" in capsys.readouterr().err


def test_manifest_round_trip():
    camp = load_campaign([str(FAMILY_DIR / "standard.yaml")])
    again = Campaign.from_manifest(json.loads(json.dumps(camp.manifest(50))))
    assert [j.key for j in again.jobs(50)] == [j.key for j in camp.jobs(50)]
    with pytest.raises(DesError):
        load_campaign([])


def test_the_failure_class_reads_the_cycle_through_hand_overs():
    """A time limit after three rounds of Σ12 Σ24 Σ41 read through Σ24/Σ42 is a livelock
    of G (M's trap detector reads the same cycle), even when no three are in a row."""
    from sim.experiment.campaign import _failure
    from sim.experiment.metrics import HAND_OVERS, LIVELOCK, max_repeats

    off_axis = "s12 s24 s42 s24 s41 " * 3  # a U met off its axis: S1 S2 S4 S2 S4 S1 …
    ev = off_axis.split()
    m = {"min_clearance": 20.0, "safety_radius": 10.0, "interventions": 0,
         "livelock_repeats": max_repeats(ev, LIVELOCK),
         "livelock_rounds": max_repeats(ev, LIVELOCK, HAND_OVERS)}
    assert (m["livelock_repeats"], m["livelock_rounds"]) == (0, 3)
    assert _failure("time", "G", m) == "livelock of G"
    assert _failure("time", "supervised", m) == "loop of M"
    assert _failure("time", "G", {**m, "livelock_rounds": 2}) == "time limit"
    assert _failure("goal", "G", m) == ""


def test_the_html_report_of_a_campaign(local_run, tmp_path):
    """des-auv report --campaign: the four rates per family and run with their Wilson
    intervals (the numbers campaign report prints), and every failing run's track."""
    import re

    out, _ = local_run
    page = tmp_path / "c.html"
    assert main(["report", "--campaign", str(out), "-o", str(page)]) == 0
    text = page.read_text(encoding="utf-8")
    for title in ("success", "collision", "livelock", "surfaced"):
        assert f"{title} (95 % Wilson)" in text
    assert "short_u · G alone: 0 of 5 = 0.0 % [0.0, 43.4]" in text  # as report.md says
    assert "short_u · Gc+M: 5 of 5 = 100.0 % [56.6, 100.0]" in text
    rows = read_rows(out)
    traced = [r for r in rows if r.get("failure") and (out / "traces" / r["key"].replace(
        "/", "_") / "track.csv").exists()]
    assert len(re.findall(r"<figure>", text)) == min(len(traced), 24) > 0
    assert "livelock of G" in text and len(text.encode()) < 2_000_000
