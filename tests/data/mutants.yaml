# Mutants of specs/M.yaml: each replaces one passage of the file and must be rejected,
# naming the properties it breaks, by des-auv verify and by proofs/checker.py
# (tests/test_mutants.py).
- name: trap_bound_3
  why: 'wrong bound: the trap detector waits for k = 3 repetitions, the property allows 2'
  replace: "    pattern: [s12, s24, s41]\n    bound: 2\n    interleaved: [s24, s42]"
  with: "    pattern: [s12, s24, s41]\n    bound: 3\n    interleaved: [s24, s42]"
  breaks:
  - livelock_bounded
- name: trap_wrong_event
  why: 'detector wired to the wrong event: it watches Σ12 Σ24 Σ42, not the trap''s Σ41'
  replace: "    pattern: [s12, s24, s41]\n    bound: 2\n    interleaved: [s24, s42]"
  with: "    pattern: [s12, s24, s42]\n    bound: 2\n    interleaved: [s24, s42]"
  breaks:
  - livelock_bounded
- name: trap_in_a_row
  why: 'the trap read strictly in a row (the paper''s words, literally): a hand-over Σ42 Σ24
    inside a round breaks the count, and the cycle goes on unchecked'
  replace: "    pattern: [s12, s24, s41]\n    bound: 2\n    interleaved: [s24, s42]"
  with: "    pattern: [s12, s24, s41]\n    bound: 2"
  breaks:
  - livelock_bounded
- name: reset_orders
  why: 'a reset that orders: F''s reset state enables Σ10 (→ planning)'
  replace: "  X4:\n    enable: []"
  with: "  X4:\n    enable: [s10]"
  breaks:
  - nonblocking
  - deadlock_free
- name: idle_withholds
  why: idle that withholds every calming event (X1 enables nothing)
  replace: '    enable: [s41, s51, s63, s81, s84, s85]

    '
  with: '    enable: []

    '
  breaks:
  - transparent
- name: idle_drops_s51
  why: idle that drops Σ51
  replace: '    enable: [s41, s51, s63, s81, s84, s85]

    '
  with: '    enable: [s41, s63, s81, s84, s85]

    '
  breaks:
  - transparent
- name: plan_reenters_trap
  why: 'planning that re-enters the trap: X3 enables Σ41'
  replace: '    enable: [s10, s40, s50, s80, s01,'
  with: '    enable: [s41, s10, s40, s50, s80, s01,'
  breaks:
  - livelock_bounded
- name: never_wakes
  why: 'the detectors are never woken: no wake event'
  replace: 'wake: s01

    '
  with: ''
  breaks:
  - livelock_bounded
  - reset
- name: budget_reset_by_s01
  why: the budget is reset by the supervisor's own hand-over (Σ01)
  replace: '    reset: [sg]

    '
  with: '    reset: [sg, s01]

    '
  breaks:
  - interventions_bounded
- name: budget_ignores_plans
  why: 'the budget counts reverses only: plans go uncounted'
  replace: "    count: [sm12, sm13, sm32]\n    reset: [sg]"
  with: "    count: [sm12]\n    reset: [sg]"
  breaks:
  - interventions_bounded
- name: surface_orders_nothing
  why: 'surface and report that orders nothing: X5 enables no way up'
  replace: '    enable: [s19, s29, s39, s49, s59, s69, s79, s89, s0r, s9r]'
  with: '    enable: []'
  breaks:
  - nonblocking
  - deadlock_free
- name: reverse_lets_resume
  why: a reverse that lets the vehicle resume its course (X2 enables Σ41)
  replace: "    enable: [s19, s29, s39, s49, s59, s69, s79, s89, s90]\n    reason: emergency"
  with: "    enable: [s41, s19, s29, s39, s49, s59, s69, s79, s89, s90]\n    reason: emergency"
  breaks:
  - livelock_bounded
- name: budget_counts_nothing_real
  why: the budget counts F's reset only, never an intervention
  replace: "    count: [sm12, sm13, sm32]\n    reset: [sg]"
  with: "    count: [sm41]\n    reset: [sg]"
  breaks:
  - interventions_bounded
- name: reset_is_wrong_event
  why: the reset event is σm23 (raised by Σ90), not F's own σm41
  replace: 'reset: sm41

    '
  with: 'reset: sm23

    '
  breaks:
  - reset
