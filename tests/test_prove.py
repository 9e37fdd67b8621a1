"""`des-auv prove proofs/theorems.yaml`: every theorem as stated, every certificate
accepted by the independent checker; and a theorem stated wrongly is reported so."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from des_auv.cli import main

ROOT = Path(__file__).resolve().parent.parent


def test_the_paper_theorems_are_proved_and_checked(tmp_path):
    r = subprocess.run([sys.executable, "-m", "des_auv", "prove", "proofs/theorems.yaml",
                        "-o", str(tmp_path)], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "10/10 theorems proved and independently checked" in r.stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        f"{t}.json" for t in ("G-livelock", "Gc-alone", "F-alone", "M-on-Gc",
                              "paper-M-loops", "supcon-G", "supcon-G-all-uncontrollable",
                              "supcon-Gc", "supcon-Gc-G-uncontrollable", "M-within-supcon"))


def test_a_theorem_stated_wrongly_is_not_proved(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    th = tmp_path / "theorems.yaml"
    th.write_text("theorems:\n  - id: wrong\n    statement: G has no livelock\n"
                  "    subject: {check: specs/G.yaml}\n    expect: {no_livelock: holds}\n")
    (tmp_path / "checker.py").write_text((ROOT / "proofs" / "checker.py").read_text())
    assert main(["prove", str(th), "-o", str(tmp_path / "c")]) == 1
    out = capsys.readouterr().out
    assert "NOT AS STATED" in out and "(expected holds)" in out


def test_a_lasso_that_is_not_a_livelock_is_refused(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    th = tmp_path / "theorems.yaml"
    th.write_text("theorems:\n  - id: bad\n    statement: x\n    subject: {check: specs/G.yaml}\n"
                  "    lasso: {prefix: [], cycle: [s12, s24]}\n"
                  "    expect: {no_livelock: fails}\n")
    (tmp_path / "checker.py").write_text((ROOT / "proofs" / "checker.py").read_text())
    assert main(["prove", str(th), "-o", str(tmp_path / "c")]) == 2
    assert "the lasso is not a run" in capsys.readouterr().err


def test_theorem_file_errors_name_the_line(tmp_path, capsys):
    th = tmp_path / "t.yaml"
    th.write_text("theorems:\n  - id: a\n    statement: x\n    subject: {check: G.yaml}\n"
                  "    expect: {nonblocking: maybe}\n")
    (tmp_path / "checker.py").write_text("")
    assert main(["prove", str(th)]) == 2
    assert f"{th}:5:" in capsys.readouterr().err


def test_synth_subject_errors_name_the_line(tmp_path, capsys):
    th = tmp_path / "theorems.yaml"
    th.write_text("theorems:\n  - id: s\n    statement: x\n"
                  "    subject: {synth: specs/G.yaml, pattern: [s12], bound: 0}\n"
                  "    expect: {supervisor_exists: holds}\n")
    (tmp_path / "checker.py").write_text("")
    assert main(["prove", str(th)]) == 2
    err = capsys.readouterr().err
    assert f"{th}:4" in err and "bound" in err
