name: start_facing_away
description: "start facing away from the goal, a cube right beside the start"
bounds: [-300, 1500, -500, 500]
seabed: {flat: 250}
obstacles:
  - {box: [-60, 60, 60, 160], top: 0}
start: {x: 0, y: 0, depth: 100, heading: 270}
goal: {x: 1200, y: 0, depth: 100}
duration: 1700
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
