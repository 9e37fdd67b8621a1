# Emergency-yaw, second stage (Fig. 3): H2(dH1, eCF) -> dH2, the relative yaw command.
# Ours: with nothing ahead dH2 = dH1; the forward danger eCF sets a floor on the turn
# (ZE PS PM PB -> at least 0 1 2 3 steps), the sign coming from dH1 and, when dH1 is ZE
# (equal danger left and right), starboard by convention.
name: H2
description: yaw harder the closer the obstacle ahead, in the direction H1 chose
scaling: {output: 10.0, offset: ZE}   # degrees of yaw per unit: up to 53° off the heading
inputs:
  dH1: {universe: [-6, 6, 0.05], sets: {NB: [-6, -6, -4], NM: [-6, -4, -2], NS: [-4, -2, 0], ZE: [-2, 0, 2], PS: [0, 2, 4], PM: [2, 4, 6], PB: [4, 6, 6]}}
  eCF: {universe: [0, 6, 0.05], sets: {ZE: [0, 0, 2], PS: [0, 2, 4], PM: [2, 4, 6], PB: [4, 6, 6]}}
output:
  dH2: {universe: [-6, 6, 0.05], sets: {NB: [-6, -6, -4], NM: [-6, -4, -2], NS: [-4, -2, 0], ZE: [-2, 0, 2], PS: [0, 2, 4], PM: [2, 4, 6], PB: [4, 6, 6]}}
rules:
  table:
    rows: dH1
    cols: eCF
    values:
      NB: [NB, NB, NB, NB]
      NM: [NM, NM, NM, NB]
      NS: [NS, NS, NM, NB]
      ZE: [ZE, PS, PM, PB]
      PS: [PS, PS, PM, PB]
      PM: [PM, PM, PM, PB]
      PB: [PB, PB, PB, PB]
default: 0
