# The controlled automaton Gc of Xu & Feng (OCEANS 2009), §IV, Fig. 8.
# Gc = (Q ∪ {S0, S9}, Γ × Σ', δc, S1, {S1}): G plus S0 (generate a new path in real
# time) and S9 (emergency reverse), with the added events Σ10 Σ40 Σ50 Σ80 (→ S0),
# Σ01 (S0 → S1), Σ19 … Σ89 (→ S9) and Σ90 (S9 → S0).
# G's events keep G's partition (see specs/G.yaml); every added event is the
# supervisor's order, so controllable: the supervisor M = (F, φ) enables them through
# its control pattern γ = φ(x) (paper-model §5).
name: Gc
description: >-
  Controlled obstacle-avoidance automaton Gc (Xu & Feng 2009, Fig. 8): G plus real-time
  path planning (S0) and emergency reverse (S9), entered on the supervisor's orders.
states:
  - {id: S0, label: real-time path planning}
  - {id: S1, label: go-to-destination}
  - {id: S2, label: emergency-yaw}
  - {id: S3, label: emergency-ascend}
  - {id: S4, label: holding-distance}
  - {id: S5, label: holding-altitude}
  - {id: S6, label: holding-distance + emergency-ascend}
  - {id: S7, label: holding-altitude + emergency-ascend}
  - {id: S8, label: holding-distance + holding-altitude}
  - {id: S9, label: emergency reverse}
events:
  - {id: s12, label: Σ12, controllable: false, reason: "new detection: the forward sonar sees an obstacle"}
  - {id: s13, label: Σ13, controllable: false, reason: "new detection: the forward-down sonar sees an obstacle"}
  - {id: s24, label: Σ24, controllable: false, reason: "the forward sonar clears while a side sonar holds the obstacle: emergency-yaw has nothing left to act on"}
  - {id: s35, label: Σ35, controllable: false, reason: "the forward-down sonar clears while the downward sonar sees the obstacle: emergency-ascend has nothing left to act on"}
  - {id: s41, label: Σ41, controllable: true, reason: "the side sonar clears (obstacle passed): the autopilot decides to leave the contour and resume the path"}
  - {id: s42, label: Σ42, controllable: false, reason: "new detection: the forward sonar sees an obstacle again"}
  - {id: s46, label: Σ46, controllable: false, reason: "new detection: the forward-down sonar sees an obstacle while following a side"}
  - {id: s51, label: Σ51, controllable: true, reason: "the downward sonar clears: the autopilot decides to leave the bottom and resume the path"}
  - {id: s53, label: Σ53, controllable: false, reason: "new detection: the forward-down sonar sees an obstacle again"}
  - {id: s57, label: Σ57, controllable: false, reason: "new detection: the forward-down sonar sees an obstacle while following the bottom"}
  - {id: s63, label: Σ63, controllable: true, reason: "the side clears while ascending: the autopilot decides to drop holding-distance"}
  - {id: s68, label: Σ68, controllable: false, reason: "the forward-down sonar clears while following a side with the bottom below: emergency-ascend has nothing left to act on"}
  - {id: s72, label: Σ72, controllable: false, reason: "new detection: the forward sonar sees an obstacle in S7"}
  - {id: s78, label: Σ78, controllable: false, reason: "new detection: a side sonar sees an obstacle in S7"}
  - {id: s81, label: Σ81, controllable: true, reason: "all sonars clear: the autopilot decides to leave both contours and resume the path"}
  - {id: s84, label: Σ84, controllable: true, reason: "the bottom clears, the side is still seen: the autopilot decides to drop holding-altitude"}
  - {id: s85, label: Σ85, controllable: true, reason: "the side clears, the bottom is still seen: the autopilot decides to drop holding-distance"}
  - {id: s86, label: Σ86, controllable: false, reason: "new detection: the forward-down sonar sees an obstacle in S8"}
  - {id: s87, label: Σ87, controllable: false, reason: "new detection: the forward-down sonar sees an obstacle in S8 with the side clear"}
  - {id: s10, label: Σ10, controllable: true, reason: "the supervisor orders real-time path planning from go-to-destination"}
  - {id: s40, label: Σ40, controllable: true, reason: "the supervisor orders real-time path planning from holding-distance"}
  - {id: s50, label: Σ50, controllable: true, reason: "the supervisor orders real-time path planning from holding-altitude"}
  - {id: s80, label: Σ80, controllable: true, reason: "the supervisor orders real-time path planning from holding-distance + holding-altitude"}
  - {id: s01, label: Σ01, controllable: true, reason: "the supervisor hands the new path to go-to-destination"}
  - {id: s19, label: Σ19, controllable: true, reason: "the supervisor orders emergency reverse from S1"}
  - {id: s29, label: Σ29, controllable: true, reason: "the supervisor orders emergency reverse from S2"}
  - {id: s39, label: Σ39, controllable: true, reason: "the supervisor orders emergency reverse from S3"}
  - {id: s49, label: Σ49, controllable: true, reason: "the supervisor orders emergency reverse from S4"}
  - {id: s59, label: Σ59, controllable: true, reason: "the supervisor orders emergency reverse from S5"}
  - {id: s69, label: Σ69, controllable: true, reason: "the supervisor orders emergency reverse from S6"}
  - {id: s79, label: Σ79, controllable: true, reason: "the supervisor orders emergency reverse from S7"}
  - {id: s89, label: Σ89, controllable: true, reason: "the supervisor orders emergency reverse from S8"}
  - {id: s90, label: Σ90, controllable: true, reason: "the supervisor ends the reverse and orders real-time path planning"}
transitions:
  - [S1, s12, S2]
  - [S1, s13, S3]
  - [S2, s24, S4]
  - [S3, s35, S5]
  - [S4, s41, S1]
  - [S4, s42, S2]
  - [S4, s46, S6]
  - [S5, s51, S1]
  - [S5, s53, S3]
  - [S5, s57, S7]
  - [S6, s63, S3]
  - [S6, s68, S8]
  - [S7, s78, S8]
  - [S7, s72, S2]
  - [S8, s81, S1]
  - [S8, s84, S4]
  - [S8, s85, S5]
  - [S8, s86, S6]
  - [S8, s87, S7]
  - [S1, s10, S0]
  - [S4, s40, S0]
  - [S5, s50, S0]
  - [S8, s80, S0]
  - [S0, s01, S1]
  - [S1, s19, S9]
  - [S2, s29, S9]
  - [S3, s39, S9]
  - [S4, s49, S9]
  - [S5, s59, S9]
  - [S6, s69, S9]
  - [S7, s79, S9]
  - [S8, s89, S9]
  - [S9, s90, S0]
initial: S1
marked: [S1]
# A path replanned by the supervisor (Σ01) is progress: the vehicle leaves the trap on
# a new path.  Nothing else is (S1 means navigating, not arrived).  Gc on its own still
# holds every cycle of G; it is M that keeps them from repeating for ever.
progress:
  events: [s01]
  states: []
  reason: a replanned path (Σ01) is progress; S1 means navigating, not arrived
