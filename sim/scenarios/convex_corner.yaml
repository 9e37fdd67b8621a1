name: convex_corner
description: "the convex corner of a large block across the path"
bounds: [-300, 1800, -900, 500]
seabed: {flat: 250}
obstacles:
  - {box: [700, 1300, -600, 40], top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: -300, depth: 100}
duration: 2400
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
known_failure:
  unsupervised: {reason: 'G alone: outcome time, expected the goal', outcome: time, min_clearance: 29.3}
