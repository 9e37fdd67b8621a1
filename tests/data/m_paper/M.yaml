# The first M (issue 7, kept as a test fixture): it bounds the paper's cycle but not its own
# interventions — Σ01 counted as progress.  `des-auv verify` must find its intervention loop.
# The supervisor M = (F, φ) of Xu & Feng (OCEANS 2009), §IV, Fig. 7, as data.
# What the paper leaves open and how we read it is in docs/supervisor.md.
name: M
description: >-
  Event-feedback supervisor: idle while Gc behaves; after the cycle Σ12 Σ24 Σ41 repeats
  k times it orders real-time path planning (S0); when the vehicle wavers in front of an
  obstacle it orders emergency reverse (S9) first; then it resets Gc and goes idle.
plant: Gc.yaml
automaton: F.yaml
# φ: for each state of F, the controllable events of Gc it enables.  Uncontrollable
# events are never disabled.
control:
  X1:
    enable: [s41, s51, s63, s81, s84, s85]
    reason: idle — Gc runs as G does; the supervisor's orders (→ S0, → S9) are withheld
  X2:
    enable: [s19, s29, s39, s49, s59, s69, s79, s89, s90]
    reason: emergency reverse — only backing off (→ S9) and, once backed off, planning (Σ90)
  X3:
    enable: [s10, s40, s50, s80, s01]
    reason: >-
      real-time path planning — enter S0 from S1, S4, S5 or S8 and hand the new path over
      (Σ01); the calming events (Σ41 …) are withheld so the trap cannot be re-entered
  X4:
    enable: []
    reason: reset of Gc — nothing is ordered until F is idle again
# Event feedback: what raises each event of F.
feedback:
  sm12:
    detector: wander
    sensor: too_close
    reason: the vehicle wavers in front of an obstacle, or comes too close to one
  sm13: {detector: trap, reason: the endless cycle has repeated k times}
  sm23: {event: s90, reason: Gc has backed off and entered planning (Σ90)}
  sm34: {event: s01, reason: the new path is handed to go-to-destination (Σ01)}
  sm41: {internal: true, reason: F ends the reset itself}
# History that Gc's state does not hold, generated from a pattern and a bound k.
detectors:
  trap:
    pattern: [s12, s24, s41]
    bound: 2
    reason: the paper's endless cycle S1 → S2 → S4 → S1 (Fig. 6), twice in a row
  wander:
    pattern: [s24, s42]
    bound: 3
    reason: >-
      "wanders in front of an obstacle": emergency-yaw and holding-distance hand over to
      each other three times in a row without getting past (S2 ↔ S4)
# An intervention (σm12, σm13) puts the detectors to sleep; the new path (Σ01) wakes
# them with their history cleared; σm41 ends F's reset.
interventions: [sm12, sm13]
wake: s01
reset: sm41
# The property to verify: no run holds (Σ12 Σ24 Σ41)^(k+1) without an intervention.
livelock:
  pattern: [s12, s24, s41]
  bound: 2
transparent:
  reference: ../../../specs/G.yaml
