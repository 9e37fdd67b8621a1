"""The wheel ships its data: built here, installed into a fresh virtualenv outside the
repository, and run from an empty folder — check, verify, simulate and scenarios list
find the packaged specs, fuzzy controllers and scenes."""

from __future__ import annotations

import os
import site
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from tests.conftest import ROOT


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("dist")
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps",
                           "--no-build-isolation", "--disable-pip-version-check", "-q",
                           "-w", str(out), str(ROOT)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (whl,) = out.glob("des_auv-*.whl")
    return whl


def test_the_wheel_holds_the_specs_controllers_and_scenes(wheel: Path):
    names = set(zipfile.ZipFile(wheel).namelist())
    for want in ("des_auv/specs/G.yaml", "des_auv/specs/Gc.yaml", "des_auv/specs/M.yaml",
                 "des_auv/specs/F.yaml", "des_auv/specs/fuzzy/H1.yaml",
                 "des_auv/specs/schema/automaton.schema.json",
                 "sim/scenarios/paper_two_cubes.yaml", "des_auv/py.typed",
                 "des_auv/proofs/checker.py", "des_auv/proofs/theorems.yaml",
                 "des_auv/web/report.js", "des_auv/web/report.css"):
        assert want in names, want
    assert not any(n.startswith(("tests/", "specs/")) for n in names)


@pytest.fixture(scope="module")
def venv(wheel: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A fresh virtualenv with the wheel installed; its dependencies (numpy, scipy, …)
    are this environment's, reached through a .pth file — the editable install of the
    checkout is not (its finder is a .pth of this site-packages, which a path entry does
    not run)."""
    env = tmp_path_factory.mktemp("venv")
    subprocess.run([sys.executable, "-m", "venv", str(env)], check=True, capture_output=True)
    py = env / "bin" / "python"
    proc = subprocess.run([str(py), "-m", "pip", "install", "--no-deps", "--no-index",
                           "--disable-pip-version-check", "-q", str(wheel)],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (purelib,) = (env / "lib").glob("python3*/site-packages")
    deps = [p for p in site.getsitepackages() if Path(p).is_dir()]
    (purelib / "zz_des_auv_test_deps.pth").write_text("\n".join(deps) + "\n")
    return env


def _run(venv: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["MPLBACKEND"] = "Agg"
    return subprocess.run([str(venv / "bin" / "des-auv"), *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


def test_the_installed_wheel_runs_from_an_empty_folder(venv: Path, tmp_path: Path):
    empty = tmp_path / "empty"
    empty.mkdir()
    where = subprocess.run([str(venv / "bin" / "python"), "-c",
                            "import des_auv, sim; print(des_auv.__file__); print(sim.__file__)"],
                           cwd=empty, capture_output=True, text=True)
    assert where.returncode == 0, where.stderr
    assert all(str(venv) in line for line in where.stdout.splitlines()), where.stdout

    check = _run(venv, empty, "check", "specs/G.yaml")
    assert check.returncode == 1, check.stderr
    assert "ε · (Σ12 Σ24 Σ41)^ω" in check.stdout
    assert _run(venv, empty, "check", "G").stdout == check.stdout.replace(
        "(specs/G.yaml)", "(G)")
    verify = _run(venv, empty, "verify", "Gc", "--supervisor", "M")
    assert verify.returncode == 0, verify.stdout + verify.stderr
    assert "verdict: OK" in verify.stdout
    sim = _run(venv, empty, "simulate", "paper_two_cubes", "--no-figures", "-o", "run")
    assert sim.returncode == 0, sim.stdout + sim.stderr
    assert "reached the goal" in sim.stdout and (empty / "run" / "metrics.json").exists()
    rep = _run(venv, empty, "report", "G", "Gc", "--supervisor", "M", "--run", "run", "-o",
               "run/report.html")  # the page's script and styles come from the wheel
    assert rep.returncode == 0, rep.stdout + rep.stderr
    page = (empty / "run" / "report.html").read_text(encoding="utf-8")
    assert "document.body.dataset.ready" in page and ".diagram svg" in page
    lst = _run(venv, empty, "scenarios", "list")
    assert lst.returncode == 0 and "paper_semi_closed" in lst.stdout, lst.stderr
    assert sorted(p.name for p in empty.iterdir()) == ["run"]  # nothing else written


def test_prove_runs_with_the_checker_the_wheel_ships(venv: Path, tmp_path: Path):
    """A theorems file with no checker.py beside it: des-auv prove runs the checker the
    wheel ships (the checkout's proofs/checker.py, byte for byte)."""
    (tmp_path / "t").mkdir()
    theorems = tmp_path / "t" / "theorems.yaml"
    theorems.write_text((ROOT / "proofs" / "theorems.yaml").read_text(encoding="utf-8"),
                        encoding="utf-8")
    shipped = subprocess.run([str(venv / "bin" / "python"), "-c",
                              "from des_auv.resources import packaged_checker; "
                              "print(packaged_checker())"],
                             cwd=tmp_path, capture_output=True, text=True)
    assert shipped.returncode == 0, shipped.stderr
    path = Path(shipped.stdout.strip())
    assert str(venv) in str(path)
    assert path.read_bytes() == (ROOT / "proofs" / "checker.py").read_bytes()
    proved = _run(venv, tmp_path, "prove", str(theorems), "--root", str(ROOT),
                  "-o", str(tmp_path / "certs"))
    assert proved.returncode == 0, proved.stdout + proved.stderr
    assert "REJECTED" not in proved.stdout and "accepted by the independent checker" in \
        proved.stdout


def test_every_benchmark_result_says_what_it_ran_on() -> None:
    """Each benchmarks/results/*.json records its environment (Python, numpy, scipy,
    numba, libFAUDES, CPU, cores), or says plainly that it was measured before they were
    recorded."""
    import json

    from tests.conftest import ROOT

    for path in sorted((ROOT / "benchmarks" / "results").glob("*.json")):
        env = json.loads(path.read_text()).get("environment")
        assert isinstance(env, dict), f"{path.name} records no environment"
        if env.get("recorded") is False:
            assert "before issue 32" in env["note"], path.name
            continue
        for key in ("python", "numpy", "scipy", "numba", "faudes", "cpu", "cores"):
            assert key in env, f"{path.name}: environment without {key}"
