"""``des-auv prove THEOREMS.yaml``: decide each theorem, write its certificate, and have
the independent checker (``proofs/checker.py``, beside the theorems file unless
``--checker`` says) accept or reject it.

A theorem (``proofs/theorems.yaml``) names its subject — ``{check: AUTOMATON}`` or
``{verify: PLANT, supervisor: SUP}`` — and the expected verdict of each property.  A
``check`` theorem may name the lasso it is about (``lasso: {prefix, cycle}``): des-auv
confirms that it is a run whose cycle makes no progress, and the certificate carries that
lasso instead of the first one found, so the checker confirms the theorem's own witness.
"""

from __future__ import annotations

import contextlib
import os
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
    subject: dict[str, str]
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
        subj = ck.mapping(t, "subject", f"{tid}: subject")
        keys = set(subj)
        if keys not in ({"check"}, {"verify", "supervisor"}):
            raise ck.fail(t, f"{tid}: subject is {{check: FILE}} or {{verify: PLANT, "
                             f"supervisor: SUP}}", "subject")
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
        out.append(Theorem(tid, ck.string(t, "statement", "statement"),
                           {str(k): str(plain(v)) for k, v in subj.items()}, expect,
                           ck.string(t, "paper", "paper") if "paper" in t else "", lasso,
                           t.line if isinstance(t, LocatedMap) else 0))
    return out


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
            cert = check_certificate(rep, f)
            if th.lasso is not None:
                _with_lasso(cert, aut, th.lasso, rep.progress, f"theorem {th.id}")
        else:
            plant_f, sup_f = th.subject["verify"], th.subject["supervisor"]
            sup = load_supervisor(root / sup_f)
            vrep = verify(load(root / plant_f), sup)
            cert = verify_certificate(vrep, plant_f, sup_f, sup)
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


def _relative(cert: dict[str, Any], root: Path) -> None:
    """Spec paths relative to ``root``, so the certificate is portable with the repo."""
    base = root.resolve()
    for entry in cert["inputs"].values():
        p = Path(entry["path"])
        if p.is_absolute():
            with contextlib.suppress(ValueError):
                entry["path"] = str(p.resolve().relative_to(base))
        else:
            entry["path"] = os.path.normpath(p)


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
