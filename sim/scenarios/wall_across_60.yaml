name: wall_across_60
description: "a 500 m wall across the path, 60° off square"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 250}
obstacles:
  - {wall: [[583, -125], [1017, 125]], thickness: 10, top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
