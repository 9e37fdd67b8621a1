# Xu & Feng (2009) §5.1, Fig. 10-13: two cubic obstacles of different heights on the
# path A -> B along x (0..3000 m, y within ±300 m).  Our reading of the figures: the
# taller cube stands across the path (its top above the vehicle's depth: the forward
# sonar sees it), the lower one behind it to the side, its top below the vehicle (only
# the forward-down sonar sees it).
name: paper_two_cubes
description: two cubes of different heights on the path A -> B (paper §5.1)
bounds: [-100, 3100, -400, 400]
seabed: {flat: 250}
obstacles:
  - {box: [1200, 1400, -120, 80], top: 20, name: tall cube}
  - {box: [1550, 1700, 60, 220], top: 120, name: low cube}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 3000, y: 0, depth: 100}
path: [[0, 0], [3000, 0]]
expect: {reach_goal: true, states: [S2, S4, S6]}
