# Holding-distance (paper §II): inputs eD = side distance - safety distance (negative:
# too close) and ecD = d(eD)/dt, both scaled to [-6, 6] (see scaling); output the relative
# yaw towards the wall (positive = towards it), also on [-6, 6].  Ours: a fuzzy PD,
# output index = eD index + ecD index, clipped — turn towards the wall when too far or
# drifting away, away from it when too close or closing in.
name: holding_distance
description: keep the safety distance to a side obstacle (fuzzy PD on distance error)
scaling: {eD: 5.0, ecD: 0.5, output: 8.0, offset: ZE}   # metres, m/s and degrees per unit
inputs:
  eD: {universe: [-6, 6, 0.05], sets: {NB: [-6, -6, -4], NM: [-6, -4, -2], NS: [-4, -2, 0], ZE: [-2, 0, 2], PS: [0, 2, 4], PM: [2, 4, 6], PB: [4, 6, 6]}}
  ecD: {universe: [-6, 6, 0.05], sets: {NB: [-6, -6, -4], NM: [-6, -4, -2], NS: [-4, -2, 0], ZE: [-2, 0, 2], PS: [0, 2, 4], PM: [2, 4, 6], PB: [4, 6, 6]}}
output:
  dY: {universe: [-6, 6, 0.05], sets: {NB: [-6, -6, -4], NM: [-6, -4, -2], NS: [-4, -2, 0], ZE: [-2, 0, 2], PS: [0, 2, 4], PM: [2, 4, 6], PB: [4, 6, 6]}}
rules:
  table:
    rows: eD
    cols: ecD
    values:
      NB: [NB, NB, NB, NB, NM, NS, ZE]
      NM: [NB, NB, NB, NM, NS, ZE, PS]
      NS: [NB, NB, NM, NS, ZE, PS, PM]
      ZE: [NB, NM, NS, ZE, PS, PM, PB]
      PS: [NM, NS, ZE, PS, PM, PB, PB]
      PM: [NS, ZE, PS, PM, PB, PB, PB]
      PB: [ZE, PS, PM, PB, PB, PB, PB]
default: 0
