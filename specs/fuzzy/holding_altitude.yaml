# Holding-altitude (paper §II): same structure on the downward range: eA = altitude -
# safety altitude and ecA = d(eA)/dt on [-6, 6]; output the desired rise only (obstacles
# above are ignored), on [0, 5].  Ours: rise = -(eA index + ecA index), clipped to 0..5.
name: holding_altitude
description: keep the safety altitude over the seabed (rise only)
scaling: {eA: 2.0, ecA: 0.25, output: 4.0, offset: ZE}   # metres, m/s, metres of rise per unit
inputs:
  eA: {universe: [-6, 6, 0.05], sets: {NB: [-6, -6, -4], NM: [-6, -4, -2], NS: [-4, -2, 0], ZE: [-2, 0, 2], PS: [0, 2, 4], PM: [2, 4, 6], PB: [4, 6, 6]}}
  ecA: {universe: [-6, 6, 0.05], sets: {NB: [-6, -6, -4], NM: [-6, -4, -2], NS: [-4, -2, 0], ZE: [-2, 0, 2], PS: [0, 2, 4], PM: [2, 4, 6], PB: [4, 6, 6]}}
output:
  dA: {universe: [0, 5, 0.05], sets: {ZE: [0, 0, 1], PSS: [0, 1, 2], PS: [1, 2, 3], PSM: [2, 3, 4], PM: [3, 4, 5], PB: [4, 5, 5]}}
rules:
  table:
    rows: eA
    cols: ecA
    values:
      NB: [PB, PB, PM, PSM, PS, PSS, ZE]
      NM: [PB, PM, PSM, PS, PSS, ZE, ZE]
      NS: [PM, PSM, PS, PSS, ZE, ZE, ZE]
      ZE: [PSM, PS, PSS, ZE, ZE, ZE, ZE]
      PS: [PS, PSS, ZE, ZE, ZE, ZE, ZE]
      PM: [PSS, ZE, ZE, ZE, ZE, ZE, ZE]
      PB: [ZE, ZE, ZE, ZE, ZE, ZE, ZE]
default: 0
