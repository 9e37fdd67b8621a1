# Xu & Feng (2009) §5.1, Fig. 10-13: two cubic obstacles of different heights on the
# path A -> B along x (0..3000 m, y within ±300 m).  Our reading of the figures: the
# taller cube stands across the path, a little to starboard of it (its top above the
# vehicle's depth: the forward sonar sees it, and the AUV turns to the left as in the
# paper); the lower one stands just behind it, its top 20 m below the vehicle, so only
# the forward-down sonar sees it while the vehicle follows the taller one (S4 -> S6).
name: paper_two_cubes
description: two cubes of different heights on the path A -> B (paper §5.1)
bounds: [-100, 3100, -400, 400]
seabed: {flat: 250}
obstacles:
  - {box: [1200, 1400, -200, 20], top: 20, name: tall cube}
  - {box: [1450, 1650, 0, 200], top: 120, name: low cube}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 3000, y: 0, depth: 100}
path: [[0, 0], [3000, 0]]
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal, visits: [S2, S4, S6], min_clearance: 20, min_altitude: 10}
  unsupervised: {outcome: goal, visits: [S2, S4, S6], min_clearance: 20, min_altitude: 10}
