"""``des-auv prove THEOREMS.yaml``: decide each theorem, write its certificate, and have
the independent checker (``--checker``; by default ``checker.py`` beside the theorems
file, else the copy of ``proofs/checker.py`` the wheel ships as ``des_auv.proofs``)
accept or reject it.

A theorem (``proofs/theorems.yaml``) names its subject — ``{check: AUTOMATON}``,
``{verify: PLANT, supervisor: SUP}`` (with ``maximal: livelock`` or ``maximal: SPEC`` for
the comparison with supcon) or ``{synth: PLANT, pattern: [...], bound: K}`` /
``{synth: PLANT, spec: SPEC}`` (with ``uncontrollable: [...]`` or ``all`` for another
partition; verdict ``supervisor_exists``) — and the expected verdict of each property.  A
``check`` theorem may name the lasso it is about (``lasso: {prefix, cycle}``): des-auv
confirms that it is a run whose cycle makes no progress, and the certificate carries that
lasso instead of the first one found, so the checker confirms the theorem's own witness.
"""

from __future__ import annotations

import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .errors import DesError, SpecError
from .io.located import Checker, LocatedMap, load_located, plain, read_text
from .limits import MAX_YAML_BYTES

__all__ = ["Theorem", "load_theorems", "prove", "ProofResult"]

VERDICTS = ("holds", "fails")


@dataclass
class Theorem:
    id: str
    statement: str
    subject: dict[str, Any]
    expect: dict[str, str]
    paper: str = ""
    lasso: dict[str, list[str]] | None = None
    line: int = 0


@dataclass
class ProofResult:
    theorem: Theorem
    got: dict[str, str] = field(default_factory=dict)
    certificate: Path | None = None
    checker_ok: bool = False
    checker_says: str = ""

    @property
    def as_expected(self) -> bool:
        return all(self.got.get(k) == v for k, v in self.theorem.expect.items())

    @property
    def ok(self) -> bool:
        return self.as_expected and self.checker_ok


def load_theorems(path: str | Path) -> list[Theorem]:
    p = str(path)
    doc = load_located(read_text(path, MAX_YAML_BYTES), p, "a theorems file", ("theorems",),
                       ("theorems",))
    ck = Checker(p)
    seq = ck.sequence(doc, "theorems", "theorems", allow_null=False)
    out: list[Theorem] = []
    seen: set[str] = set()
    for i in range(len(seq)):
        t = ck.mapping(seq, i, f"theorem {i + 1}",
                       ("id", "paper", "statement", "subject", "expect", "lasso"),
                       ("id", "statement", "subject", "expect"))
        tid = ck.string(t, "id", "id")
        if tid in seen:
            raise ck.fail(t, f"two theorems are named {tid!r}", "id")
        seen.add(tid)
        subject = _subject(ck, t, tid)
        exp = ck.mapping(t, "expect", f"{tid}: expect")
        expect = {str(k): ck.string(exp, k, f"{tid}: expect {k}") for k in exp}
        for k, v in expect.items():
            if v not in VERDICTS:
                raise ck.fail(exp, f"{tid}: expect {k}: holds or fails, not {v!r}", k)
        lasso = None
        if "lasso" in t:
            lm = ck.mapping(t, "lasso", f"{tid}: lasso", ("prefix", "cycle"), ("cycle",))
            lasso = {"prefix": ck.names(lm, "prefix", "prefix") if "prefix" in lm else [],
                     "cycle": ck.names(lm, "cycle", "cycle")}
        out.append(Theorem(tid, ck.string(t, "statement", "statement"), subject, expect,
                           ck.string(t, "paper", "paper") if "paper" in t else "", lasso,
                           t.line if isinstance(t, LocatedMap) else 0))
    return out


SUBJECT_FORMS = ("{check: FILE}, {verify: PLANT, supervisor: SUP[, maximal: livelock|SPEC]} "
                 "or {synth: PLANT, pattern: [EVENTS], bound: K | spec: SPEC"
                 "[, uncontrollable: [EVENTS]|all]}")


def _subject(ck: Checker, t: Any, tid: str) -> dict[str, Any]:
    subj = ck.mapping(t, "subject", f"{tid}: subject")
    keys = set(subj)
    what = f"{tid}: subject"
    if keys == {"check"}:
        return {"check": ck.string(subj, "check", what)}
    if {"verify", "supervisor"} <= keys <= {"verify", "supervisor", "maximal"}:
        return {k: ck.string(subj, k, f"{what} {k}") for k in keys}
    if "synth" in keys and keys - {"synth", "uncontrollable"} in ({"pattern", "bound"},
                                                                   {"spec"}):
        out: dict[str, Any] = {"synth": ck.string(subj, "synth", what)}
        if "spec" in keys:
            out["spec"] = ck.string(subj, "spec", f"{what} spec")
        else:
            out["pattern"] = ck.names(subj, "pattern", f"{what} pattern")
            out["bound"] = ck.integer(subj, "bound", f"{what} bound", lo=1)
        if "uncontrollable" in keys:
            u = plain(subj["uncontrollable"])
            out["uncontrollable"] = (u if u == "all" else
                                     ck.names(subj, "uncontrollable", f"{what} uncontrollable"))
        return out
    raise ck.fail(t, f"{tid}: subject is {SUBJECT_FORMS}", "subject")


def _synth_cert(subj: dict[str, Any], root: Path) -> dict[str, Any]:
    from .algorithms.control import make_uncontrollable, synthesize
    from .algorithms.patterns import pattern_spec
    from .certificate import synth_certificate
    from .io import load

    f = subj["synth"]
    plant = load(root / f)
    made = subj.get("uncontrollable") or []
    if made == "all":
        made = list(plant.events)
    plant = make_uncontrollable(plant, made)
    if "spec" in subj:
        spec = load(root / subj["spec"])
        desc: dict[str, Any] = {"file": root / subj["spec"]}
    else:
        spec = pattern_spec(plant.event_objects, subj["pattern"], subj["bound"])
        desc = {"pattern": subj["pattern"], "bound": subj["bound"]}
    cert = synth_certificate(plant, synthesize(plant, spec), root / f, desc, made)
    _relative(cert, root)
    return cert


def _with_lasso(cert: dict[str, Any], aut: Any, lasso: dict[str, list[str]],
                progress: Any, where: str) -> None:
    """Put the theorem's lasso into the certificate, once des-auv has confirmed it."""
    import numpy as np

    q = aut.run(lasso["prefix"])
    end = aut.run(lasso["cycle"], q) if q is not None else None
    if q is None or end != q:
        raise DesError(f"{where}: the lasso is not a run of {aut.name} whose cycle returns "
                       f"to where it starts")
    prog_states = aut.marked_mask if progress is None else np.isin(
        np.arange(aut.n_states), [aut.state_index(s) for s in progress.states])
    prog_events = set() if progress is None else set(progress.events)
    p = q
    for e in lasso["cycle"]:
        if e in prog_events or prog_states[p]:
            raise DesError(f"{where}: the lasso's cycle makes progress ({e})")
        p = aut.run([e], p)
    v = cert["verdicts"]["no_livelock"]
    v.update(holds=False, lasso={"prefix": list(lasso["prefix"]),
                                 "cycle": list(lasso["cycle"])}, state=aut.states[q])
    v.pop("rank", None)


def prove(theorems: list[Theorem], out: Path, checker: Path, root: Path = Path(".")
          ) -> list[ProofResult]:
    from .certificate import check_certificate, verify_certificate, write_certificate
    from .check import check
    from .io import load
    from .supervisor import load_supervisor
    from .verify import verify

    out.mkdir(parents=True, exist_ok=True)
    results = []
    for th in theorems:
        res = ProofResult(th)
        if "check" in th.subject:
            f = th.subject["check"]
            aut = load(root / f)
            rep = check(aut)
            cert = check_certificate(rep, root / f)
            _relative(cert, root)
            if th.lasso is not None:
                _with_lasso(cert, aut, th.lasso, rep.progress, f"theorem {th.id}")
        elif "synth" in th.subject:
            cert = _synth_cert(th.subject, root)
        else:
            plant_f, sup_f = th.subject["verify"], th.subject["supervisor"]
            sup = load_supervisor(root / sup_f)
            plant = load(root / plant_f)
            spec, desc = _maximal_spec(th.subject.get("maximal"), plant, sup, root)
            vrep = verify(plant, sup, maximal=spec)
            cert = verify_certificate(vrep, root / plant_f, root / sup_f, sup, desc)
            _relative(cert, root)
        res.got = {k: "holds" if v["holds"] else "fails" for k, v in cert["verdicts"].items()}
        unknown = [k for k in th.expect if k not in res.got]
        if unknown:
            raise SpecError(str(th.subject), th.line, f"theorem {th.id}: no property "
                            f"{unknown[0]!r} (known: {', '.join(res.got)})")
        res.certificate = out / f"{th.id}.json"
        write_certificate(cert, res.certificate)
        proc = subprocess.run([sys.executable, str(checker), str(res.certificate), "--root",
                               str(root)], capture_output=True, text=True)
        res.checker_ok = proc.returncode == 0
        res.checker_says = (proc.stdout if res.checker_ok else proc.stderr).strip()
        results.append(res)
    return results


def _maximal_spec(what: str | None, plant: Any, sup: Any, root: Path
                  ) -> tuple[Any, dict[str, Any] | None]:
    if what is None:
        return None, None
    from .algorithms.patterns import pattern_spec
    from .io import load

    if what == "livelock":
        desc: dict[str, Any] = {"pattern": list(sup.livelock_pattern),
                                "bound": sup.livelock_bound}
        if sup.livelock_interleaved:
            desc["interleaved"] = list(sup.livelock_interleaved)
        return (pattern_spec(plant.event_objects, list(sup.livelock_pattern),
                             sup.livelock_bound, interleaved=sup.livelock_interleaved), desc)
    return load(root / what), {"file": root / what}


def _relative(cert: dict[str, Any], root: Path) -> None:
    """Spec paths relative to ``root``, so the certificate is portable with the repo."""
    base = root.resolve()
    for entry in cert["inputs"].values():
        p = Path(entry["path"]).resolve()  # (a relative path is the working folder's)
        try:
            entry["path"] = str(p.relative_to(base))
        except ValueError:  # outside the root: the checker reads it where it is
            entry["path"] = str(p)


def format_results(results: list[ProofResult]) -> str:
    lines = []
    for r in results:
        th = r.theorem
        mark = "PROVED" if r.ok else ("CHECKER REJECTED" if r.as_expected else "NOT AS STATED")
        lines.append(f"{th.id} ({th.paper}): {mark}")
        for k, want in th.expect.items():
            got = r.got.get(k, "?")
            lines.append(f"  {k:<22} {got}" + ("" if got == want else f"  (expected {want})"))
        lines.append(f"  certificate {r.certificate}: "
                     + ("accepted by the independent checker" if r.checker_ok else
                        "REJECTED: " + r.checker_says))
    n = sum(r.ok for r in results)
    lines.append(f"{n}/{len(results)} theorems proved and independently checked")
    return "\n".join(lines) + "\n"
