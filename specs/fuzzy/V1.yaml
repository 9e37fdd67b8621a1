# Emergency-ascend, first stage (Fig. 3 analogue): V1(eFD, eCF) -> dD1, desired rise.
# Ours: rise with the forward-down danger (ZE PS PM PB -> ZE PS PM PB in steps of one),
# one step more when the forward sonar sees danger too (PM or worse), and one more when
# both are high; the output never asks to descend.
name: V1
description: climb with the forward-down danger, more when the forward sonar agrees
scaling: {offset: ZE}   # feeds V2 less the centroid of ZE (1/3): no danger, no climb
inputs:
  eFD: {universe: [0, 6, 0.05], sets: {ZE: [0, 0, 2], PS: [0, 2, 4], PM: [2, 4, 6], PB: [4, 6, 6]}}
  eCF: {universe: [0, 6, 0.05], sets: {ZE: [0, 0, 2], PS: [0, 2, 4], PM: [2, 4, 6], PB: [4, 6, 6]}}
output:
  dD1: {universe: [0, 5, 0.05], sets: {ZE: [0, 0, 1], PSS: [0, 1, 2], PS: [1, 2, 3], PSM: [2, 3, 4], PM: [3, 4, 5], PB: [4, 5, 5]}}
rules:
  table:
    rows: eFD
    cols: eCF
    values:
      ZE: [ZE, ZE, PSS, PSS]
      PS: [PSS, PSS, PS, PSM]
      PM: [PS, PS, PSM, PM]
      PB: [PSM, PSM, PM, PB]
default: 0
