name: two_cubes_narrow_gap
description: "two tall cubes with a 40 m gap on the path: the side beams pass outside it, the vehicle threads it"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 250}
obstacles:
  - {box: [700, 850, 20, 170], top: 20}
  - {box: [700, 850, -170, -20], top: 20}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
known_failure:
  unsupervised: {reason: 'G alone: min clearance 7.8 m < the safety radius 10 m', outcome: goal, min_clearance: 7.7}
