# The obstacle-avoidance automaton G of Xu & Feng (OCEANS 2009), §III, Fig. 5, Table I.
# G = (Q, Σ, δ, q0, Qm) with Q = {S1..S8}, 19 events Σij : Si → Sj, q0 = S1, Qm = {S1}.
#
# Controllability is ours (the paper splits Σ into Σc and Σu without listing them);
# the rule, from ../docs/choices.md:
#   * a NEW DETECTION (an obstacle appears in a sonar) is raised by the world:
#     uncontrollable;
#   * a CLEARING that ends an EMERGENCY behaviour (emergency-yaw, emergency-ascend act
#     on a forward return and have nothing to do without one): uncontrollable;
#   * a CLEARING that ends a HOLDING behaviour (holding-distance, holding-altitude can
#     keep following a contour they have lost sight of): the autopilot decides when to
#     let go, so controllable.
# Event ids are ASCII (s12); labels are the paper's names (Σ12).
name: G
description: >-
  Obstacle-avoidance automaton G (Xu & Feng 2009, Fig. 5): each state runs one or two
  fuzzy behaviours; sonar events switch between them.
states:
  - {id: S1, label: go-to-destination}
  - {id: S2, label: emergency-yaw}
  - {id: S3, label: emergency-ascend}
  - {id: S4, label: holding-distance}
  - {id: S5, label: holding-altitude}
  - {id: S6, label: holding-distance + emergency-ascend}
  - {id: S7, label: holding-altitude + emergency-ascend}
  - {id: S8, label: holding-distance + holding-altitude}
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
initial: S1
marked: [S1]
# Nothing in G is progress.  S1 is marked because it is the paper's Qm, but S1 means
# "navigating", not "arrived": reaching the goal is not an event of G.  So a cycle
# through S1 -- the paper's endless cycle (Σ12 Σ24 Σ41)^ω in the semi-closed area --
# is a livelock, which the textbook nonblocking test (marked = progress) cannot see.
progress:
  events: []
  states: []
  reason: S1 means navigating, not arrived; no event of G is progress towards the goal
