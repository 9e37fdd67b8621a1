"""des-auv report: one self-contained HTML page, checked as text and in a real browser
(headless Chromium driven by Selenium; those tests skip, saying why, where Chromium or
its driver is missing — make test installs Debian's)."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import des_auv
from des_auv.cli import main
from tests.conftest import ROOT, SPECS

DES = [sys.executable, "-m", "des_auv"]
SCREENSHOT = ROOT / "docs" / "figures" / "report.png"


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("run") / "semi"
    r = subprocess.run([*DES, "simulate", "paper_semi_closed", "--duration", "600",
                        "--no-figures", "-o", str(out)], capture_output=True, text=True,
                       cwd=ROOT, timeout=300)
    assert r.returncode in (0, 1), r.stderr  # (a shortened run may miss the goal)
    return out


@pytest.fixture(scope="module")
def report(run_folder: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    if shutil.which("dot") is None:
        pytest.skip("the report draws with Graphviz's dot (make test installs it)")
    out = tmp_path_factory.mktemp("report") / "report.html"
    r = subprocess.run([*DES, "report", "specs/G.yaml", "specs/Gc.yaml",
                        "--supervisor", "specs/M.yaml", "--run", str(run_folder),
                        "-o", str(out)], capture_output=True, text=True, cwd=ROOT,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    assert "report:" in r.stdout and "models, supervisor, runs" in r.stdout
    return out


def _data(text: str) -> dict:
    m = re.search(r'<script type="application/json" id="report-data">(.*?)</script>', text,
                  re.S)
    assert m
    return json.loads(m.group(1))


# ------------------------------------------------------------------ the page as text
def test_the_page_is_self_contained(report: Path):
    text = report.read_text(encoding="utf-8")
    assert "default-src 'none'" in text  # the browser may fetch nothing
    # no resource by URL: every src/href is an in-page anchor or data: (none here)
    for attr in re.findall(r'(?:src|href)="([^"]*)"', text):
        assert attr.startswith("#"), attr
    assert not re.search(r"@import|url\(", text)
    assert text.count("<svg") >= 4  # G, Gc, F, the run's scene and strips
    assert len(text.encode()) < 10_000_000


def test_the_page_holds_every_verdict_and_witness(report: Path):
    text = report.read_text(encoding="utf-8")
    data = _data(text)
    names = [m["name"] for m in data["models"]]
    assert names == ["G", "Gc", "F"]
    G = des_auv.load(SPECS / "G.yaml")
    rep = des_auv.check(G)
    lv = [w for w in data["witnesses"] if w["model"] == "m0" and "livelock" in w["title"]]
    assert len(lv) == min(len(rep.livelock.livelocks), 12)
    paper = [w for w in lv if [s["event"] for s in w["steps"][1:]] == ["Σ12", "Σ24", "Σ41"]]
    assert paper and paper[0]["loop"] == 0  # the paper's livelock, from the initial state
    for w in data["witnesses"]:  # every step's arrow is drawn, with that id
        for s in w["steps"][1:]:
            assert f'id="{s["edge"]}"' in text, s
    # verify's verdicts on M/Gc, all holding
    assert re.search(r"the closed loop M/Gc, 987 states", text)
    assert text.count('<tr class="holds"><td>admissible') == 1
    # each state's reasons: G's S1 is initial, marked, on a livelock
    s1 = data["models"][0]["states"][G.state_index("S1")]
    assert "the initial state" in s1["reasons"] and any("livelock" in r for r in s1["reasons"])


def test_report_errors_name_the_culprit(tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    assert main(["report", "-o", str(tmp_path / "r.html")]) == 2
    assert "nothing to show" in capsys.readouterr().err
    assert main(["report", "--campaign", str(tmp_path), "-o", str(tmp_path / "r.html")]) == 2
    assert f"--campaign {tmp_path}: not a campaign folder" in capsys.readouterr().err
    assert main(["report", "--run", str(tmp_path), "-o", str(tmp_path / "r.html")]) == 2
    assert "no metrics.json there" in capsys.readouterr().err
    assert main(["report", str(SPECS / "G.yaml"), "--supervisor", str(SPECS / "M.yaml"),
                 "-o", str(tmp_path / "r.html")]) == 2
    assert "supervises none of the models" in capsys.readouterr().err
    assert main(["report", str(SPECS / "G.yaml"), "-o", str(tmp_path / "no" / "r.html")]) == 2
    assert not (tmp_path / "no").exists()


def test_certificates_are_checked_now(tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    from des_auv.webreport import certificates_section

    certs = tmp_path / "certs"
    theorems = tmp_path / "theorems.yaml"
    src = (ROOT / "proofs" / "theorems.yaml").read_text(encoding="utf-8")
    first_two = src.split("\n  - id: ")[:3]  # the header and the first two theorems
    theorems.write_text("\n  - id: ".join(first_two), encoding="utf-8")
    assert main(["prove", str(theorems), "-o", str(certs), "--root", str(ROOT)]) == 0
    capsys.readouterr()
    sec = certificates_section(certs, root=ROOT)
    assert [c["theorem"] for c in sec.data["certificates"]] == ["G-livelock", "Gc-alone"]
    assert all(c["accepted"] for c in sec.data["certificates"])
    # a certificate changed after the fact is rejected, and the page says so
    cert = json.loads((certs / "G-livelock.json").read_text())
    cert["verdicts"]["no_livelock"]["holds"] = True
    (certs / "G-livelock.json").write_text(json.dumps(cert))
    sec = certificates_section(certs, root=ROOT)
    assert [c["accepted"] for c in sec.data["certificates"]] == [False, True]
    assert "REJECTED" in sec.html


# ------------------------------------------------------------------- in the browser
def _chromium() -> tuple[str, str]:
    pytest.importorskip("selenium", reason="the browser tests need selenium "
                                           "(pip install selenium; make test installs it)")
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    if browser is None or driver is None:
        pytest.skip("headless Chromium is not installed: make test installs Debian's "
                    "chromium and chromium-driver (apt-get install chromium chromium-driver)")
    return browser, driver


@pytest.fixture(scope="module")
def browser():
    path, driver_path = _chromium()
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    opts = Options()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1400,1000",
              "--disable-dev-shm-usage", "--hide-scrollbars"):
        opts.add_argument(a)
    opts.binary_location = path
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    drv = webdriver.Chrome(service=Service(driver_path), options=opts)
    yield drv
    drv.quit()


def _open(browser, page: Path):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    browser.get_log("performance")  # (drop what an earlier page logged)
    browser.get_log("browser")
    browser.get(page.as_uri())
    WebDriverWait(browser, 20).until(
        lambda d: d.find_element(By.TAG_NAME, "body").get_attribute("data-ready") == "true")


def test_the_page_loads_with_no_error_and_no_request(browser, report: Path):
    _open(browser, report)
    assert browser.get_log("browser") == []  # no console error, no warning, no message
    requests = [json.loads(e["message"])["message"] for e in browser.get_log("performance")]
    urls = [m["params"]["request"]["url"] for m in requests
            if m["method"] == "Network.requestWillBeSent"]
    assert urls == [report.as_uri()]  # the page itself, and nothing else


def test_the_stepper_walks_the_papers_livelock_round_its_loop(browser, report: Path):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    _open(browser, report)
    G = des_auv.load(SPECS / "G.yaml")
    data = _data(report.read_text(encoding="utf-8"))
    wid = next(w["id"] for w in data["witnesses"] if w["model"] == "m0"
               and [s["event"] for s in w["steps"][1:]] == ["Σ12", "Σ24", "Σ41"])
    browser.find_element(By.CSS_SELECTOR, f'button[data-witness="{wid}"]').click()
    box = browser.find_element(By.ID, "m0_stepper")
    body = browser.find_element(By.TAG_NAME, "body")
    seen = []
    for _ in range(5):  # S1 → S2 → S4 → S1, then round the loop again: S2, S4
        body.send_keys(Keys.ARROW_RIGHT)
        seen.append((box.get_attribute("data-state"), box.get_attribute("data-edge")))
    assert [s for s, _ in seen] == ["S2", "S4", "S1", "S2", "S4"]
    assert box.get_attribute("data-looped") == "true"
    s4, s1 = G.state_index("S4"), G.state_index("S1")
    edge = f"m0e{s4}_{s1}_1"  # Σ41 is controllable
    body.send_keys(Keys.ARROW_LEFT)
    body.send_keys(Keys.ARROW_LEFT)
    assert box.get_attribute("data-state") == "S1"
    assert box.get_attribute("data-edge") == edge
    lit = browser.find_element(By.ID, edge)
    assert "cur" in lit.get_attribute("class")
    stroke = browser.execute_script(
        "return getComputedStyle(arguments[0].querySelector('path')).stroke", lit)
    assert stroke == "rgb(214, 39, 40)"  # drawn in the highlight colour
    assert "cur" in browser.find_element(By.ID, f"m0s{s1}").get_attribute("class")


def test_clicking_a_state_shows_its_transitions_and_reasons(browser, report: Path):
    from selenium.webdriver.common.by import By

    _open(browser, report)
    G = des_auv.load(SPECS / "G.yaml")
    node = browser.find_element(By.ID, f"m0s{G.state_index('S4')}")
    browser.execute_script("arguments[0].dispatchEvent(new MouseEvent('click'))", node)
    info = browser.find_element(By.CSS_SELECTOR, "#m0 .info").text
    assert info.startswith("S4") and "Σ41 → S1 (controllable)" in info
    assert "reached by Σ12 Σ24 (shortest)" in info
    search = browser.find_element(By.CSS_SELECTOR, "#m0 input.search")
    search.send_keys("Σ24")
    assert browser.find_element(By.CSS_SELECTOR, "#m0 .matches").text == "1 match"


def test_the_slider_moves_the_vehicle(browser, report: Path, run_folder: Path):
    from selenium.webdriver.common.by import By

    _open(browser, report)
    rows = json.loads((run_folder / "trace.json").read_text())["rows"]
    run = browser.find_element(By.ID, "run0")
    vehicle = run.find_element(By.CSS_SELECTOR, ".vehicle")
    before = vehicle.get_attribute("points")
    k = len(rows) * 2 // 3
    browser.execute_script("arguments[0].value = arguments[1];"
                           "arguments[0].dispatchEvent(new Event('input'))",
                           run.find_element(By.CSS_SELECTOR, "input.slider"), k)
    assert vehicle.get_attribute("points") != before
    assert float(run.get_attribute("data-x")) == pytest.approx(rows[k]["x"], abs=0.01)
    assert float(run.get_attribute("data-y")) == pytest.approx(rows[k]["y"], abs=0.01)
    cell = run.find_element(By.CSS_SELECTOR, '[data-field="state"]').text
    assert cell == rows[k]["state"]
    assert run.find_element(By.CSS_SELECTOR, '[data-field="supervisor"]').text.startswith("X")
    rays = run.find_elements(By.CSS_SELECTOR, ".ray")
    assert len(rays) == 4 and all(r.get_attribute("x2") for r in rays)


def test_a_screenshot_shows_the_diagram(browser, report: Path, tmp_path: Path):
    """The first diagram's box on screen, as pixels, the paper's livelock being stepped
    through: far from blank (lines, labels), and the page around it rendered.
    DES_AUV_SCREENSHOT=1 keeps it as docs/figures/report.png (the picture docs/index.md
    shows)."""
    from matplotlib.image import imread
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    _open(browser, report)
    data = _data(report.read_text(encoding="utf-8"))
    wid = next(w["id"] for w in data["witnesses"] if w["model"] == "m0"
               and [s["event"] for s in w["steps"][1:]] == ["Σ12", "Σ24", "Σ41"])
    browser.find_element(By.CSS_SELECTOR, f'button[data-witness="{wid}"]').click()
    for _ in range(2):
        browser.find_element(By.TAG_NAME, "body").send_keys(Keys.ARROW_RIGHT)
    browser.execute_script("window.scrollTo(0, 0)")
    shot = tmp_path / "page.png"
    browser.save_screenshot(str(shot))
    pixels = imread(str(shot))[:, :, :3]
    box = browser.find_element(By.CSS_SELECTOR, "#m0 .diagram")
    r = box.rect
    scale = pixels.shape[1] / browser.execute_script("return window.innerWidth")
    x0, y0 = int(r["x"] * scale), int(r["y"] * scale)
    x1 = int((r["x"] + r["width"]) * scale)
    y1 = min(int((r["y"] + r["height"]) * scale), pixels.shape[0])
    assert y1 - y0 > 100 and x1 - x0 > 400, "the diagram is not on the first screen"
    inside = pixels[y0:y1, x0:x1]
    ink = (inside.max(axis=2) < 0.8).mean()  # dark pixels: strokes and text
    assert ink > 0.01, f"the diagram's box is blank ({ink:.4f} ink)"
    assert (pixels.std(axis=(0, 1)) > 0.05).all()  # the page is not one colour
    if os.environ.get("DES_AUV_SCREENSHOT") == "1":
        SCREENSHOT.write_bytes(shot.read_bytes())


@pytest.fixture(scope="module")
def odd_report(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Models des-auv reads but the paper's are not: a Waters module of two components,
    a nondeterministic .gen, and a blocking, deadlocking automaton whose names are markup."""
    if shutil.which("dot") is None:
        pytest.skip("the report draws with Graphviz's dot (make test installs it)")
    tmp = tmp_path_factory.mktemp("odd")
    names = ['<script>alert("s")</script>', "a&b", "</svg>", "q'3"]
    odd = des_auv.Automaton(names, [des_auv.Event("<e>", controllable=True), "e&f"],
                            [(names[0], "<e>", names[1]), (names[1], "e&f", names[0]),
                             (names[0], "e&f", names[2]), (names[1], "<e>", names[3])],
                            names[0], [names[1]], name="odd<1>")
    des_auv.save(odd, tmp / "odd.yaml")
    out = tmp / "odd.html"
    assert main(["report", "tests/data/supremica_machine.wmod",
                 "tests/data/fuzz/nondeterministic.gen", str(tmp / "odd.yaml"),
                 "-o", str(out)]) == 0
    return out


def test_other_models_are_drawn_with_their_witnesses(odd_report: Path):
    text = odd_report.read_text(encoding="utf-8")
    data = _data(text)
    assert [m["name"] for m in data["models"]] == ["machine", "at_most_one_break", "n",
                                                  "odd<1>"]
    assert text.count("<script") == 2  # the data and the script: names stay text
    odd = data["models"][3]
    kinds = {w["title"].split()[0] for w in data["witnesses"] if w["model"] == "m3"}
    assert {"blocking", "deadlock"} <= kinds
    for w in data["witnesses"]:
        for s in w["steps"][1:]:
            assert f'id="{s["edge"]}"' in text, (w["title"], s)
    assert any("deadlock" in r for st in odd["states"] for r in st["reasons"])


def test_other_models_step_through_in_the_browser(browser, odd_report: Path):
    from selenium.webdriver.common.by import By

    _open(browser, odd_report)
    assert browser.get_log("browser") == []
    data = _data(odd_report.read_text(encoding="utf-8"))
    for w in data["witnesses"]:
        browser.find_element(By.CSS_SELECTOR, f'button[data-witness="{w["id"]}"]').click()
        box = browser.find_element(By.ID, f'{w["model"]}_stepper')
        for s in w["steps"][1:]:
            box.find_element(By.CSS_SELECTOR, "button.next").click()
            assert box.get_attribute("data-state") == s["text"]
            assert "cur" in browser.find_element(By.ID, s["edge"]).get_attribute("class")
    assert browser.get_log("browser") == []


def test_a_failing_supervisor_property_steps_through_the_plant(tmp_path: Path):
    """The paper's own M (tests/data/m_paper) intervenes for ever: verify's lasso on the
    closed loop, its plant events stepped through Gc's diagram."""
    out = tmp_path / "m.html"
    assert main(["report", "tests/data/m_paper/Gc.yaml", "--supervisor",
                 "tests/data/m_paper/M.yaml", "-o", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    (w,) = [w for w in _data(text)["witnesses"] if w["title"].startswith(
        "interventions_bounded")]
    assert w["model"] == "m0" and w["loop"] is not None and len(w["steps"]) > 1
    for s in w["steps"][1:]:
        assert f'id="{s["edge"]}"' in text
    assert '<tr class="fails"><td>interventions_bounded' in text


def test_runs_of_any_scene_and_of_one_behaviour(tmp_path: Path):
    """A scene file from outside the library, and a run of one behaviour (no automaton):
    each folder keeps its scene, and the page draws both."""
    beh = tmp_path / "beh"
    r = subprocess.run([*DES, "simulate", "tests/data/fuzz/scene_two_cubes.yaml",
                        "--behaviour", "holding-distance + holding-altitude", "--duration",
                        "60", "--no-figures", "-o", str(beh)], capture_output=True,
                       text=True, cwd=ROOT, timeout=300)
    assert r.returncode in (0, 1), r.stderr
    assert (beh / "scene.yaml").read_text() == (
        ROOT / "tests/data/fuzz/scene_two_cubes.yaml").read_text()
    out = tmp_path / "r.html"
    assert main(["report", "--run", str(beh), "-o", str(out)]) == 0
    data = _data(out.read_text(encoding="utf-8"))
    (run,) = data["runs"]
    assert len(run["samples"]["t"]) > 10 and set(run["samples"]["supervisor"]) == {""}
