name: gap_in_wall
description: "a wall across the path with a 200 m gap offset to the left"
bounds: [-300, 1800, -800, 800]
seabed: {flat: 250}
obstacles:
  - {wall: [[800, -600], [800, 50]], thickness: 10, top: 0}
  - {wall: [[800, 250], [800, 600]], thickness: 10, top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
