name: goal_behind_obstacle
description: "the goal 60 m behind a tall cube"
bounds: [-300, 1410, -500, 500]
seabed: {flat: 250}
obstacles:
  - {box: [900, 1050, -100, 100], top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1110, y: 0, depth: 100}
duration: 1600
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
known_failure:
  unsupervised: {reason: 'G alone: outcome time, expected the goal', outcome: time, min_clearance: 29.6}
