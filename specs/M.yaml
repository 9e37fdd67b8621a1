# The supervisor M = (F, φ) of Xu & Feng (OCEANS 2009), §IV, Fig. 7, as data.
# What the paper leaves open and how we read it is in docs/supervisor.md.
name: M
description: >-
  Event-feedback supervisor: idle while Gc behaves; after the cycle Σ12 Σ24 Σ41 repeats
  k times (or the path it handed over is blocked) it orders real-time path planning (S0);
  when the vehicle wavers in front of an obstacle or comes too close it orders emergency
  reverse (S9) first; a plan that finds no path sends it back to the reverse; then it
  resets Gc and goes idle.  Its interventions are budgeted: n of them without getting
  nearer the goal and it ends the episode safely — surface and report.
plant: Gc.yaml
automaton: F.yaml
# φ: for each state of F, the controllable events of Gc it enables.  Uncontrollable
# events are never disabled.
control:
  X1:
    enable: [s41, s51, s63, s81, s84, s85]
    reason: idle — Gc runs as G does; the supervisor's orders (→ S0, → S9, → SR) are withheld
  X2:
    enable: [s19, s29, s39, s49, s59, s69, s79, s89, s90]
    reason: emergency reverse — only backing off (→ S9) and, once backed off, planning (Σ90)
  X3:
    enable: [s10, s40, s50, s80, s01, s19, s29, s39, s49, s59, s69, s79, s89, s90]
    reason: >-
      real-time path planning — enter S0 from S1, S4, S5 or S8 and hand the new path over
      (Σ01); back off first (→ S9, then Σ90) when the vehicle is too close to something
      where it is; the calming events (Σ41 …) are withheld so the trap cannot be re-entered
  X4:
    enable: []
    reason: reset of Gc — nothing is ordered until F is idle again
  X5:
    enable: [s19, s29, s39, s49, s59, s69, s79, s89, s0r, s9r]
    reason: >-
      surface and report — back off (→ S9) from wherever Gc is, then end the episode at the
      surface (Σ9r, or Σ0r from planning); nothing else is ordered again
# Event feedback: what raises each event of F.
feedback:
  sm12:
    detector: wander
    sensor: too_close
    reason: the vehicle wavers in front of an obstacle, or comes too close to one
  sm13:
    detector: trap
    sensor: path_blocked
    reason: the endless cycle has repeated k times, or new returns block the path handed over
  sm23: {event: s90, reason: Gc has backed off and entered planning (Σ90)}
  sm32: {event: s0f, reason: the planner found no path (Σ0f) — back off and look again}
  sm34: {event: s01, reason: the new path is handed to go-to-destination (Σ01)}
  sm41: {internal: true, reason: F ends the reset itself}
  sm25: {detector: budget, reason: the intervention budget is spent while reversing}
  sm35: {detector: budget, reason: the intervention budget is spent while planning}
# History that Gc's state does not hold.  A pattern detector is generated from a pattern
# and a bound k; a counter counts events until a reset event clears it.
detectors:
  trap:
    pattern: [s12, s24, s41]
    bound: 2
    interleaved: [s24, s42]
    reason: >-
      the paper's endless cycle S1 → S2 → S4 → S1 (Fig. 6), twice in a row — read through
      the hand-overs between emergency-yaw and holding-distance (Σ42, Σ24) that may come
      within a cycle: S1 → S2 → S4 → S2 → S4 → S1 is the same trap (seen in a U-trap
      where M otherwise watched 25 such cycles go by)
  wander:
    pattern: [s24, s42]
    bound: 3
    reason: >-
      "wanders in front of an obstacle": emergency-yaw and holding-distance hand over to
      each other three times in a row without getting past (S2 ↔ S4)
  budget:
    count: [sm12, sm13, sm32]
    reset: [sg]
    bound: 10
    reason: >-
      ten interventions (a reverse, a plan, a replan of a blocked path, a plan that found
      no path) without getting nearer the goal: the trap is not one the supervisor can get
      the vehicle out of — end the episode safely rather than intervene for ever (a U-trap
      of the family turned off its axis took nine: each corner's unseen water is planned
      through, seen blocked and replanned)
# An intervention (σm12, σm13) puts the pattern detectors to sleep; the new path (Σ01)
# wakes them with their history cleared; σm41 ends F's reset.
interventions: [sm12, sm13]
wake: s01
reset: sm41
# The properties to verify.  livelock: no run holds (Σ12 Σ24 Σ41)^(k+1) without an
# intervention — with any Σ24/Σ42 hand-overs between the cycle's events.  interventions_bounded: no run intervenes for ever without progress.
livelock:
  pattern: [s12, s24, s41]
  bound: 2
  interleaved: [s24, s42]
interventions_bounded:
  count: [sm12, sm13, sm32]
  progress: [sg]
  reason: >-
    a cycle of the closed loop that intervenes (reverse, plan, plan again) and never gets
    nearer the goal is the supervisor looping; progress is Σg, which only the world raises
# transparent: while M is idle (no intervention enabled) the closed loop allows every
# string of G — M changes nothing while Gc behaves.
transparent:
  reference: G.yaml
  reason: >-
    Gc is G plus the supervisor's orders (S0, S9, SR and the events into them); while M
    is idle none of them is ordered and everything G can do is allowed
