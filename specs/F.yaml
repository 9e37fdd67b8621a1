# The supervisor's automaton F of Xu & Feng (OCEANS 2009), §IV, Fig. 7, Table II.
# F = (X, Σm, δm, x0, Xm) with X1 idle, X2 emergency reverse, X3 real-time path
# planning, X4 reset Gc.  x0 = X1 and Xm = {X1} are our reading (paper-model §4).
# Ours beyond the paper (issue 12): σm32 — the plan failed (Gc's Σ0f), back to reverse —
# and X5 "surface and report", entered when the intervention budget is spent (σm25 from
# the reverse, σm35 from planning); X5 is a declared safe end, so marked.
# F's events are raised by event feedback from Gc (its events and the history that
# Gc's state alone does not hold); F does not choose them, so none is controllable.
name: F
description: >-
  Supervisor automaton F (Xu & Feng 2009, Fig. 7): idle until event feedback reports a
  trap, then emergency reverse and/or real-time path planning, then reset of Gc.
states:
  - {id: X1, label: idle}
  - {id: X2, label: emergency reverse}
  - {id: X3, label: real-time path planning}
  - {id: X4, label: reset Gc}
  - {id: X5, label: surface and report}
events:
  - {id: sm12, label: σm12, controllable: false, reason: "event feedback: the vehicle is too close to, or wanders in front of, an obstacle"}
  - {id: sm13, label: σm13, controllable: false, reason: "event feedback: the cycle Σ12 Σ24 Σ41 has repeated k times"}
  - {id: sm23, label: σm23, controllable: false, reason: "event feedback: the reverse is done (Gc took Σ90)"}
  - {id: sm34, label: σm34, controllable: false, reason: "event feedback: the new path is ready (Gc took Σ01)"}
  - {id: sm41, label: σm41, controllable: false, reason: "event feedback: Gc is back at its start with the history cleared"}
  - {id: sm32, label: σm32, controllable: false, reason: "event feedback: the planner found no path (Gc took Σ0f); back off and plan again"}
  - {id: sm25, label: σm25, controllable: false, reason: "event feedback: the intervention budget is spent while reversing"}
  - {id: sm35, label: σm35, controllable: false, reason: "event feedback: the intervention budget is spent while planning"}
transitions:
  - [X1, sm12, X2]
  - [X1, sm13, X3]
  - [X2, sm23, X3]
  - [X3, sm34, X4]
  - [X4, sm41, X1]
  - [X3, sm32, X2]
  - [X2, sm25, X5]
  - [X3, sm35, X5]
initial: X1
marked: [X1, X5]
