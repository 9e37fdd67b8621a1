# Xu & Feng (2009) §5.2, Fig. 6, 14, 15: the semi-closed area (about 1.6 km x 1.2 km,
# points A-H).  Our reading of Fig. 6: a U-shaped obstacle opening towards A, whose
# bottom lies across the path A -> B; every obstacle reaches above the vehicle.  G alone
# circles in it for ever (Σ12 Σ24 Σ41, turning south and north in turn); Gc under M
# plans a new path out after k = 2 cycles.
name: paper_semi_closed
description: the semi-closed area of Fig. 6 (a U-trap across the path A -> B)
bounds: [0, 2000, 200, 1800]
seabed: {flat: 250}
obstacles:
  - {wall: [[1100, 700], [1100, 1500]], thickness: 20, top: 0, name: bottom of the U}
  - {wall: [[700, 700], [1100, 700]], thickness: 20, top: 0, name: lower arm}
  - {wall: [[700, 1500], [1100, 1500]], thickness: 20, top: 0, name: upper arm}
start: {x: 300, y: 1100, depth: 100, heading: 90}
goal: {x: 1800, y: 1100, depth: 100}
path: [[300, 1100], [1800, 1100]]
duration: 3000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal, interventions: 1, min_clearance: 20}
  unsupervised:
    outcome: time
    repeats: {pattern: [s12, s24, s41], at_least: 3}
    min_clearance: 20
