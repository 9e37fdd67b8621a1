# The paper's theorems (Xu & Feng, OCEANS 2009) as data.  `des-auv prove
# proofs/theorems.yaml` decides each one, writes its certificate into proofs/certs/ and
# has proofs/checker.py — which trusts none of des-auv's code — accept or reject it.
#
# subject: {check: AUTOMATON} for one automaton (the lasso, when given, is the witness the
#          theorem names), or {verify: PLANT, supervisor: SUP} for a closed loop.
# expect:  property -> holds | fails.
theorems:
  - id: G-livelock
    paper: §III, Fig. 6
    statement: >-
      G has the livelock ε·(Σ12 Σ24 Σ41)^ω — in the semi-closed area the vehicle goes
      S1 → S2 → S4 → S1 for ever; G is nonblocking and deadlock-free, so the livelock is
      its only failure.
    subject: {check: specs/G.yaml}
    lasso: {prefix: [], cycle: [s12, s24, s41]}
    expect: {nonblocking: holds, deadlock_free: holds, no_livelock: fails}
  - id: Gc-alone
    paper: §IV
    statement: >-
      Gc without its supervisor still has cycles that make no progress (S1 → S0 → S1,
      planning for ever): Gc needs M.
    subject: {check: specs/Gc.yaml}
    expect: {nonblocking: holds, deadlock_free: holds, no_livelock: fails}
  - id: F-alone
    paper: §IV, Fig. 7
    statement: >-
      F alone may reverse, plan, find no path and reverse again for ever (σm23 σm32): its
      interventions are bounded only by the budget counter of M, not by F's shape.
    subject: {check: specs/F.yaml}
    expect: {nonblocking: holds, deadlock_free: holds, no_livelock: fails}
  - id: M-on-Gc
    paper: §IV, Theorem (the controlled automaton Gc has no livelock)
    statement: >-
      Gc under M = (F, φ) is admissible (never disables an uncontrollable event),
      nonblocking, deadlock-free, transparent (changes nothing while Gc behaves), lets
      Σ12 Σ24 Σ41 repeat at most k = 2 times without intervening, resets Gc correctly, and
      cannot intervene for ever without progress (Σg).
    subject: {verify: specs/Gc.yaml, supervisor: specs/M.yaml}
    expect:
      admissible: holds
      nonblocking: holds
      deadlock_free: holds
      livelock_bounded: holds
      reset: holds
      interventions_bounded: holds
      transparent: holds
  - id: paper-M-loops
    paper: §IV, Fig. 7 as drawn
    statement: >-
      The paper's M as drawn (no "no path" outcome, no budget) breaks the livelock but may
      intervene for ever: plan, hand over, fall back into the trap, plan again — the handed
      path counted as progress hides it.
    subject: {verify: tests/data/m_paper/Gc.yaml, supervisor: tests/data/m_paper/M.yaml}
    expect:
      admissible: holds
      nonblocking: holds
      deadlock_free: holds
      livelock_bounded: holds
      reset: holds
      interventions_bounded: fails
      transparent: holds
