"""des-auv report of the standard campaign: its size, and how long headless Chromium takes
to open it (from the request to the page's script having wired everything up).

    python benchmarks/report.py [CAMPAIGN_DIR]   # writes benchmarks/results/report.json

Without CAMPAIGN_DIR it runs the standard campaign (sim/families/standard.yaml, 1,000
scenes, on a LocalCluster) into out/bench-standard first, or reuses it when it is there.
The page holds G, Gc and F with their verdicts, verify's table of M/Gc, the campaign's
rates and gallery, and the paper's semi-closed run with its slider.  The open time is the
median of 5 fresh loads, each in a new tab of one browser.
"""

from __future__ import annotations

import json
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from environment import environment, line  # noqa: E402

DES = [sys.executable, "-m", "des_auv"]
LOADS = 5


def _campaign(folder: Path) -> Path:
    if not (folder / "campaign.json").exists() or not (folder / "rows.jsonl").exists():
        subprocess.run([*DES, "campaign", "run", "sim/families/standard.yaml", "--runs",
                        "1000", "-o", str(folder), "--quiet", "--no-report"], check=True,
                       cwd=ROOT)
    return folder


def _open_seconds(page: Path) -> list[float]:
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    opts = Options()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1400,1000"):
        opts.add_argument(a)
    opts.binary_location = shutil.which("chromium") or "chromium"
    drv = webdriver.Chrome(service=Service(shutil.which("chromedriver") or "chromedriver"),
                           options=opts)
    times = []
    try:
        for _ in range(LOADS):
            drv.switch_to.new_window("tab")
            t0 = time.perf_counter()
            drv.get(page.as_uri())
            while drv.execute_script("return document.body && document.body.dataset.ready")\
                    != "true":
                time.sleep(0.005)
            times.append(time.perf_counter() - t0)
    finally:
        drv.quit()
    return times


def main(argv: list[str]) -> int:
    folder = _campaign(Path(argv[0]) if argv else ROOT / "out" / "bench-standard")
    out = ROOT / "out" / "bench-report"
    run = out / "semi_closed"
    out.mkdir(parents=True, exist_ok=True)
    if not (run / "trace.json").exists():
        subprocess.run([*DES, "simulate", "paper_semi_closed", "--no-figures", "-o",
                        str(run)], check=True, cwd=ROOT, capture_output=True)
    page = out / "report.html"
    t0 = time.perf_counter()
    subprocess.run([*DES, "report", "specs/G.yaml", "specs/Gc.yaml", "--supervisor",
                    "specs/M.yaml", "--campaign", str(folder), "--run", str(run), "-o",
                    str(page)], check=True, cwd=ROOT, capture_output=True)
    build = time.perf_counter() - t0
    rows = sum(1 for _ in (folder / "rows.jsonl").open(encoding="utf-8"))
    opens = _open_seconds(page)
    env = environment()
    print(line(env))
    res = {"environment": env, "campaign": str(folder), "rows": rows,
           "bytes": page.stat().st_size, "build_seconds": round(build, 2),
           "open_seconds": round(statistics.median(opens), 3),
           "open_seconds_all": [round(t, 3) for t in opens]}
    print(f"report of {rows} campaign rows: {res['bytes'] / 1e6:.2f} MB, built in "
          f"{build:.1f} s, opened in {res['open_seconds']:.2f} s (median of {LOADS})")
    (HERE / "results" / "report.json").write_text(json.dumps(res, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
