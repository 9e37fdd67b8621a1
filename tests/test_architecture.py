"""The direction of dependencies: sim depends on des_auv, never the reverse, and inside
each package every import — at module level or inside a function — points to a lower
layer (or within its own layer's module)."""

from __future__ import annotations

import ast
import re
import sys
from pathlib import Path

import pytest

from tests.conftest import ROOT

# Lowest first.  A module may import modules of earlier layers only.
DES_AUV_LAYERS = [
    ["errors", "limits", "version", "_accel.backend"],
    ["_accel._graph_kernels", "_accel.gen_scan"],
    ["_accel.graph"],
    ["_accel"],
    ["automaton", "outputs"],
    ["resources"],
    ["algorithms._graph"],
    ["algorithms.reach", "algorithms.patterns"],
    ["algorithms.cycles", "algorithms.compose"],
    ["algorithms.modular"],
    ["algorithms.control", "algorithms.language"],
    ["algorithms.omega", "algorithms.observation", "algorithms.reduction"],
    ["algorithms.diagnosis"],
    ["algorithms"],
    ["symbolic.bdd", "symbolic.order"],
    ["symbolic.system"],
    ["symbolic.verify"],
    ["symbolic"],
    ["io.bulk"],
    ["io.located", "io.format", "io.xmlsafe", "io.gen_tokens", "io.token_names"],
    ["io.efa", "io.spec", "io.gen", "io.fsm", "io.ads", "io.dot", "io.promela"],
    ["io.wmod", "io.cif"],
    ["io.xml_formats"],
    ["io"],
    ["check", "supervisor"],
    ["verify", "codegen"],
    ["testing.walks", "testing.conformance"],
    ["testing.assertions", "testing.adapters", "testing.strategies", "testing.model"],
    ["testing"],
    ["certificate"],
    ["prove"],
    ["report"],
    ["highlight", "render", "webreport"],
    ["shell"],
    ["cli_components"],
    ["cli"],
    ["__main__", ""],
]
SIM_LAYERS = [
    ["_compiled", "_remus_kernel"],
    ["physics.vehicle", "physics.world", "physics.currents"],
    ["physics.sonar", "physics.scene", "physics.remus6dof"],
    ["physics.beam_sonar", "physics.remus_validation"],
    ["physics"],
    ["control.fuzzy", "control.filtering"],
    ["control.behaviours"],
    ["control.loop"],
    ["control"],
    ["supervision.mapping"],
    ["supervision.guards", "supervision.planner", "supervision.progress"],
    ["supervision.runtime"],
    ["supervision.closed_loop"],
    ["supervision"],
    ["output.figures"],
    ["output.files"],
    ["output"],
    ["experiment.scenario"],
    ["experiment.metrics", "experiment.families"],
    ["experiment.suite", "experiment.statistics"],
    ["experiment.campaign"],
    ["experiment.report"],
    ["experiment"],
    ["output.webreport"],
    ["cli", ""],
]


def _module_name(pkg: str, path: Path) -> str:
    rel = path.relative_to(ROOT / pkg).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _imports(pkg: str, path: Path) -> set[str]:
    """Modules of ``pkg`` that the file imports (absolute or relative), by name."""
    me = _module_name(pkg, path)
    base = me.split(".") if path.name == "__init__.py" else me.split(".")[:-1]
    if me == "":
        base = []
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = base[:len(base) - node.level + 1] if node.level > 1 else base
                target = ".".join([*anchor, *(node.module.split(".") if node.module else [])])
            elif node.module and (node.module == pkg or node.module.startswith(pkg + ".")):
                target = node.module[len(pkg) + 1:]
            else:
                continue
            for alias in node.names:  # "from . import gen" names a module, not the package
                cand = f"{target}.{alias.name}" if target else alias.name
                if (ROOT / pkg / Path(*cand.split("."))).with_suffix(".py").exists() or \
                        (ROOT / pkg / Path(*cand.split(".")) / "__init__.py").exists():
                    out.add(cand)
                else:
                    out.add(target)
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name == pkg or alias.name.startswith(pkg + "."):
                    out.add(alias.name[len(pkg) + 1:])
    out.discard(me)
    return out


def _check_layers(pkg: str, layers: list[list[str]]) -> None:
    rank = {m: i for i, layer in enumerate(layers) for m in layer}
    files = sorted((ROOT / pkg).rglob("*.py"))
    for f in files:
        me = _module_name(pkg, f)
        assert me in rank, f"{pkg}/{f.relative_to(ROOT / pkg)} is in no layer of the list"
        for target in _imports(pkg, f):
            if target not in rank:
                target = target.rsplit(".", 1)[0] if "." in target else target
            assert target in rank, f"{me} imports unknown module {target!r}"
            assert rank[target] < rank[me] or (me == "" and rank[target] <= rank[me]), (
                f"{pkg}.{me} (layer {rank[me]}) imports {pkg}.{target} "
                f"(layer {rank[target]}): dependencies must point down")


def test_des_auv_layers():
    _check_layers("des_auv", DES_AUV_LAYERS)


def test_sim_layers():
    _check_layers("sim", SIM_LAYERS)


def test_des_auv_never_imports_sim():
    for f in (ROOT / "des_auv").rglob("*.py"):
        text = f.read_text()
        assert not re.search(r"^\s*(from sim\b|import sim\b)", text, re.M), f


def test_simulate_reaches_the_cli_through_an_entry_point():
    text = (ROOT / "pyproject.toml").read_text()
    assert '[project.entry-points."des_auv.commands"]' in text
    assert 'simulate = "sim.cli:register"' in text


def test_no_code_reads_data_relative_to_the_source_tree():
    """Specs, controllers and scenes come through importlib.resources (package data)."""
    for pkg in ("des_auv", "sim"):
        for f in (ROOT / pkg).rglob("*.py"):
            text = f.read_text()
            assert not re.search(r"__file__\)?\.resolve\(\)\.parent.*specs", text), f
            assert '"specs"' not in text or f.name == "resources.py", f


@pytest.mark.parametrize("pkg", ["des_auv", "sim"])
def test_pyproject_lists_every_package(pkg):
    text = (ROOT / "pyproject.toml").read_text()
    listed = set(re.findall(r'"((?:des_auv|sim)(?:\.\w+)*)"', text.split("packages = [")[1]
                            .split("]")[0]))
    found = {".".join(p.relative_to(ROOT).parent.parts) for p in (ROOT / pkg).rglob("__init__.py")}
    assert found <= listed, f"pyproject.toml misses {sorted(found - listed)}"


def _top_imports(path: Path) -> set[str]:
    """The top-level packages a file imports (at module level or in a function, and in
    the code strings benchmarks run in subprocesses)."""
    text = path.read_text(encoding="utf-8")
    out = {m.group(1) for m in re.finditer(r"^\s*(?:from|import)\s+([A-Za-z_]\w*)", text,
                                           re.M)}
    return out


@pytest.mark.parametrize(("folder", "never"), [
    ("tests", {"benchmarks"}), ("benchmarks", {"tests"}),
    ("testsupport", {"tests", "benchmarks"})])
def test_tests_and_benchmarks_share_testsupport_not_each_other(folder, never):
    for f in sorted((ROOT / folder).rglob("*.py")):
        assert not (_top_imports(f) & never), (
            f"{f.relative_to(ROOT)} imports {sorted(_top_imports(f) & never)}: what tests "
            f"and benchmarks share lives in testsupport/")


def test_architecture_md_module_map_is_current():
    sys.path.insert(0, str(ROOT / "docs"))
    import build_architecture_md

    assert (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8") == \
        build_architecture_md.render(), (
            "docs/architecture.md's module map is stale: run python "
            "docs/build_architecture_md.py")


def test_the_cli_knows_the_backends_the_closed_loop_runs():
    from sim.cli import BACKENDS as CLI_BACKENDS
    from sim.supervision.closed_loop import BACKENDS

    assert CLI_BACKENDS == BACKENDS
