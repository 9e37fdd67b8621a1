# Emergency-yaw, first stage (Xu & Feng 2009, Fig. 3): H1(eFL, eFR) -> dH1.
# Membership functions: Fig. 4 as read in paper-model.md §2.  The rule base is ours:
# turn away from the side whose sonar sees more danger, harder the larger the
# difference (dH1 index = eFL index - eFR index); with equal danger on both sides dH1 is
# ZE and H2 picks the default side.  Positive = clockwise (starboard).
name: H1
description: turn away from the more dangerous side (left/right danger difference)
scaling: {offset: ZE}   # feeds H2 in universe units; ZE alone (equal danger) is no turn
inputs:
  eFL: {universe: [0, 6, 0.05], sets: {ZE: [0, 0, 2], PS: [0, 2, 4], PM: [2, 4, 6], PB: [4, 6, 6]}}
  eFR: {universe: [0, 6, 0.05], sets: {ZE: [0, 0, 2], PS: [0, 2, 4], PM: [2, 4, 6], PB: [4, 6, 6]}}
output:
  dH1: {universe: [-6, 6, 0.05], sets: {NB: [-6, -6, -4], NM: [-6, -4, -2], NS: [-4, -2, 0], ZE: [-2, 0, 2], PS: [0, 2, 4], PM: [2, 4, 6], PB: [4, 6, 6]}}
rules:
  table:
    rows: eFL
    cols: eFR
    values:
      ZE: [ZE, NS, NM, NB]
      PS: [PS, ZE, NS, NM]
      PM: [PM, PS, ZE, NS]
      PB: [PB, PM, PS, ZE]
default: 0
