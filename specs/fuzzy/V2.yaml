# Emergency-ascend, second stage: V2(dD1, eCD) -> dD2, desired rise.
# Ours: keep dD1, and add one step when the downward sonar sees the bottom close (PM)
# and two when very close (PB): the bottom below adds to the obstacle ahead.
name: V2
description: add the downward danger to the first stage's climb
scaling: {output: 8.0, offset: ZE}   # metres of rise per unit, less ZE's centroid: zero danger, zero rise
inputs:
  dD1: {universe: [0, 5, 0.05], sets: {ZE: [0, 0, 1], PSS: [0, 1, 2], PS: [1, 2, 3], PSM: [2, 3, 4], PM: [3, 4, 5], PB: [4, 5, 5]}}
  eCD: {universe: [0, 6, 0.05], sets: {ZE: [0, 0, 2], PS: [0, 2, 4], PM: [2, 4, 6], PB: [4, 6, 6]}}
output:
  dD2: {universe: [0, 5, 0.05], sets: {ZE: [0, 0, 1], PSS: [0, 1, 2], PS: [1, 2, 3], PSM: [2, 3, 4], PM: [3, 4, 5], PB: [4, 5, 5]}}
rules:
  table:
    rows: dD1
    cols: eCD
    values:
      ZE: [ZE, ZE, PSS, PS]
      PSS: [PSS, PSS, PS, PSM]
      PS: [PS, PS, PSM, PM]
      PSM: [PSM, PSM, PM, PB]
      PM: [PM, PM, PB, PB]
      PB: [PB, PB, PB, PB]
default: 0
