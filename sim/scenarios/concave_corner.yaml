name: concave_corner
description: "a wall across the path meeting a wall alongside it (an L, concave towards the vehicle)"
bounds: [-300, 1800, -800, 600]
seabed: {flat: 250}
obstacles:
  - {wall: [[900, -500], [900, 150]], thickness: 10, top: 0}
  - {wall: [[300, 150], [900, 150]], thickness: 10, top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
known_failure:
  unsupervised: {reason: 'G alone: outcome time, expected the goal', outcome: time, min_clearance: 29.5}
