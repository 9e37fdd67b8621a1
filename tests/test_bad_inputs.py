"""Bad inputs found from outside (issue 33's failure classes): each refused with exit 2
and a message naming the flag or the file — no traceback, no hang, no overflow."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

import des_auv
from des_auv.cli import main
from des_auv.errors import SpecError, ValidationError

from .conftest import ROOT


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(argv)
    return code, capsys.readouterr().err


SIM = ["simulate", "paper_two_cubes"]
VERIFY = ["verify", "specs/Gc.yaml", "--pattern", "s12,s24,s41"]


@pytest.mark.parametrize(("argv", "said"), [
    (SIM + ["--duration", "nan"], "argument --duration: 'nan' is not a finite number"),
    (SIM + ["--duration", "inf"], "argument --duration: 'inf' is not a finite number"),
    (SIM + ["--duration", "-5"], "argument --duration: -5 is out of range"),
    (SIM + ["--seed", "-1"], "argument --seed: -1 is out of range: 0 to 4294967295"),
    (SIM + ["--seed", "1e3"], "argument --seed: '1e3' is not a seed"),
    (SIM + ["--behaviour", "nan:go-to-destination"],
     "--behaviour: 'nan:go-to-destination': the time must be a finite number"),
    (VERIFY + ["--bound", "99999999999999999999"],
     "argument --bound: 99999999999999999999 is out of range: 1 to 10000"),
    (VERIFY + ["--bound", "100000000"], "argument --bound: 100000000 is out of range"),
    (["check", "specs/G.yaml", "--max-cycles", "-3"], "argument --max-cycles: -3 is out of range"),
    (["scenarios", "run", "--jobs", "0", "paper_two_cubes"],
     "argument -j/--jobs: 0 is out of range"),
])
def test_numeric_arguments_are_refused_naming_the_flag(argv, said, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    code, err = _run(argv, capsys)
    assert code == 2 and said in err and "Traceback" not in err


def test_a_named_pipe_without_a_writer_does_not_hang(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    got = subprocess.run([sys.executable, "-m", "des_auv", "info", str(fifo)],
                         capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert got.returncode == 2 and str(fifo) in got.stderr and "Traceback" not in got.stderr


@pytest.mark.parametrize(("name", "text", "said"), [
    ("sup.fsm", "4²\n\nS1 0 1\na S1 c o\n", ":1: the first line must be the number of states"),
    ("sup.ads", "# TCT\nsup\n\nState size (State set will be (0,1....,size-1)):\n2³\n",
     "sup.ads"),
])
def test_unicode_digits_in_counts_are_refused(tmp_path, capsys, name, text, said):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    code, err = _run(["info", str(path)], capsys)
    assert code == 2 and said in err and "Traceback" not in err


def test_a_nondeterministic_file_is_refused_naming_it(tmp_path, capsys) -> None:
    path = tmp_path / "two.gen"
    path.write_text('<Generator> "g" <Alphabet> a </Alphabet> <States> p q </States> '
                    "<TransRel> p a q </TransRel> <InitStates> p q </InitStates> "
                    "<MarkedStates> q </MarkedStates> </Generator>\n")
    code, err = _run(["reduce", str(path), str(path)], capsys)
    assert code == 2 and err.startswith(f"error: {path}: g is nondeterministic")


def test_a_bad_scene_in_a_suite_is_exit_2_naming_the_file(tmp_path, capsys) -> None:
    """The error crosses back from the worker process whole (it pickles): the pool is
    not broken, the run is exit 2 with the file and line."""
    bad = tmp_path / "BAD.yaml"
    bad.write_text("name: bad\nduration: 10\n")
    code, err = _run(["scenarios", "run", str(bad)], capsys)
    assert code == 2 and f"{bad}:1: missing required key" in err and "Broken" not in err


@pytest.mark.parametrize("exc", [SpecError("f.yaml", 3, "bad"), SpecError("f.gen", None, "x"),
                                 ValidationError("dup", "transition", 4)])
def test_errors_pickle_whole(exc) -> None:
    back = pickle.loads(pickle.dumps(exc))
    assert type(back) is type(exc) and str(back) == str(exc) and vars(back) == vars(exc)


def test_a_writer_that_drops_information_warns(tmp_path) -> None:
    a = des_auv.Automaton(["p"], ["a", "b"], [("p", "a", "p")], "p", ["p"])
    with pytest.warns(des_auv.InformationLostWarning, match="events that no transition uses"):
        des_auv.save(a, tmp_path / "x.fsm")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        des_auv.save(a, tmp_path / "x.yaml")  # YAML carries everything: no warning


def test_mode_is_now_heading_mode_and_the_old_flag_warns(capsys) -> None:
    # (exit 1 both times: a second is too short to meet the scene's expected outcome)
    code = main(["simulate", "paper_two_cubes", "--mode", "PCLC", "--duration", "1", "--json"])
    err = capsys.readouterr().err
    assert code == 1 and "warning: --mode is deprecated: use --heading-mode" in err
    code = main(["simulate", "paper_two_cubes", "--heading-mode", "PCLC", "--duration", "1",
                 "--json"])
    assert code == 1 and "deprecated" not in capsys.readouterr().err
