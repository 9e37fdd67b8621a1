# The paper's theorems (Xu & Feng, OCEANS 2009) as data.  `des-auv prove
# proofs/theorems.yaml` decides each one, writes its certificate into proofs/certs/ and
# has proofs/checker.py — which trusts none of des-auv's code — accept or reject it.
#
# subject: {check: AUTOMATON} for one automaton (the lasso, when given, is the witness the
#          theorem names); {verify: PLANT, supervisor: SUP} for a closed loop (maximal:
#          livelock adds the comparison with supcon for the supervisor's livelock spec);
#          {synth: PLANT, pattern: [...], bound: K} for supcon (uncontrollable: [...] or
#          all: under another partition).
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
  - id: supcon-G
    paper: §III–IV (what a disabling supervisor could do)
    statement: >-
      Under the declared partition a supervisor exists that lets Σ12 Σ24 Σ41 repeat at
      most twice in a row on G (supcon, 16 states): it withholds Σ41 the third time round
      — keep following the wall — and nothing else.
    subject: {synth: specs/G.yaml, pattern: [s12, s24, s41], bound: 2}
    expect: {supervisor_exists: holds}
  - id: supcon-G-all-uncontrollable
    paper: §III–IV (why the paper adds states)
    statement: >-
      With every event of G uncontrollable no supervisor exists for the same
      specification: the cycle is made of events nobody may refuse, so it cannot be
      broken inside G — the paper has to add states and events (Gc).
    subject: {synth: specs/G.yaml, pattern: [s12, s24, s41], bound: 2, uncontrollable: all}
    expect: {supervisor_exists: fails}
  - id: supcon-Gc
    paper: §IV
    statement: >-
      On Gc under the declared partition supcon exists (19 states) and, like on G, only
      withholds Σ41 the third time round: a disabling supervisor may allow planning but
      never needs it.
    subject: {synth: specs/Gc.yaml, pattern: [s12, s24, s41], bound: 2}
    expect: {supervisor_exists: holds}
  - id: supcon-Gc-G-uncontrollable
    paper: §IV
    statement: >-
      On Gc with every event of G uncontrollable no supervisor exists either: Σ10 can be
      allowed but not forced, so only an event-feedback supervisor that orders (M) breaks
      the cycle.
    subject:
      synth: specs/Gc.yaml
      pattern: [s12, s24, s41]
      bound: 2
      uncontrollable: [s12, s13, s24, s35, s41, s42, s46, s51, s53, s57, s63, s68, s72,
                       s78, s81, s84, s85, s86, s87]
    expect: {supervisor_exists: fails}
  - id: M-within-supcon
    paper: §IV
    statement: >-
      M is not the most permissive supervisor for "the cycle at most twice in a row":
      supcon on Gc lets the vehicle plan at once and end at the surface (Σ10 Σ0r), which
      M refuses — M plans only when its trap detector fires.
    subject: {verify: specs/Gc.yaml, supervisor: specs/M.yaml, maximal: livelock}
    expect: {maximal: fails}
