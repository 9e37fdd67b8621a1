"""docs/conventions.md is current, every public name keeps the convention of its
category, and the page's table of commands says what ``--help`` prints."""

from __future__ import annotations

import dataclasses
import re
import typing
import warnings

import pytest

import des_auv
from des_auv.cli import main
from docs import build_conventions_md as conv
from tests.conftest import ROOT


def test_conventions_md_is_current():
    assert (ROOT / "docs" / "conventions.md").read_text(encoding="utf-8") == conv.render(), (
        "docs/conventions.md is stale: run python docs/build_conventions_md.py")


@pytest.mark.parametrize(("name", "fn"), conv.public_functions())
def test_each_public_function_returns_what_its_category_says(name, fn):
    cat = conv.category(name)
    hint = typing.get_type_hints(fn)["return"]
    if cat == "operation":
        assert hint is des_auv.Automaton, name
    elif cat == "predicate":
        assert hint is bool, name
    elif cat in ("synthesis", "report"):
        assert dataclasses.is_dataclass(hint), name
        fields = {f.name for f in dataclasses.fields(hint)}
        assert "supervisor" in fields and hasattr(hint, "reason"), name
    elif cat == "verdict":
        fields = {f.name for f in dataclasses.fields(hint)} if dataclasses.is_dataclass(
            hint) else set()
        # truthy by its verdict: its own __bool__, or ReportVerdict's (a dataclass has none)
        assert ("holds" in fields or hasattr(hint, "holds")) and hasattr(hint, "__bool__"), name


def test_verdicts_are_truthy_exactly_when_they_hold():
    G, Gc = des_auv.load_packaged("G"), des_auv.load_packaged("Gc")
    for rep in (des_auv.check(G), des_auv.livelocks(G), des_auv.check(Gc, progress=["sg"]),
                des_auv.language_included(G, G), des_auv.controllability(G, G)):
        assert bool(rep) is rep.holds
    assert not des_auv.check(G) and not des_auv.livelocks(G)


def test_the_old_spellings_warn_and_still_work():
    G = des_auv.load_packaged("G")
    with pytest.warns(DeprecationWarning, match="synthesize_live"):
        old = des_auv.supcon_live(G).supervisor
    new = des_auv.synthesize_live(G)
    assert old == new.supervisor == des_auv.supcon_live(G)
    with pytest.warns(DeprecationWarning, match="synthesize_live"):
        assert des_auv.supcon_live(G).empty is new.empty
    assert isinstance(des_auv.supcon_live(G), des_auv.Automaton)
    with pytest.warns(des_auv.PackagedFallbackWarning, match=r"load_packaged\('G'\)"):
        assert des_auv.load("G") == G
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        des_auv.load(ROOT / "specs" / "G.yaml")  # a path: no warning


def _help(capsys: pytest.CaptureFixture[str], command: str) -> str:
    assert main([*command.split(), "--help"]) == 0
    return capsys.readouterr().out


@pytest.mark.parametrize("command", [name for name, _ in conv.commands()])
def test_the_command_table_says_what_help_prints(command, capsys):
    rows = {m.group(1): (m.group(2), m.group(3)) for m in re.finditer(
        r"^\| `des-auv ([^`]+)` \| ([^|]*) \| ([^|]*) \|$",
        (ROOT / "docs" / "conventions.md").read_text(encoding="utf-8"), re.M)}
    assert command in rows, f"des-auv {command} is not in docs/conventions.md"
    text = _help(capsys, command)
    block = text.split("\noptions:\n", 1)[1].split("\n\n", 1)[0]
    # one entry per option: its spellings ("-o OUT, --output OUT"; an old spelling beside
    # the new one, "--heading-mode {…}, --mode {…}")
    entries = [set(re.findall(r"(?<![\w-])(--?[a-z][a-z0-9-]*)", line.strip().split("  ")[0]))
               for line in block.splitlines() if re.match(r"^  -", line)]
    entries = [e for e in entries if "--help" not in e]
    listed = set(re.findall(r"`(--?[a-z][a-z0-9-]*)`", rows[command][1]))
    # every option the table lists is an option --help shows, and every option --help
    # shows is in the table (by its long spelling)
    for option in listed:
        assert any(option in e for e in entries), (command, option)
    for e in entries:
        assert e & listed, (command, sorted(e))
    usage = text.split("\n\n", 1)[0]
    for arg in rows[command][0].split():
        if arg != "—":
            assert arg in usage, (command, arg)


def test_every_command_is_in_the_table():
    names = {name for name, _ in conv.commands()}
    for c in ("check", "verify", "synth", "reduce", "diagnose", "render", "convert",
              "info", "prove", "simulate", "scenarios list", "scenarios run",
              "campaign run", "campaign resume", "campaign report"):
        assert c in names, c
