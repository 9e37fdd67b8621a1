# G with every event uncontrollable (docs/supervisor.md, docs/cli.md).
name: G_unc
description: 'Obstacle-avoidance automaton G (Xu & Feng 2009, Fig. 5): each state runs one or two fuzzy
  behaviours; sonar events switch between them.'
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
- {id: s12, label: Σ12, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s13, label: Σ13, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s24, label: Σ24, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s35, label: Σ35, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s41, label: Σ41, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s42, label: Σ42, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s46, label: Σ46, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s51, label: Σ51, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s53, label: Σ53, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s57, label: Σ57, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s63, label: Σ63, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s68, label: Σ68, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s72, label: Σ72, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s78, label: Σ78, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s81, label: Σ81, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s84, label: Σ84, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s85, label: Σ85, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s86, label: Σ86, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
- {id: s87, label: Σ87, controllable: false, reason: 'every event uncontrollable: the test case of docs/supervisor.md'}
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
- [S7, s72, S2]
- [S7, s78, S8]
- [S8, s81, S1]
- [S8, s84, S4]
- [S8, s85, S5]
- [S8, s86, S6]
- [S8, s87, S7]
initial: S1
marked: [S1]
progress:
  events: []
  states: []
  reason: S1 means navigating, not arrived; no event of G is progress towards the goal
